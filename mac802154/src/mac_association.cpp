// Association (7.5.3.1), disassociation (7.5.3.2) and the coordinator's
// side of orphan realignment (7.5.2.1.4). The coordinator's decision is the
// next layer's: MLME-ASSOCIATE.indication goes up, the response comes back
// through MlmeAssociateResponse and is delivered indirectly.
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

Status Mac::MlmeAssociateRequest(uint8_t aChannel, PanId aCoordPanId, const MacAddress& aCoordAddress,
                                 const CapabilityInfo& aCapability) {
  if (!phy::IsValidChannel(aChannel) || aCoordAddress.IsNone() || aCoordPanId == kBroadcastPanId) {
    return Status::kInvalidParameter;
  }
  if (mAssocState != AssocState::kIdle || mScanning) return Status::kTxActive;
  if (mTxState != TxState::kIdle || mQueueCount > 0) return Status::kTxActive;
  if (mRadio.SetChannel(aChannel) != Error::kNone) return Status::kInvalidParameter;
  // 7.5.3.1: macPANId and the coordinator address are set before the request.
  mPib.panId = aCoordPanId;
  if (aCoordAddress.IsShort()) mPib.coordShortAddress = aCoordAddress.shortAddress;
  if (aCoordAddress.IsExtended()) mPib.coordExtendedAddress = aCoordAddress.extendedAddress;
  mAssocCoordinator = aCoordAddress;
  mAssocPanId = aCoordPanId;

  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.command.id = CommandId::kAssociationRequest;
  frame.command.capability = aCapability;
  frame.sequence = NextDsn();
  frame.ackRequest = true;
  frame.dst = aCoordAddress;
  frame.dstPanId = aCoordPanId;
  frame.src = MacAddress::Extended(mExtendedAddress);  // 7.3.1.1: source PAN 0xffff, extended source
  frame.srcPanId = kBroadcastPanId;
  mAssocState = AssocState::kRequest;
  if (EnqueueFrame(frame, TxPurpose::kAssociationRequest, 0) != Error::kNone) {
    mAssocState = AssocState::kIdle;
    return Status::kTransactionOverflow;
  }
  return Status::kSuccess;
}

void Mac::HandleAssociationTxDone(TxPurpose aPurpose, Status aStatus, bool aFramePending) {
  if (aStatus != Status::kSuccess) {
    FinishAssociation(kBroadcastShortAddress, aStatus);
    return;
  }
  if (aPurpose == TxPurpose::kAssociationRequest) {
    // Acknowledged: give the coordinator macResponseWaitTime to decide,
    // then ask for the answer with a data request (7.5.3.1).
    mAssocState = AssocState::kWaitResponseTime;
    mResponseTimer.StartIn(mPib.ResponseWaitUs());
    return;
  }
  if (!aFramePending) {
    FinishAssociation(kBroadcastShortAddress, Status::kNoData);
    return;
  }
  mAssocState = AssocState::kWaitFrame;
  mResponseTimer.StartIn(mPib.MaxFrameTotalWaitUs());
}

void Mac::HandleAssociationResponseFrame(const Frame& aFrame) {
  if (mAssocState != AssocState::kWaitFrame && mAssocState != AssocState::kPoll &&
      mAssocState != AssocState::kWaitResponseTime) {
    return;
  }
  mResponseTimer.Stop();
  const MacCommand& c = aFrame.command;
  const Status status = static_cast<Status>(c.associationStatus);
  if (status == Status::kSuccess) {
    mPib.shortAddress = c.shortAddress;
    if (aFrame.src.IsExtended()) mPib.coordExtendedAddress = aFrame.src.extendedAddress;
  } else {
    mPib.panId = kBroadcastPanId;
  }
  FinishAssociation(c.shortAddress, status);
}

void Mac::FinishAssociation(ShortAddress aAddress, Status aStatus) {
  if (mAssocState == AssocState::kIdle) return;
  mAssocState = AssocState::kIdle;
  mResponseTimer.Stop();
  if (aStatus != Status::kSuccess && aStatus != Status::kPanAtCapacity && aStatus != Status::kPanAccessDenied) {
    mPib.panId = kBroadcastPanId;
  }
  UpdateReceiver();
  mUpper.HandleMlmeAssociateConfirm(aStatus == Status::kSuccess ? aAddress : kBroadcastShortAddress, aStatus);
}

void Mac::HandleAssociationRequestFrame(const Frame& aFrame) {
  if (!mPib.coordinator || !mPib.associationPermit || !aFrame.src.IsExtended()) return;
  mUpper.HandleMlmeAssociateIndication(aFrame.src.extendedAddress, aFrame.command.capability);
}

