// The receive path, as named steps: parse (FCS and structure), promiscuous
// hand-off, ACK matching, filtering (7.5.6.2), acknowledgment (7.5.6.4),
// duplicate rejection, then dispatch by frame type.
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

void Mac::HandleRxDone(const phy::RxFrame& aRx) {
  // Slot frames of a streaming schedule are its own (group ACK, no per-frame ACK).
  if (mScheduleClient != nullptr && mScheduleClient->HandleScheduleRxFrame(aRx)) return;
  Frame frame;
  const Error error = ParseFrame(ByteView(aRx.psdu, aRx.length), frame);
  if (error == Error::kBadFcs) {
    ++mCounters.rxFcsErrors;
    return;
  }
  if (error != Error::kNone) {
    ++mCounters.rxMalformed;
    return;
  }
  // A device following a beacon: the tracker sees the beacon first (timing,
  // loss, resync); it still goes up as MLME-BEACON-NOTIFY below.
  if (mTracker.IsTracking()) (void)mTracker.HandleRxFrame(aRx);
  if (mPib.promiscuousMode) {
    // Sniffing: every good frame goes up as it is, nothing is acknowledged (7.5.6.5).
    ++mCounters.rxFrames;
    const McpsDataIndication indication{frame.EffectiveSrcPanId(), frame.src, frame.dstPanId, frame.dst,
                                        frame.macPayload, aRx.lqi, aRx.rssiDbm, frame.sequence, aRx.sfdTime};
    mUpper.HandleMcpsDataIndication(indication);
    return;
  }
  if (frame.IsAck()) {
    ++mCounters.rxAcks;
    if (mTxState == TxState::kWaitAck && frame.sequence == mCurrent.sequence) {
      FinishCurrent(Status::kSuccess, frame.framePending);
    }
    return;
  }
  if (!PassesFilter(frame)) {
    ++mCounters.rxFiltered;
    return;
  }
  ++mCounters.rxFrames;
  if (frame.ackRequest && !frame.dst.IsBroadcast() && !frame.dst.IsNone()) SendAck(frame);
  // Security step (mac_security_step.cpp): before duplicate rejection, so a
  // forged sequence number cannot suppress the real sender's next frame.
  uint8_t plain[kMaxPsduLength];
  if (!UnsecureRxFrame(aRx, plain, frame)) return;
  // Frames without a source address (beacon requests) cannot be told apart
  // by source, so only addressed senders are checked for duplicates.
  if ((frame.IsData() || frame.IsCommand()) && !frame.src.IsNone() &&
      mDuplicates.IsDuplicate(frame.src, frame.sequence)) {
    ++mCounters.rxDuplicates;  // acknowledged again above, not delivered twice
    return;
  }
  if (frame.IsBeacon()) {
    HandleBeaconFrame(frame, aRx);
  } else if (frame.IsData()) {
    HandleDataFrame(frame, aRx);
  } else if (frame.IsCommand()) {
    HandleCommandFrame(frame, aRx);
  }
}

// Third-level filtering (7.5.6.2).
bool Mac::PassesFilter(const Frame& aFrame) const {
  if (mScanning && mScan.type != ScanType::kOrphan) {
    // During an ED/active scan only beacons are of interest (7.5.2.1.2).
    return aFrame.IsBeacon();
  }
  if (aFrame.IsBeacon()) {
    // A beacon's source PAN must be ours unless we have none yet.
    return mPib.panId == kBroadcastPanId || aFrame.srcPanId == mPib.panId;
  }
  if (aFrame.hasDstPanId && aFrame.dstPanId != kBroadcastPanId && aFrame.dstPanId != mPib.panId) return false;
  if (aFrame.dst.IsShort()) {
    return aFrame.dst.shortAddress == kBroadcastShortAddress || aFrame.dst.shortAddress == mPib.shortAddress;
  }
  if (aFrame.dst.IsExtended()) return aFrame.dst.extendedAddress == mExtendedAddress;
  // No destination: only a PAN coordinator accepts, from its own PAN.
  return mPib.panCoordinator && aFrame.EffectiveSrcPanId() == mPib.panId;
}

