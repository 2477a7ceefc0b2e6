// Indirect transmission (7.5.6.3): the coordinator holds transactions
// until the device polls with a data request or macTransactionPersistenceTime
// runs out (TRANSACTION_EXPIRED); the device side polls (MLME-POLL) and
// keeps its receiver on only while it waits for the pending frame.
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

void Mac::HandleDataRequestFrame(const Frame& aFrame) {
  if (mIndirect.Size() == 0) return;
  const int index = mIndirect.FindFirst(aFrame.src);
  if (index < 0) return;
  Transaction& transaction = mIndirect.At(index);
  Frame frame;
  if (ParseFrame(ByteView(transaction.psdu, transaction.length), frame) != Error::kNone) {
    mIndirect.Remove(index);  // cannot happen: we wrote it
    return;
  }
  frame.sequence = NextDsn();
  transaction.inFlight = true;
  // More for the same device after this one: say so (7.2.1.1.3).
  frame.framePending = mIndirect.FindFirst(aFrame.src) >= 0;
  // Association responses precede the node's key; data and disassociation
  // notifications are secured (InstallDefaultSecurityLevels).
  const McpsSecurity* security =
      transaction.kind == TransactionKind::kAssociationResponse ? nullptr : DefaultSecurity();
  if (EnqueueFrame(frame, TxPurpose::kIndirect, transaction.handle, static_cast<int8_t>(index), security) !=
      Error::kNone) {
    transaction.inFlight = false;  // the device will poll again
    ScheduleIndirectExpiry();      // its expiry counts again
  }
}

void Mac::ScheduleIndirectExpiry() {
  const TimeUs earliest = mIndirect.EarliestExpiry();
  if (earliest == kTimeNever) {
    mIndirectTimer.Stop();
  } else {
    mIndirectTimer.StartAt(earliest);
  }
}

void Mac::HandleIndirectTimer() {
  for (int index = mIndirect.FindExpired(mScheduler.Now()); index >= 0;
       index = mIndirect.FindExpired(mScheduler.Now())) {
    const Transaction expired = mIndirect.At(index);
    mIndirect.Remove(index);
    ++mCounters.transactionsExpired;
    ReportTransaction(expired, Status::kTransactionExpired);
  }
  ScheduleIndirectExpiry();
}

void Mac::ReportTransaction(const Transaction& aTransaction, Status aStatus) {
  switch (aTransaction.kind) {
    case TransactionKind::kData: {
      const McpsDataConfirm confirm{aTransaction.handle, aStatus, mLastSfdTime, mRetries};
      mUpper.HandleMcpsDataConfirm(confirm);
      break;
    }
    case TransactionKind::kAssociationResponse:
      mUpper.HandleMlmeCommStatusIndication(aTransaction.dst, aStatus);
      break;
    case TransactionKind::kDisassociation:
      mUpper.HandleMlmeDisassociateConfirm(aStatus, aTransaction.dst);
      break;
  }
}

Status Mac::MlmePollRequest(const MacAddress& aCoordAddress, PanId aCoordPanId) {
  if (aCoordAddress.IsNone()) return Status::kInvalidParameter;
  if (mPollState != PollState::kIdle || mAssocState != AssocState::kIdle || mScanning) return Status::kTxActive;
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.command.id = CommandId::kDataRequest;
  frame.sequence = NextDsn();
  frame.ackRequest = true;
  frame.dst = aCoordAddress;
  frame.dstPanId = aCoordPanId;
  frame.src = OwnAddress(PreferredSourceMode());
  frame.srcPanId = mPib.panId;
  frame.panIdCompression = aCoordPanId == mPib.panId;
  mPollState = PollState::kRequest;
  mPollCoordinator = aCoordAddress;
  const Error error = EnqueueFrame(frame, TxPurpose::kDataRequest, 0, -1, DefaultSecurity());
  if (error != Error::kNone) {
    mPollState = PollState::kIdle;
    return error == Error::kSecurity ? mLastSecurityStatus : Status::kTransactionOverflow;
  }
  return Status::kSuccess;
}

void Mac::HandlePollTxDone(Status aStatus, bool aFramePending) {
  if (aStatus != Status::kSuccess) {
    FinishPoll(aStatus);
  } else if (!aFramePending) {
    FinishPoll(Status::kNoData);
  } else {
    // Receiver stays on for macMaxFrameTotalWaitTime (7.5.6.3).
    mPollState = PollState::kWaitFrame;
    mResponseTimer.StartIn(mPib.MaxFrameTotalWaitUs());
  }
}

void Mac::FinishPoll(Status aStatus) {
  if (mPollState == PollState::kIdle) return;
  mPollState = PollState::kIdle;
  mResponseTimer.Stop();
  UpdateReceiver();
  mUpper.HandleMlmePollConfirm(aStatus);
}

void Mac::HandleResponseTimer() {
  if (mPollState == PollState::kWaitFrame) {
    FinishPoll(Status::kNoData);
    return;
  }
  if (mAssocState == AssocState::kWaitResponseTime) {
    // Ask the coordinator for the association response (7.5.3.1).
    Frame frame;
    frame.type = static_cast<uint8_t>(FrameType::kCommand);
    frame.command.id = CommandId::kDataRequest;
    frame.sequence = NextDsn();
    frame.ackRequest = true;
    frame.dst = mAssocCoordinator;
    frame.dstPanId = mAssocPanId;
    frame.src = MacAddress::Extended(mExtendedAddress);
    frame.panIdCompression = true;
    mAssocState = AssocState::kPoll;
    const Error error = EnqueueFrame(frame, TxPurpose::kAssociationPoll, 0, -1, DefaultSecurity());
    if (error != Error::kNone) {
      FinishAssociation(kBroadcastShortAddress,
                        error == Error::kSecurity ? mLastSecurityStatus : Status::kTransactionOverflow);
    }
    return;
  }
  if (mAssocState == AssocState::kWaitFrame) FinishAssociation(kBroadcastShortAddress, Status::kNoData);
}

}  // namespace bsn::mac