Status Mac::MlmeAssociateResponse(ExtendedAddress aDevice, ShortAddress aAssocShortAddress, AssociationStatus aStatus) {
  if (!mPib.coordinator) return Status::kInvalidParameter;
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.command.id = CommandId::kAssociationResponse;
  frame.command.shortAddress = aStatus == AssociationStatus::kSuccess ? aAssocShortAddress : kBroadcastShortAddress;
  frame.command.associationStatus = static_cast<uint8_t>(aStatus);
  frame.sequence = 0;  // assigned when sent
  frame.ackRequest = true;
  frame.panIdCompression = true;  // 7.3.2.1: both extended, PAN ID compression
  frame.dst = MacAddress::Extended(aDevice);
  frame.dstPanId = mPib.panId;
  frame.src = MacAddress::Extended(mExtendedAddress);
  uint8_t psdu[kMaxPsduLength];
  ByteWriter writer(psdu, sizeof(psdu));
  if (WriteFrame(frame, writer) != Error::kNone) return Status::kInvalidParameter;
  if (mIndirect.Add(frame.dst, mScheduler.Now() + mPib.TransactionPersistenceUs(), TransactionKind::kAssociationResponse,
                    0, writer.Written()) != Error::kNone) {
    return Status::kTransactionOverflow;
  }
  ScheduleIndirectExpiry();
  return Status::kSuccess;
}

Status Mac::MlmeDisassociateRequest(const MacAddress& aDevice, PanId aDevicePanId, DisassociationReason aReason,
                                    bool aTxIndirect) {
  if (aDevice.IsNone() || aDevicePanId != mPib.panId) return Status::kInvalidParameter;
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.command.id = CommandId::kDisassociationNotification;
  frame.command.disassociationReason = static_cast<uint8_t>(aReason);
  frame.ackRequest = true;
  frame.panIdCompression = true;
  frame.dst = aDevice;
  frame.dstPanId = aDevicePanId;
  frame.src = MacAddress::Extended(mExtendedAddress);  // 7.3.3.1: extended source
  if (aTxIndirect && mPib.coordinator) {
    uint8_t psdu[kMaxPsduLength];
    ByteWriter writer(psdu, sizeof(psdu));
    if (WriteFrame(frame, writer) != Error::kNone) return Status::kInvalidParameter;
    if (mIndirect.Add(aDevice, mScheduler.Now() + mPib.TransactionPersistenceUs(), TransactionKind::kDisassociation, 0,
                      writer.Written()) != Error::kNone) {
      return Status::kTransactionOverflow;
    }
    ScheduleIndirectExpiry();
    return Status::kSuccess;
  }
  frame.sequence = NextDsn();
  const Error error = EnqueueFrame(frame, TxPurpose::kDisassociation, 0, -1, DefaultSecurity());
  if (error != Error::kNone) return error == Error::kSecurity ? mLastSecurityStatus : Status::kTransactionOverflow;
  return Status::kSuccess;
}

void Mac::HandleDisassociationFrame(const Frame& aFrame) {
  if (!aFrame.src.IsExtended()) return;
  // From our coordinator: we are out of the PAN (7.5.3.2).
  const bool fromCoordinator = !mPib.panCoordinator && aFrame.src.extendedAddress == mPib.coordExtendedAddress;
  if (fromCoordinator) ClearAssociation();
  mUpper.HandleMlmeDisassociateIndication(aFrame.src.extendedAddress, aFrame.command.disassociationReason);
}

void Mac::ClearAssociation() {
  mPib.panId = kBroadcastPanId;
  mPib.shortAddress = kBroadcastShortAddress;
  mPib.coordShortAddress = kBroadcastShortAddress;
  mPib.coordExtendedAddress = 0;
  mPib.associatedPanCoord = false;
}

Status Mac::MlmeOrphanResponse(ExtendedAddress aOrphan, ShortAddress aShortAddress, bool aAssociatedMember) {
  if (!mPib.panCoordinator) return Status::kInvalidParameter;
  if (!aAssociatedMember) return Status::kSuccess;  // not ours: stay silent (7.5.2.1.4)
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.command.id = CommandId::kCoordinatorRealignment;
  frame.command.panId = mPib.panId;
  frame.command.coordinatorShortAddress = mPib.shortAddress;
  frame.command.channel = mRadio.GetChannel();
  frame.command.shortAddress = aShortAddress;
  frame.sequence = NextDsn();
  frame.ackRequest = true;
  frame.dst = MacAddress::Extended(aOrphan);  // 7.3.8.1: destination PAN 0xffff
  frame.dstPanId = kBroadcastPanId;
  frame.src = MacAddress::Extended(mExtendedAddress);
  frame.srcPanId = mPib.panId;
  if (EnqueueFrame(frame, TxPurpose::kRealignment, 0) != Error::kNone) return Status::kTransactionOverflow;
  return Status::kSuccess;
}

}  // namespace bsn::mac
