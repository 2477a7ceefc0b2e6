#include "bsn/mac/beacon/bsn_stream_device.hpp"

#include <cstring>

#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/phy/phy_constants.hpp"
#include "bsn/stack/byte_writer.hpp"

namespace bsn::mac {

BsnStreamDevice::BsnStreamDevice(Scheduler& aScheduler, phy::Radio& aRadio, BsnBatchSource& aSource)
    : mScheduler(aScheduler),
      mRadio(aRadio),
      mSource(aSource),
      mTimer(aScheduler, &Timer::Member<BsnStreamDevice, &BsnStreamDevice::HandleTimer>, this) {}

void BsnStreamDevice::Configure(const BsnDeviceConfig& aConfig) { mConfig = aConfig; }

void BsnStreamDevice::Stop() {
  mTimer.Stop();
  mPlannedCount = 0;
  mPlannedNext = 0;
}

void BsnStreamDevice::RemoveFromRing(uint8_t aIndex) {
  for (uint8_t i = aIndex; i + 1 < mRingCount; ++i) mRing[i] = mRing[i + 1];
  --mRingCount;
}

void BsnStreamDevice::ReleaseAcked(const BsnSchedule& aSchedule) {
  for (uint8_t r = 0; r < mSentCount; ++r) {
    if (!aSchedule.Acked(mSent[r].slot)) continue;
    for (uint8_t i = 0; i < mRingCount; ++i) {
      if (mRing[i].sequence == mSent[r].sequence) {
        RemoveFromRing(i);
        ++mCounters.acked;
        break;
      }
    }
  }
}

void BsnStreamDevice::HandleBeacon(const TrackedBeacon& aBeacon) {
  if (mConfig.stream == kBsnNoOwner || aBeacon.payload.size < kBeaconTimestampLength) return;
  BsnSchedule schedule;
  if (ParseBsnSchedule(aBeacon.payload.Subview(kBeaconTimestampLength, aBeacon.payload.size - kBeaconTimestampLength),
                       schedule) != Error::kNone) {
    ++mCounters.malformedSchedules;  // keep predicting from the last good one
    return;
  }
  // The group ACK covers the previous superframe only: after a missed beacon
  // what was sent then stays unacknowledged (and is sent again).
  if (mHaveBsn && aBeacon.bsn == static_cast<uint8_t>(mLastBsn + 1)) ReleaseAcked(schedule);
  mHaveBsn = true;
  mLastBsn = aBeacon.bsn;
  mPredicted = 0;
  mSentCount = 0;
  for (uint8_t i = 0; i < mRingCount; ++i) mRing[i].sentThisSuperframe = false;
  mSecured = schedule.secured;
  mSlotRoom = BsnSlotMsduCapacity(schedule.SlotLengthUs(), schedule.secured, mConfig.guardUs, mConfig.standardIfs);
  mBeaconIntervalUs = SuperframeTiming(aBeacon.superframe.beaconOrder, aBeacon.superframe.superframeOrder)
                          .BeaconIntervalUs();

  mTimer.Stop();
  mPlannedCount = 0;
  mPlannedNext = 0;
  for (uint8_t slot = 0; slot < schedule.retxSlots; ++slot) {
    if (schedule.retxOwner[slot] == mConfig.stream) {
      mPlanned[mPlannedCount++] = Planned{aBeacon.shrStart + schedule.SlotOffsetUs(slot), Action::kRetransmit, slot};
    }
  }
  const uint8_t data = schedule.DataSlotOf(mConfig.stream);
  if (data != kBsnNoOwner) {
    mPlanned[mPlannedCount++] = Planned{aBeacon.shrStart + schedule.SlotOffsetUs(data), Action::kData, data};
  }
  ArmNext();
}

void BsnStreamDevice::ArmNext() {
  if (mPlannedNext >= mPlannedCount) return;
  // Radio::Transmit starts the SHR one aTurnaroundTime after the call.
  const TimeUs at = mPlanned[mPlannedNext].shr - phy::kTurnaroundUs;
  mTimer.StartAt(at > mScheduler.Now() ? at : mScheduler.Now());
}

bool BsnStreamDevice::CloseBatch(TimeUs aSlotTime) {
  uint8_t msdu[kBsnMaxMsdu];
  uint8_t length = 0;
  const uint8_t frameRoom = static_cast<uint8_t>(kBsnMaxMsdu - (mSecured ? kBsnSecurityOverhead : 0));
  const uint8_t room = mSlotRoom != 0 && mSlotRoom < frameRoom ? mSlotRoom : frameRoom;
  mSource.WriteBatch(aSlotTime, MutableByteView(msdu, room), length);
  if (length == 0 || length > room) return false;
  if (mRingCount == kBsnRingDepth) {
    RemoveFromRing(0);
    ++mCounters.overflow;
  }
  Batch& batch = mRing[mRingCount++];
  batch.sequence = mNextSequence++;
  batch.length = length;
  batch.sentThisSuperframe = false;
  std::memcpy(batch.msdu, msdu, length);
  ++mCounters.batches;
  return true;
}

bool BsnStreamDevice::TooCloseToNext(const Batch& aBatch, const Planned& aPlanned) const {
  // 7.5.1.3 binds a device's own successive frames: the slot gap may be
  // only aTurnaroundTime, so a frame followed by this node's own adjacent
  // slot must end an IFS before it; the later slot (the data slot, when it
  // is the next) is kept.
  if (mPlannedNext >= mPlannedCount) return false;
  const Planned& next = mPlanned[mPlannedNext];
  const uint32_t mpdu = kBsnMacOverhead + aBatch.length + (mSecured ? kBsnSecurityOverhead : 0u);
  const TimeUs end = aPlanned.shr + static_cast<TimeUs>(kBsnPhyOverhead + mpdu) * 2 * kSymbolUs;
  return end + BsnOwnIfsUs(mpdu) > next.shr;
}

bool BsnStreamDevice::Transmit(const Batch& aBatch, uint8_t aSlot, bool aRetransmission) {
  if (mInFlight || mSentCount >= kMaxPlanned) return false;
  uint8_t others = 0;
  for (uint8_t i = 0; i < mRingCount; ++i) {
    if (&mRing[i] != &aBatch && !mRing[i].sentThisSuperframe) ++others;
  }
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kData);
  frame.sequence = aBatch.sequence;  // the batch sequence: a resend keeps it (7.5.6.1)
  frame.framePending = others > 0 || mSource.HasBacklog();  // asks for a retransmission slot
  frame.dst = MacAddress::None();    // to the PAN coordinator (7.5.6.2)
  frame.srcPanId = mConfig.panId;
  frame.src = MacAddress::Short(mConfig.shortAddress);
  frame.payload = ByteView(aBatch.msdu, aBatch.length);
  uint8_t psdu[phy::kMaxPsduLength];
  size_t psduLength = 0;
  if (mSecured) {
    // Every transmission is a new secured frame with the next frame counter
    // (a resend too: the coordinator's replay check wants it increasing);
    // the batch sequence in the MHR is what identifies the batch.
    uint32_t counter = 0;
    if (mSecurity.aes == nullptr || mSecurity.frameCounter == nullptr ||
        mSecurity.frameCounter->Allocate(counter) != Error::kNone) {
      ++mCounters.securityErrors;
      return false;
    }
    frame.securityEnabled = true;
    frame.version = FrameVersion::k2006;
    frame.security.level = SecurityLevel::kEncMic32;
    frame.security.keyIdMode = KeyIdMode::kImplicit;
    frame.security.frameCounter = counter;
    if (WriteSecuredFrame(*mSecurity.aes, mSecurity.key, mSecurity.extendedAddress, frame,
                          MutableByteView(psdu, sizeof(psdu)), psduLength) != Error::kNone) {
      ++mCounters.securityErrors;
      return false;
    }
  } else {
    ByteWriter writer(psdu, sizeof(psdu));
    if (WriteFrame(frame, writer) != Error::kNone) return false;
    psduLength = writer.Length();
  }
  if (mRadio.Transmit(psdu, static_cast<uint8_t>(psduLength)) != Error::kNone) return false;
  mInFlight = true;
  mSent[mSentCount++] = SentRecord{aSlot, aBatch.sequence};
  if (aRetransmission) ++mCounters.retransmitted;
  else ++mCounters.sent;
  return true;
}

