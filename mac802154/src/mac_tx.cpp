// The transmit path: a FIFO of frames, each sent with unslotted CSMA-CA
// (7.5.1.4), acknowledged or retransmitted up to macMaxFrameRetries times
// (7.5.6.4), then confirmed to the feature that queued it.
#include <cstring>

#include "bsn/mac/mac.hpp"

namespace bsn::mac {

Error Mac::EnqueueFrame(Frame& aFrame, TxPurpose aPurpose, uint8_t aHandle, int8_t aTransaction,
                        const McpsSecurity* aSecurity) {
  if (mQueueCount == kTxQueueCapacity) {
    ++mCounters.txQueueOverflows;
    return Error::kNoBufs;
  }
  TxJob& job = mQueue[(mQueueHead + mQueueCount) % kTxQueueCapacity];
  BSN_RETURN_IF_ERROR(WriteTxFrame(aFrame, aSecurity, job.psdu, job.length));
  job.sequence = aFrame.sequence;
  job.ackRequest = aFrame.ackRequest;
  job.purpose = aPurpose;
  job.handle = aHandle;
  job.transaction = aTransaction;
  job.dst = aFrame.dst;
  ++mQueueCount;
  StartNextTx();
  return Error::kNone;
}

void Mac::StartNextTx() {
  if (mTxState != TxState::kIdle || mQueueCount == 0) return;
  mCurrent = mQueue[mQueueHead];
  mQueueHead = static_cast<uint8_t>((mQueueHead + 1) % kTxQueueCapacity);
  --mQueueCount;
  mRetries = 0;
  UpdateReceiver();
  StartCsma(true);
}

void Mac::StartCsma(bool aFirstAttempt) {
  (void)aFirstAttempt;
  if (BeaconEnabled()) {
    StartSlotted();
    return;
  }
  mCsma.Start(mPib.minBe, mPib.maxBe, mPib.maxCsmaBackoffs, mPib.battLifeExt);
  ScheduleBackoff(mIfsUntil);
}

// Step (2) of Figure 68: wait random(2^BE - 1) unit backoff periods; the
// first wait also respects the interframe space after our last frame.
void Mac::ScheduleBackoff(TimeUs aNotBefore) {
  const uint32_t periods = mCsma.DrawBackoffPeriods(mRng);
  const TimeUs now = mScheduler.Now();
  if (mTrace != nullptr) mTrace->HandleCsmaBackoff(mCsma.Nb(), mCsma.Be(), periods, now);
  TimeUs fire = now + static_cast<TimeUs>(periods) * kUnitBackoffUs;
  if (fire < aNotBefore) fire = aNotBefore;
  mTxState = TxState::kBackoff;
  mBackoffTimer.StartAt(fire);
}

void Mac::HandleBackoffTimer() {
  if (mSlottedFailure != Status::kSuccess) {
    const Status status = mSlottedFailure;
    mSlottedFailure = Status::kSuccess;
    FinishCurrent(status, false);
    return;
  }
  if (mRadioOp != RadioOp::kNone) {
    mCcaDeferred = true;  // an ACK is going out; assess the channel right after it
    return;
  }
  DoCca();
}

// Step (3): CCA.
void Mac::DoCca() {
  if (!mRadio.IsReceiving()) IgnoreError(mRadio.Receive());
  if (mRadio.Cca() != Error::kNone) {
    mCcaDeferred = true;
    return;
  }
  mRadioOp = RadioOp::kCca;
  mTxState = TxState::kCca;
}

void Mac::TransmitCurrent() {
  if (mTrace != nullptr) mTrace->HandleTxStart(mCurrent.sequence, mRetries, mScheduler.Now());
  if (mRadio.Transmit(mCurrent.psdu, mCurrent.length) != Error::kNone) {
    // The radio is busy (an ACK we owe): assess the channel again after it.
    mCcaDeferred = true;
    return;
  }
  ++mCounters.txFrames;
  mRadioOp = RadioOp::kTx;
  mTxState = TxState::kTransmitting;
}

void Mac::HandleAckTimer() {
  if (mTxState != TxState::kWaitAck) return;
  if (mRetries < mPib.maxFrameRetries) {
    ++mRetries;
    ++mCounters.txRetries;
    StartCsma(false);
    return;
  }
  FinishCurrent(Status::kNoAck, false);
}

void Mac::AfterRadioOp() {
  if (mRadioOp != RadioOp::kNone) return;
  if (mCcaDeferred && (mTxState == TxState::kBackoff || mTxState == TxState::kCca) && !mBackoffTimer.IsRunning()) {
    mCcaDeferred = false;
    DoCca();
    if (mRadioOp != RadioOp::kNone) return;
  }
  UpdateReceiver();
}

void Mac::FinishCurrent(Status aStatus, bool aFramePending) {
  mAckTimer.Stop();
  mBackoffTimer.Stop();
  mCcaDeferred = false;
  mWaitingForBeacon = false;
  mSlottedFailure = Status::kSuccess;
  mTxState = TxState::kIdle;
  switch (aStatus) {
    case Status::kSuccess: ++mCounters.txSuccess; break;
    case Status::kNoAck: ++mCounters.txNoAck; break;
    case Status::kChannelAccessFailure: ++mCounters.txChannelAccessFailures; break;
    default: break;
  }
  if (mTrace != nullptr) mTrace->HandleTxResult(mCurrent.sequence, aStatus, mScheduler.Now());
  const TxJob job = mCurrent;
  HandleTxComplete(job, aStatus, aFramePending);
  StartNextTx();
  UpdateReceiver();
}

// A device that asked to associate again before it polled for the first
// answer has two waiting; once one is delivered the other is stale. Left
// queued it would expire and be reported as never delivered, and the upper
// layer would free the address of a device that holds it. Dropped without a
// report (the device's association was reported by the delivered one).
void Mac::DropStaleAssociationResponses(const MacAddress& aDevice) {
  for (int index = mIndirect.FindFirst(aDevice); index >= 0; index = mIndirect.FindFirst(aDevice)) {
    if (mIndirect.At(index).kind != TransactionKind::kAssociationResponse) break;  // data waits on
    mIndirect.Remove(index);
  }
}

void Mac::HandleTxComplete(const TxJob& aJob, Status aStatus, bool aFramePending) {
  switch (aJob.purpose) {
    case TxPurpose::kData: {
      const McpsDataConfirm confirm{aJob.handle, aStatus, mLastSfdTime, mRetries};
      mUpper.HandleMcpsDataConfirm(confirm);
      break;
    }
    case TxPurpose::kIndirect: {
      Transaction& transaction = mIndirect.At(aJob.transaction);
      transaction.inFlight = false;
      // Delivered, or given up: either way the transaction ends here; a
      // failed delivery is reported with its status (NO_ACK, CHANNEL_ACCESS_FAILURE).
      const Transaction copy = transaction;
      mIndirect.Remove(aJob.transaction);
      if (aStatus == Status::kSuccess && copy.kind == TransactionKind::kAssociationResponse) {
        DropStaleAssociationResponses(copy.dst);
      }
      ScheduleIndirectExpiry();
      ReportTransaction(copy, aStatus);
      break;
    }
    case TxPurpose::kAssociationRequest:
    case TxPurpose::kAssociationPoll:
      HandleAssociationTxDone(aJob.purpose, aStatus, aFramePending);
      break;
    case TxPurpose::kDataRequest:
      HandlePollTxDone(aStatus, aFramePending);
      break;
    case TxPurpose::kDisassociation: {
      // A device leaving considers itself disassociated whatever the
      // outcome (7.5.3.2).
      const bool fromDevice = !mPib.panCoordinator;
      if (fromDevice) ClearAssociation();
      mUpper.HandleMlmeDisassociateConfirm(aStatus, aJob.dst);
      break;
    }
    case TxPurpose::kRealignment:
      mUpper.HandleMlmeCommStatusIndication(aJob.dst, aStatus);
      break;
    case TxPurpose::kGtsRequest:
      HandleGtsRequestTxDone(aStatus);
      break;
    case TxPurpose::kBeacon:
    case TxPurpose::kBeaconRequest:
    case TxPurpose::kOrphanNotification:
      break;  // scan timing goes on regardless
  }
}

}  // namespace bsn::mac
