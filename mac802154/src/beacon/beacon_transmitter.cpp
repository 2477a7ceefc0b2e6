// Beacons on schedule (802.15.4-2006 7.5.1.1, 7.5.2.4).
#include "bsn/mac/beacon/beacon_transmitter.hpp"

#include "bsn/mac/frame.hpp"
#include "bsn/stack/byte_writer.hpp"

namespace bsn::mac {

namespace {
// From the Transmit call: aTurnaroundTime, then the SHR (preamble + SFD).
constexpr TimeUs kCallToSfdUs = phy::kTurnaroundUs + phy::kShrLength * phy::kByteUs;
}  // namespace

BeaconTransmitter::BeaconTransmitter(Scheduler& aScheduler, phy::Radio& aRadio, uint8_t aInitialBsn)
    : mScheduler(aScheduler),
      mRadio(aRadio),
      mTimer(aScheduler, &Timer::Member<BeaconTransmitter, &BeaconTransmitter::HandleTimer>, this),
      mBsn(aInitialBsn) {}

Error BeaconTransmitter::Start(const BeaconStartParams& aParams) {
  BSN_RETURN_IF_ERROR(SuperframeTiming::Validate(aParams.beaconOrder, aParams.superframeOrder));
  if (aParams.finalCapSlot > 15) return Error::kInvalidArgs;
  const SuperframeTiming timing(aParams.beaconOrder, aParams.superframeOrder);
  if (timing.CapEndUs(aParams.finalCapSlot) < kMinCapUs) return Error::kInvalidArgs;
  mParams = aParams;
  mTiming = timing;
  mNextBeacon = aParams.firstBeaconTime;
  mLastBeaconLength = 0;
  const TimeUs earliest = mScheduler.Now() + phy::kTurnaroundUs;
  if (mNextBeacon < earliest) mNextBeacon = earliest;
  mTimer.StartAt(mNextBeacon - phy::kTurnaroundUs);
  return Error::kNone;
}

void BeaconTransmitter::Stop() { mTimer.Stop(); }

Error BeaconTransmitter::SetBeaconPayload(ByteView aPayload) {
  const size_t room = kMaxBeaconPayloadLength - (mTimeSource != nullptr ? kBeaconTimestampLength : 0);
  if (aPayload.size > room) return Error::kInvalidArgs;
  for (size_t i = 0; i < aPayload.size; ++i) mPayload[i] = aPayload[i];
  mPayloadLength = static_cast<uint8_t>(aPayload.size);
  return Error::kNone;
}

Error BeaconTransmitter::SetFinalCapSlot(uint8_t aSlot) {
  if (aSlot > 15 || mTiming.CapEndUs(aSlot) < kMinCapUs) return Error::kInvalidArgs;
  mParams.finalCapSlot = aSlot;
  return Error::kNone;
}

Error BeaconTransmitter::BuildBeacon(TimeUs aSfdTime, uint8_t* aPsdu, uint8_t& aLength) {
  uint8_t payload[kMaxBeaconPayloadLength];
  uint8_t length = 0;
  if (mTimeSource != nullptr) {
    ByteWriter stamp(MutableByteView(payload, kBeaconTimestampLength));
    const uint64_t networkTime = static_cast<uint64_t>(mTimeSource->LocalTimeAt(aSfdTime));
    BSN_RETURN_IF_ERROR(stamp.WriteUint32Le(static_cast<uint32_t>(networkTime)));
    BSN_RETURN_IF_ERROR(stamp.WriteUint16Le(static_cast<uint16_t>(networkTime >> 32)));
    length = kBeaconTimestampLength;
  }
  if (mContent != nullptr) {
    uint8_t written = 0;
    BSN_RETURN_IF_ERROR(
        mContent->WriteBeaconPayload(MutableByteView(payload + length, kMaxBeaconPayloadLength - length), written));
    length = static_cast<uint8_t>(length + written);
  }
  if (length + mPayloadLength > kMaxBeaconPayloadLength) return Error::kNoBufs;
  for (uint8_t i = 0; i < mPayloadLength; ++i) payload[length + i] = mPayload[i];
  length = static_cast<uint8_t>(length + mPayloadLength);

  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kBeacon);
  frame.version = FrameVersion::k2003;  // Unsecured beacons use version 0 (7.2.1.1.7)
  frame.sequence = mBsn;
  frame.src = MacAddress::Short(mParams.shortAddress);
  frame.srcPanId = mParams.panId;
  frame.beacon.superframe.beaconOrder = mParams.beaconOrder;
  frame.beacon.superframe.superframeOrder = mParams.superframeOrder;
  frame.beacon.superframe.finalCapSlot = mParams.finalCapSlot;
  frame.beacon.superframe.batteryLifeExtension = mParams.battLifeExt;
  frame.beacon.superframe.panCoordinator = true;
  frame.beacon.superframe.associationPermit = mParams.associationPermit;
  if (mContent != nullptr) mContent->UpdateBeacon(frame.beacon);
  mBuiltFinalCapSlot = frame.beacon.superframe.finalCapSlot;
  frame.payload = ByteView(payload, length);
  ByteWriter writer(MutableByteView(aPsdu, phy::kMaxPsduLength));
  BSN_RETURN_IF_ERROR(WriteFrame(frame, writer));
  aLength = static_cast<uint8_t>(writer.Length());
  return Error::kNone;
}

void BeaconTransmitter::HandleTimer() {
  mNextBeacon += mTiming.BeaconIntervalUs();
  mTimer.StartAt(mNextBeacon - phy::kTurnaroundUs);
  uint8_t psdu[phy::kMaxPsduLength];
  uint8_t length = 0;
  if (BuildBeacon(mScheduler.Now() + kCallToSfdUs, psdu, length) != Error::kNone ||
      mRadio.Transmit(psdu, length) != Error::kNone) {
    ++mCounters.skipped;  // The schedule holds; the next beacon goes out on time.
    return;
  }
  mInFlight = true;
  ++mBsn;
  mLastBeaconShr = mScheduler.Now() + phy::kTurnaroundUs;
  mLastBeaconLength = length;
  mLastFinalCapSlot = mBuiltFinalCapSlot;
}

SuperframeSync BeaconTransmitter::CurrentSync() const {
  SuperframeSync sync;
  if (mLastBeaconLength == 0) return sync;
  sync.valid = true;
  sync.beaconStart = mLastBeaconShr;
  sync.beaconAirtimeUs = phy::FrameAirtimeUs(mLastBeaconLength);
  sync.timing = mTiming;
  sync.finalCapSlot = mLastFinalCapSlot;  // as announced (a content hook may have moved it)
  sync.battLifeExt = mParams.battLifeExt;
  return sync;
}

bool BeaconTransmitter::HandleTxDone(Error aStatus, TimeUs aSfdTime) {
  (void)aSfdTime;
  if (!mInFlight) return false;
  mInFlight = false;
  if (aStatus == Error::kNone) ++mCounters.sent;
  else ++mCounters.skipped;
  return true;
}

}  // namespace bsn::mac
