#include "bsn/mac/beacon/bsn_admission.hpp"

#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/phy/phy_constants.hpp"

namespace bsn::mac {
namespace {

constexpr TimeUs kOctetUs = 2 * kSymbolUs;  // 32 us at 250 kb/s

TimeUs ToUnits(TimeUs aUs) { return (aUs + kBsnTimeUnitUs - 1) / kBsnTimeUnitUs; }

}  // namespace

const char* BsnAdmissionStatusToString(BsnAdmissionStatus aStatus) {
  switch (aStatus) {
    case BsnAdmissionStatus::kAdmitted: return "admitted";
    case BsnAdmissionStatus::kInvalidRequest: return "invalid_request";
    case BsnAdmissionStatus::kAlreadyAdmitted: return "already_admitted";
    case BsnAdmissionStatus::kFrameTooLong: return "frame_too_long";
    case BsnAdmissionStatus::kSuperframeFull: return "superframe_full";
    case BsnAdmissionStatus::kBeaconPayloadFull: return "beacon_payload_full";
    case BsnAdmissionStatus::kTableFull: return "table_full";
  }
  return "unknown";
}

TimeUs BsnFrameSlotUs(uint8_t aMsdu, bool aSecured, TimeUs aGuardUs, bool aStandardIfs) {
  const uint32_t mpdu = static_cast<uint32_t>(kBsnMacOverhead) + aMsdu + (aSecured ? kBsnSecurityOverhead : 0u);
  const uint32_t ifsSymbols =
      !aStandardIfs ? kTurnaroundSymbols : mpdu > kMaxSifsFrameSize ? kMinLifsSymbols : kMinSifsSymbols;
  return static_cast<TimeUs>(kBsnPhyOverhead + mpdu) * kOctetUs + static_cast<TimeUs>(ifsSymbols) * kSymbolUs + aGuardUs;
}

uint8_t BsnSlotMsduCapacity(TimeUs aSlotUs, bool aSecured, TimeUs aGuardUs, bool aStandardIfs) {
  uint8_t msdu = static_cast<uint8_t>(kBsnMaxMsdu - (aSecured ? kBsnSecurityOverhead : 0));
  while (msdu > 0 && BsnFrameSlotUs(msdu, aSecured, aGuardUs, aStandardIfs) > aSlotUs) --msdu;
  return msdu;
}

TimeUs BsnOwnIfsUs(uint32_t aMpdu) {
  return static_cast<TimeUs>(aMpdu > kMaxSifsFrameSize ? kMinLifsSymbols : kMinSifsSymbols) * kSymbolUs;
}

Error BsnSchedulePlan::Validate(const BsnScheduleConfig& aConfig) {
  BSN_RETURN_IF_ERROR(SuperframeTiming::Validate(aConfig.beaconOrder, aConfig.superframeOrder));
  if (aConfig.finalCapSlot > 15 || aConfig.retxSlots > kBsnMaxRetxSlots || aConfig.guardUs < 0) {
    return Error::kInvalidArgs;
  }
  const SuperframeTiming timing(aConfig.beaconOrder, aConfig.superframeOrder);
  if (timing.CapEndUs(aConfig.finalCapSlot) < kMinCapUs) return Error::kInvalidArgs;
  return Error::kNone;
}

BsnSchedulePlan::BsnSchedulePlan(const BsnScheduleConfig& aConfig)
    : mConfig(aConfig), mTiming(aConfig.beaconOrder, aConfig.superframeOrder) {}

uint8_t BsnSchedulePlan::StreamOf(ShortAddress aAddress) const {
  for (uint8_t i = 0; i < kBsnMaxStreams; ++i) {
    if (mStreams[i].used && mStreams[i].address == aAddress) return i;
  }
  return kBsnNoOwner;
}

uint8_t BsnSchedulePlan::DataSlotsNeeded() const {
  // Dense layout: data slot i belongs to stream i, so the slots run up to the
  // highest index in use (a released stream leaves a hole until reused).
  uint8_t slots = 0;
  for (uint8_t i = 0; i < kBsnMaxStreams; ++i) {
    if (mStreams[i].used) slots = static_cast<uint8_t>(i + 1);
  }
  return slots;
}

BsnAdmission BsnSchedulePlan::Evaluate(const BsnStreamRequest& aRequest) const {
  BsnAdmission result;
  if (aRequest.rateHz == 0 || aRequest.firstSampleOctets == 0) return result;
  // Batches close once per beacon interval at the slot: with sampling not
  // locked to the schedule, one interval holds at most ceil(rate * BI) samples.
  const TimeUs bi = mTiming.BeaconIntervalUs();
  const uint64_t samples = (static_cast<uint64_t>(aRequest.rateHz) * static_cast<uint64_t>(bi) + kUsPerSecond - 1) /
                           static_cast<uint64_t>(kUsPerSecond);
  const uint64_t msdu = aRequest.headerOctets + aRequest.firstSampleOctets + (samples - 1) * aRequest.sampleOctets;
  const uint64_t maxMsdu = kBsnMaxMsdu - (mConfig.secured ? kBsnSecurityOverhead : 0u);
  result.samplesPerBatch = static_cast<uint8_t>(samples > 255 ? 255 : samples);
  result.msduOctets = static_cast<uint8_t>(msdu > 255 ? 255 : msdu);
  result.availableUs = bi - phy::kTurnaroundUs;
  if (msdu > maxMsdu) {
    result.status = BsnAdmissionStatus::kFrameTooLong;
    return result;
  }
  if (mCount >= kBsnMaxStreams) {
    result.status = BsnAdmissionStatus::kTableFull;
    return result;
  }
  const uint8_t units = static_cast<uint8_t>(ToUnits(BsnFrameSlotUs(static_cast<uint8_t>(msdu), mConfig.secured,
                                                                     mConfig.guardUs, mConfig.standardIfs)));
  const uint8_t slotUnits = units > mSlotUnits ? units : mSlotUnits;
  result.slotUs = static_cast<TimeUs>(slotUnits) * kBsnTimeUnitUs;

  // The new stream takes the lowest free index.
  uint8_t index = 0;
  while (index < kBsnMaxStreams && mStreams[index].used) ++index;
  // Admission budgets the dense layout (holes included); the owner table,
  // when it fits, only removes holes.
  const uint8_t current = DataSlotsNeeded();
  const uint8_t dataSlots = index + 1 > current ? static_cast<uint8_t>(index + 1) : current;
  const uint32_t slots = static_cast<uint32_t>(mConfig.retxSlots) + dataSlots;
  result.neededUs = SlotAreaStartUs() + static_cast<TimeUs>(slots) * result.slotUs;

  BsnSchedule layout;
  layout.retxSlots = mConfig.retxSlots;
  layout.dataSlots = dataSlots;
  layout.ackBits = static_cast<uint8_t>(slots);
  result.payloadOctets = static_cast<uint8_t>(kBeaconTimestampLength + layout.EncodedLength());

  if (result.neededUs > result.availableUs) {
    result.status = BsnAdmissionStatus::kSuperframeFull;
    result.shortfallUs = result.neededUs - result.availableUs;
    return result;
  }
  if (result.payloadOctets > kMaxBeaconPayloadLength) {
    result.status = BsnAdmissionStatus::kBeaconPayloadFull;
    return result;
  }
  result.stream = index;
  result.status = BsnAdmissionStatus::kAdmitted;
  return result;
}

BsnAdmission BsnSchedulePlan::Admit(ShortAddress aAddress, const BsnStreamRequest& aRequest) {
  if (StreamOf(aAddress) != kBsnNoOwner) {
    BsnAdmission result;
    result.status = BsnAdmissionStatus::kAlreadyAdmitted;
    result.stream = StreamOf(aAddress);
    return result;
  }
  BsnAdmission result = Evaluate(aRequest);
  if (result.status != BsnAdmissionStatus::kAdmitted) return result;
  Stream& stream = mStreams[result.stream];
  stream.used = true;
  stream.address = aAddress;
  stream.slotUnits = static_cast<uint8_t>(result.slotUs / kBsnTimeUnitUs);
  mSlotUnits = stream.slotUnits > mSlotUnits ? stream.slotUnits : mSlotUnits;
  ++mCount;
  return result;
}

Error BsnSchedulePlan::Release(ShortAddress aAddress) {
  const uint8_t index = StreamOf(aAddress);
  if (index == kBsnNoOwner) return Error::kNotFound;
  mStreams[index] = Stream{};
  --mCount;
  // The slot shrinks back to what the remaining streams need.
  mSlotUnits = 0;
  for (const Stream& stream : mStreams) {
    if (stream.used && stream.slotUnits > mSlotUnits) mSlotUnits = stream.slotUnits;
  }
  return Error::kNone;
}

void BsnSchedulePlan::FillLayout(BsnSchedule& aSchedule) const {
  aSchedule.secured = mConfig.secured;
  aSchedule.slotLengthUnits = mSlotUnits;
  aSchedule.slotAreaStartUnits = static_cast<uint16_t>(SlotAreaStartUs() / kBsnTimeUnitUs);
  aSchedule.retxSlots = mCount == 0 ? 0 : mConfig.retxSlots;
  const uint8_t dense = DataSlotsNeeded();
  // With holes, list the streams in use when that list fits in the beacon
  // (ACK bits sized for the larger, dense layout of the previous superframe).
  BsnSchedule table;
  table.retxSlots = aSchedule.retxSlots;
  table.dataSlots = mCount;
  table.ownerTable = true;
  table.ackBits = static_cast<uint8_t>(aSchedule.retxSlots + dense);
  aSchedule.ownerTable = dense != mCount && kBeaconTimestampLength + table.EncodedLength() <= kMaxBeaconPayloadLength;
  uint8_t slot = 0;
  for (uint8_t i = 0; i < dense; ++i) {
    if (aSchedule.ownerTable && !mStreams[i].used) continue;
    aSchedule.dataOwner[slot++] = mStreams[i].used ? i : kBsnNoOwner;
  }
  aSchedule.dataSlots = slot;
}

}  // namespace bsn::mac
