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
      mTimer(aScheduler, &Timer::Member<GtsDevice, &GtsDevice::HandleTimer>, this),
      mReceiveTimer(aScheduler, &Timer::Member<GtsDevice, &GtsDevice::HandleReceiveTimer>, this) {}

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
  ExpectAnswer(aCharacteristics, aOwnAddress);
  return Error::kNone;
}

void GtsDevice::ExpectAnswer(const GtsCharacteristics& aCharacteristics, ShortAddress aOwnAddress) {
  mOwnAddress = aOwnAddress;
  mRequest = aCharacteristics;
  mPending = aCharacteristics.allocation;  // A deallocation needs no descriptor
  mBeaconsWaited = 0;
  if (aCharacteristics.allocation) return;
  if (aCharacteristics.receiveOnly) {
    mRxGts = GtsDescriptor{};
    mReceiveTimer.Stop();
    mInReceiveGts = false;
  } else {
    mTxGts = GtsDescriptor{};
    if (!mInFlight && !mAwaitingAck) mTimer.Stop();
  }
}

void GtsDevice::Clear(Status aStatus) {
  mReceiveTimer.Stop();
  mPending = false;
  mTxGts = GtsDescriptor{};
  mRxGts = GtsDescriptor{};
  mInReceiveGts = false;
  FlushQueue(aStatus);
}

void GtsDevice::Reset() {
  mQueueCount = 0;
  mQueueHead = 0;
  Clear(Status::kSuccess);
  mOwnAddress = 0xffff;
}

// The radio's TxDone for a frame on the air still comes; with mInFlight
// cleared its owner treats it as nobody's.
void GtsDevice::FlushQueue(Status aStatus) {
  mTimer.Stop();
  mAwaitingAck = false;
  mInFlight = false;
  while (mQueueCount > 0) FinishHead(aStatus);
}

void GtsDevice::DropFront(Status aStatus) {
  if (mQueueCount == 0 || mInFlight || mAwaitingAck) return;
  FinishHead(aStatus);
}

Error GtsDevice::Queue(const uint8_t* aPsdu, uint8_t aLength, uint8_t aHandle, ShortAddress aWindowOwner) {
  if (aLength == 0 || aLength > phy::kMaxPsduLength) return Error::kInvalidArgs;
  if (mQueueCount == kQueueCapacity) return Error::kNoBufs;
  Entry& entry = mQueue[(mQueueHead + mQueueCount) % kQueueCapacity];
  for (uint8_t i = 0; i < aLength; ++i) entry.psdu[i] = aPsdu[i];
  entry.length = aLength;
  entry.retries = 0;
  entry.handle = aHandle;
  entry.windowOwner = aWindowOwner;
  ++mQueueCount;
  return Error::kNone;
}

// A descriptor for this device in either direction: the answer to a
// pending request, a reallocation (moved), or the GTS taken back (start 0).
void GtsDevice::ApplyDescriptor(const GtsDescriptor& aDescriptor, bool& aAnswered) {
  GtsDescriptor& mine = aDescriptor.receiveOnly ? mRxGts : mTxGts;
  const bool answers = mPending && mRequest.allocation && mRequest.receiveOnly == aDescriptor.receiveOnly;
  if (aDescriptor.startSlot == 0) {
    if (answers) {
      mPending = false;
      aAnswered = true;
      mObserver.HandleGtsConfirm(mRequest, Status::kDenied);
    } else if (mine.length > 0) {
      mine = GtsDescriptor{};  // Expired or taken back by the coordinator
      if (aDescriptor.receiveOnly) {
        mReceiveTimer.Stop();
        mInReceiveGts = false;
      }
      mObserver.HandleGtsDeallocated(aDescriptor.receiveOnly);
    }
    return;
  }
  const bool wasNew = mine.length == 0;
  mine = aDescriptor;
  if (answers && wasNew) {
    mPending = false;
    aAnswered = true;
    mObserver.HandleGtsConfirm(mRequest, Status::kSuccess);
  }
}

