// Device side of GTS: request, confirm from the beacon, transmission in the
// GTS only (802.15.4-2006 7.5.7.1, 7.5.7.3).
#include "bsn/mac/beacon/gts_device.hpp"

#include "bsn/mac/frame.hpp"
#include "bsn/mac/mac_constants.hpp"
#include "bsn/stack/byte_writer.hpp"

namespace bsn::mac {

namespace {
constexpr TimeUs kSifsUs = kMinSifsSymbols * kSymbolUs;
constexpr TimeUs kLifsUs = kMinLifsSymbols * kSymbolUs;
TimeUs IfsAfter(uint8_t aPsduLength) { return aPsduLength <= kMaxSifsFrameSize ? kSifsUs : kLifsUs; }
}  // namespace

GtsDevice::GtsDevice(Scheduler& aScheduler, phy::Radio& aRadio, GtsDeviceObserver& aObserver)
    : mScheduler(aScheduler),
      mRadio(aRadio),
      mObserver(aObserver),
      mTimer(aScheduler, &Timer::Member<GtsDevice, &GtsDevice::HandleTimer>, this) {}

Error GtsDevice::Request(const GtsCharacteristics& aCharacteristics, PanId aPanId, ShortAddress aOwnAddress,
                         uint8_t aSequence, SlottedCsmaTransmitter& aCsma, const SuperframeSync& aSync) {
  if (mPending || !aSync.valid || aOwnAddress >= 0xfffe || aCsma.IsBusy()) return Error::kInvalidState;
  if (aCharacteristics.allocation && (aCharacteristics.length == 0 || aCharacteristics.length > 15)) {
    return Error::kInvalidArgs;
  }
  // GTS request command (7.3.9.1): no destination address (to the PAN
  // coordinator), short source address, ACK requested.
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.ackRequest = true;
  frame.sequence = aSequence;
  frame.srcPanId = aPanId;
  frame.src = MacAddress::Short(aOwnAddress);
  frame.command.id = CommandId::kGtsRequest;
  frame.command.gts = aCharacteristics;
  uint8_t psdu[phy::kMaxPsduLength];
  ByteWriter writer(psdu, sizeof(psdu));
  BSN_RETURN_IF_ERROR(WriteFrame(frame, writer));
  BSN_RETURN_IF_ERROR(aCsma.Send(aSync, psdu, static_cast<uint8_t>(writer.Length()), true));
  mOwnAddress = aOwnAddress;
  mRequest = aCharacteristics;
  mPending = aCharacteristics.allocation;  // A deallocation needs no descriptor
  mBeaconsWaited = 0;
  if (!aCharacteristics.allocation && !aCharacteristics.receiveOnly) {
    mTxGts = GtsDescriptor{};
    mTimer.Stop();
  }
  return Error::kNone;
}

Error GtsDevice::Queue(const uint8_t* aPsdu, uint8_t aLength) {
  if (aLength == 0 || aLength > phy::kMaxPsduLength) return Error::kInvalidArgs;
  if (mQueueCount == kQueueCapacity) return Error::kNoBufs;
  Entry& entry = mQueue[(mQueueHead + mQueueCount) % kQueueCapacity];
  for (uint8_t i = 0; i < aLength; ++i) entry.psdu[i] = aPsdu[i];
  entry.length = aLength;
  entry.retries = 0;
  ++mQueueCount;
  return Error::kNone;
}

void GtsDevice::HandleBeacon(const TrackedBeacon& aBeacon, const SuperframeSync& aSync) {
  mSync = aSync;
  bool answered = false;
  for (uint8_t i = 0; i < aBeacon.fields.gtsCount; ++i) {
    const GtsDescriptor& d = aBeacon.fields.gts[i];
    if (d.shortAddress != mOwnAddress || d.receiveOnly) continue;  // receive GTSs not used by this device
    if (d.startSlot == 0) {
      if (mPending && mRequest.allocation && !mRequest.receiveOnly) {
        mPending = false;
        answered = true;
        mObserver.HandleGtsConfirm(mRequest, Status::kDenied);
      } else if (mTxGts.length > 0) {
        mTxGts = GtsDescriptor{};  // Expired or taken back by the coordinator
        mObserver.HandleGtsDeallocated(false);
      }
      continue;
    }
    const bool wasNew = mTxGts.length == 0;
    mTxGts = d;  // New allocation or moved by a reallocation
    if (mPending && wasNew) {
      mPending = false;
      answered = true;
      mObserver.HandleGtsConfirm(mRequest, Status::kSuccess);
    }
  }
  if (mPending && !answered && ++mBeaconsWaited >= kGtsDescPersistenceTime) {
    mPending = false;
    mObserver.HandleGtsConfirm(mRequest, Status::kNoData);
  }
  if (mTxGts.length == 0 || mInFlight || mAwaitingAck) return;
  // The first SHR on the GTS's first slot boundary (the radio adds aTurnaroundTime).
  const TimeUs start = aBeacon.shrStart + aSync.timing.SlotStartUs(mTxGts.startSlot);
  mGtsEnd = start + aSync.timing.SlotDurationUs() * mTxGts.length;
  mTimer.StartAt(start - phy::kTurnaroundUs);
}

void GtsDevice::HandleTimer() {
  if (mAwaitingAck) {
    // No ACK within macAckWaitDuration: again, or given up after
    // macMaxFrameRetries. The wait already exceeds the frame's IFS.
    mAwaitingAck = false;
    Entry& head = mQueue[mQueueHead];
    if (head.retries < mMaxRetries) {
      ++head.retries;
      ++mCounters.retries;
    } else {
      ++mCounters.noAck;
      PopHead();
    }
  }
  SendHeadOrStop();
}

// Frame control bit 5: acknowledgment request (7.2.1.1.4).
bool GtsDevice::HeadWantsAck() const { return (mQueue[mQueueHead].psdu[0] & 0x20) != 0; }

void GtsDevice::PopHead() {
  mQueueHead = static_cast<uint8_t>((mQueueHead + 1) % kQueueCapacity);
  --mQueueCount;
}

// The transaction (frame, and its ACK aTurnaroundTime later when one is
// requested) and its IFS must end within the GTS (7.5.7.3).
void GtsDevice::SendHeadOrStop() {
  if (mQueueCount == 0) return;
  const Entry& head = mQueue[mQueueHead];
  const TimeUs shr = mScheduler.Now() + phy::kTurnaroundUs;
  TimeUs transaction = phy::FrameAirtimeUs(head.length);
  if (HeadWantsAck()) transaction += phy::kTurnaroundUs + phy::FrameAirtimeUs(kAckPsduLength);
  if (shr + transaction + IfsAfter(head.length) > mGtsEnd) {
    ++mCounters.deferredToNextGts;
    return;
  }
  if (mRadio.Transmit(head.psdu, head.length) != Error::kNone) return;  // Retried in the next GTS
  mInFlight = true;
}

void GtsDevice::HandleTxDone(Error aStatus, TimeUs aSfdTime) {
  (void)aSfdTime;
  if (!mInFlight) return;
  mInFlight = false;
  const uint8_t length = mQueue[mQueueHead].length;
  if (aStatus == Error::kNone) {
    if (HeadWantsAck()) {
      mAwaitingAck = true;
      mTimer.StartAt(mScheduler.Now() + kAckWaitUs);
      return;
    }
    ++mCounters.sentInGts;
    PopHead();
  }
  // The next frame after the IFS, less the turnaround the radio adds.
  mTimer.StartAt(mScheduler.Now() + IfsAfter(length) - phy::kTurnaroundUs);
}

void GtsDevice::HandleRxFrame(const phy::RxFrame& aFrame) {
  if (!mAwaitingAck || aFrame.length != kAckPsduLength || aFrame.fcs == phy::RxFcs::kInvalid) return;
  Frame ack;
  if (ParseFrame(ByteView(aFrame.psdu, aFrame.length), ack) != Error::kNone || !ack.IsAck() || !ack.fcsOk) return;
  const Entry& head = mQueue[mQueueHead];
  if (ack.sequence != head.psdu[2]) return;  // the sequence number follows the frame control
  mAwaitingAck = false;
  const uint8_t length = head.length;
  ++mCounters.sentInGts;
  PopHead();
  // The IFS follows the ACK (7.5.1.3).
  mTimer.StartAt(mScheduler.Now() + IfsAfter(length) - phy::kTurnaroundUs);
}

}  // namespace bsn::mac