void BsnStreamDevice::HandleTimer() {
  if (mPlannedNext >= mPlannedCount) return;
  const Planned planned = mPlanned[mPlannedNext++];
  switch (planned.action) {
    case Action::kRetransmit: {
      uint8_t pick = 0;
      while (pick < mRingCount && mRing[pick].sentThisSuperframe) ++pick;
      // Nothing unacknowledged to resend: the slot is spare for the
      // remainder of an overflowing batch.
      if (pick == mRingCount && mSource.HasBacklog() && mRingCount < kBsnRingDepth && CloseBatch(planned.shr)) {
        ++mCounters.spareBatches;
      }
      if (pick == mRingCount) break;
      if (TooCloseToNext(mRing[pick], planned)) {
        ++mCounters.ifsSkipped;
        break;
      }
      if (Transmit(mRing[pick], planned.slot, true)) mRing[pick].sentThisSuperframe = true;
      break;
    }
    case Action::kData:
      CloseBatch(planned.shr);
      if (mRingCount > 0 && !mRing[mRingCount - 1].sentThisSuperframe &&
          Transmit(mRing[mRingCount - 1], planned.slot, false)) {
        mRing[mRingCount - 1].sentThisSuperframe = true;
      }
      break;
    case Action::kPredicted:
      // This superframe's beacon was missed: its group ACK (of what was
      // sent last superframe) is lost, so those batches stay in the ring.
      ++mLastBsn;
      ++mPredicted;
      mSentCount = 0;
      for (uint8_t i = 0; i < mRingCount; ++i) mRing[i].sentThisSuperframe = false;
      CloseBatch(planned.shr);
      // The layout only changes on admission or release: for fewer than
      // aMaxLostBeacons missed beacons the last one's data slot still holds.
      if (mPredicted < kMaxLostBeacons && mRingCount > 0 && Transmit(mRing[mRingCount - 1], planned.slot, false)) {
        mRing[mRingCount - 1].sentThisSuperframe = true;
        ++mCounters.predictedSlots;
      } else {
        ++mCounters.silentSlots;
      }
      break;
  }
  if (planned.action != Action::kRetransmit && mBeaconIntervalUs > 0) {
    // Until the next beacon re-plans, predict the next data slot.
    mPlannedCount = 0;
    mPlannedNext = 0;
    mPlanned[mPlannedCount++] = Planned{planned.shr + mBeaconIntervalUs, Action::kPredicted, planned.slot};
  }
  ArmNext();
}

bool BsnStreamDevice::HandleTxDone(Error aStatus, TimeUs aSfdTime) {
  (void)aStatus;
  (void)aSfdTime;
  if (!mInFlight) return false;
  mInFlight = false;
  return true;
}

}  // namespace bsn::mac