void GtsDevice::HandleBeacon(const TrackedBeacon& aBeacon, const SuperframeSync& aSync) {
  mSync = aSync;
  bool answered = false;
  for (uint8_t i = 0; i < aBeacon.fields.gtsCount; ++i) {
    const GtsDescriptor& d = aBeacon.fields.gts[i];
    if (d.shortAddress == mOwnAddress) ApplyDescriptor(d, answered);
  }
  if (mPending && !answered && ++mBeaconsWaited >= kGtsDescPersistenceTime) {
    mPending = false;
    mObserver.HandleGtsConfirm(mRequest, Status::kNoData);
  }
  const TimeUs slot = aSync.timing.SlotDurationUs();
  if (mRxGts.length > 0) {
    // Receiver on from the GTS's first slot boundary to its end (the
    // coordinator's SHR comes aTurnaroundTime after the boundary at the earliest).
    const TimeUs open = aBeacon.shrStart + aSync.timing.SlotStartUs(mRxGts.startSlot);
    mReceiveEnd = open + slot * mRxGts.length;
    mReceiveTimer.StartAt(open);
  }
  if (mTxGts.length == 0) return;
  // The first SHR on the GTS's first slot boundary (the radio adds aTurnaroundTime).
  const TimeUs start = aBeacon.shrStart + aSync.timing.SlotStartUs(mTxGts.startSlot);
  ServeWindow(start, start + slot * mTxGts.length, kAnyWindow);
}

void GtsDevice::ServeWindow(TimeUs aStart, TimeUs aEnd, ShortAddress aOwner) {
  if (mInFlight || mAwaitingAck) return;
  mGtsEnd = aEnd;
  mWindowOwner = aOwner;
  mTimer.StartAt(aStart - phy::kTurnaroundUs);
}

void GtsDevice::HandleReceiveTimer() {
  const bool open = mScheduler.Now() < mReceiveEnd;
  if (open) mReceiveTimer.StartAt(mReceiveEnd);
  if (open == mInReceiveGts) return;
  mInReceiveGts = open;
  mObserver.HandleGtsReceiveWindow(open);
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
      FinishHead(Status::kNoAck);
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

void GtsDevice::FinishHead(Status aStatus) {
  const Entry& head = mQueue[mQueueHead];
  const uint8_t handle = head.handle;
  const uint8_t retries = head.retries;
  PopHead();
  mObserver.HandleGtsFrameDone(handle, aStatus, mLastSfdTime, retries);
}

// The transaction (frame, and its ACK aTurnaroundTime later when one is
// requested) and its IFS must end within the GTS (7.5.7.3).
void GtsDevice::SendHeadOrStop() {
  if (mQueueCount == 0) return;
  const Entry& head = mQueue[mQueueHead];
  if (head.windowOwner != mWindowOwner) return;  // another device's window (coordinator side)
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
  if (!mInFlight) return;
  mInFlight = false;
  mLastSfdTime = aSfdTime;
  const uint8_t length = mQueue[mQueueHead].length;
  if (aStatus == Error::kNone) {
    if (HeadWantsAck()) {
      mAwaitingAck = true;
      if (!mRadio.IsReceiving()) IgnoreError(mRadio.Receive());
      mTimer.StartAt(mScheduler.Now() + kAckWaitUs);
      return;
    }
    ++mCounters.sentInGts;
    FinishHead(Status::kSuccess);
  }
  // The next frame after the IFS, less the turnaround the radio adds.
  mTimer.StartAt(mScheduler.Now() + IfsAfter(length) - phy::kTurnaroundUs);
}

bool GtsDevice::HandleAwaitedAck(const phy::RxFrame& aFrame) {
  if (aFrame.length != kAckPsduLength || aFrame.fcs == phy::RxFcs::kInvalid) return false;
  Frame ack;
  if (ParseFrame(ByteView(aFrame.psdu, aFrame.length), ack) != Error::kNone || !ack.IsAck() || !ack.fcsOk) {
    return false;
  }
  const Entry& head = mQueue[mQueueHead];
  if (ack.sequence != head.psdu[2]) return false;  // the sequence number follows the frame control
  mAwaitingAck = false;
  const uint8_t length = head.length;
  ++mCounters.sentInGts;
  FinishHead(Status::kSuccess);
  // The IFS follows the ACK (7.5.1.3).
  mTimer.StartAt(mScheduler.Now() + IfsAfter(length) - phy::kTurnaroundUs);
  return true;
}

}  // namespace bsn::mac