// The ACK goes out from here: the radio starts it one aTurnaroundTime after
// the received frame ended (radio.hpp), which is the timing 7.5.6.4.2 asks.
// Frame pending tells a polling device that a transaction waits (7.5.6.3).
void Mac::SendAck(const Frame& aFrame) {
  const bool isDataRequest = aFrame.IsCommand() && aFrame.command.id == CommandId::kDataRequest;
  const bool pending = isDataRequest && mIndirect.FindFirst(aFrame.src) >= 0;
  ByteWriter writer(mAckPsdu, sizeof(mAckPsdu));
  if (WriteAck(aFrame.sequence, pending, writer) != Error::kNone) return;
  if (mRadioOp != RadioOp::kNone) return;  // mid-CCA or transmitting: the sender will retry
  if (mRadio.Transmit(mAckPsdu, static_cast<uint8_t>(writer.Length())) != Error::kNone) return;
  mRadioOp = RadioOp::kAck;
  ++mCounters.txFrames;
  ++mCounters.txAcks;
}

void Mac::HandleDataFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  const McpsDataIndication indication{aFrame.EffectiveSrcPanId(), aFrame.src, aFrame.dstPanId, aFrame.dst,
                                      aFrame.payload, aRx.lqi, aRx.rssiDbm, aFrame.sequence, aRx.sfdTime};
  mUpper.HandleMcpsDataIndication(indication);
  if (mPollState == PollState::kWaitFrame) FinishPoll(Status::kSuccess);
}

void Mac::HandleBeaconFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  PanDescriptor pan;
  pan.coordAddress = aFrame.src;
  pan.coordPanId = aFrame.srcPanId;
  pan.logicalChannel = aRx.channel;
  pan.superframe = aFrame.beacon.superframe;
  pan.gtsPermit = aFrame.beacon.gtsPermit;
  pan.linkQuality = aRx.lqi;
  pan.rssiDbm = aRx.rssiDbm;
  pan.timestamp = aRx.sfdTime;
  if (mScanning && mScan.type == ScanType::kActive) {
    // One descriptor per (PAN, coordinator); the list is bounded.
    bool known = false;
    for (uint8_t i = 0; i < mScan.resultListSize; ++i) {
      const PanDescriptor& d = mScan.panDescriptors[i];
      if (d.coordPanId == pan.coordPanId && d.coordAddress == pan.coordAddress && d.logicalChannel == pan.logicalChannel) {
        known = true;
      }
    }
    if (!known && mScan.resultListSize < kMaxPanDescriptors) mScan.panDescriptors[mScan.resultListSize++] = pan;
  }
  mUpper.HandleMlmeBeaconNotifyIndication(pan, aFrame.payload);
}

void Mac::HandleCommandFrame(const Frame& aFrame, const phy::RxFrame& aRx) {
  (void)aRx;
  switch (aFrame.command.id) {
    case CommandId::kBeaconRequest:
      // A beacon-enabled coordinator keeps to its periodic beacons (7.5.2.1.2).
      if (mPib.coordinator && !mBeaconTx.IsRunning()) SendBeacon();
      break;
    case CommandId::kAssociationRequest: HandleAssociationRequestFrame(aFrame); break;
    case CommandId::kAssociationResponse: HandleAssociationResponseFrame(aFrame); break;
    case CommandId::kDisassociationNotification: HandleDisassociationFrame(aFrame); break;
    case CommandId::kDataRequest: HandleDataRequestFrame(aFrame); break;
    case CommandId::kOrphanNotification:
      if (mPib.panCoordinator && aFrame.src.IsExtended()) mUpper.HandleMlmeOrphanIndication(aFrame.src.extendedAddress);
      break;
    case CommandId::kCoordinatorRealignment: HandleRealignmentForScan(aFrame); break;
    case CommandId::kPanIdConflictNotification:
    case CommandId::kGtsRequest:
      break;  // beacon-enabled PAN features, not implemented
  }
}

// A beacon in answer to a beacon request (7.5.2.1.2): nonbeacon
// superframe (BO = SO = 15), sent with CSMA-CA, no ACK.
void Mac::SendBeacon() {
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kBeacon);
  frame.sequence = mPib.bsn++;
  frame.src = OwnAddress(PreferredSourceMode());
  frame.srcPanId = mPib.panId;
  frame.beacon.superframe.beaconOrder = 15;
  frame.beacon.superframe.superframeOrder = 15;
  frame.beacon.superframe.finalCapSlot = 15;
  frame.beacon.superframe.batteryLifeExtension = mPib.battLifeExt;
  frame.beacon.superframe.panCoordinator = mPib.panCoordinator;
  frame.beacon.superframe.associationPermit = mPib.associationPermit;
  frame.payload = ByteView(mPib.beaconPayload, mPib.beaconPayloadLength);
  IgnoreError(EnqueueFrame(frame, TxPurpose::kBeacon, 0));
}

}  // namespace bsn::mac
