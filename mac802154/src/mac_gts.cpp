// GTSs inside the Mac (802.15.4-2006 7.1.7 MLME-GTS, 7.5.7): on a device,
// the GTS request command through the Mac's CAP access (slotted CSMA-CA,
// ACK wait, retries), the answer from the tracked beacons' descriptors
// (GtsDevice), data in its transmit GTS and the receiver on in its receive
// GTS; on the PAN coordinator (MLME-START with gtsPermit), the GtsManager
// as the beacon's superframe and GTS fields, MLME-GTS.indication for each
// allocation and deallocation, and data for a device in its receive GTS.
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

Status Mac::SetBeaconContent(BeaconContent* aContent) {
  if (aContent != nullptr && mGtsCoordinator) return Status::kInvalidParameter;
  mBeaconContent = aContent;
  return Status::kSuccess;
}

// After a successful MLME-START with beacons.
void Mac::StartGts(const MlmeStartParams& aParams) {
  mGts.Reset();
  mGtsCoordinator = aParams.gtsPermit;
  if (mGtsCoordinator) mGtsManager.Reset(SuperframeTiming(aParams.beaconOrder, aParams.superframeOrder));
}

Status Mac::MlmeGtsRequest(const GtsCharacteristics& aCharacteristics) {
  if (mPib.shortAddress >= kShortAddressUseExtended) return Status::kNoShortAddress;
  if (!mTracker.IsSynchronised()) return Status::kNoBeacon;
  if (mGtsRequestInFlight || mGts.IsRequestPending()) return Status::kInvalidParameter;
  if (aCharacteristics.allocation) {
    if (aCharacteristics.length == 0 || aCharacteristics.length > 15) return Status::kInvalidParameter;
  } else if (!(aCharacteristics.receiveOnly ? mGts.HasReceiveGts() : mGts.HasTransmitGts())) {
    return Status::kInvalidParameter;
  }
  // GTS request command (7.3.9.1): to the PAN coordinator (no destination
  // address), from the short address, ACK requested.
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kCommand);
  frame.ackRequest = true;
  frame.sequence = NextDsn();
  frame.srcPanId = mPib.panId;
  frame.src = MacAddress::Short(mPib.shortAddress);
  frame.command.id = CommandId::kGtsRequest;
  frame.command.gts = aCharacteristics;
  const Error error = EnqueueFrame(frame, TxPurpose::kGtsRequest, 0, -1, DefaultSecurity());
  if (error == Error::kNoBufs) return Status::kTransactionOverflow;
  if (error == Error::kSecurity) return mLastSecurityStatus;
  if (error != Error::kNone) return Status::kInvalidParameter;
  mGtsRequestInFlight = true;
  mGtsRequest = aCharacteristics;
  return Status::kSuccess;
}

// The command was acknowledged (or not): an allocation now waits for its
// descriptor; a deallocation is done (7.5.7.4: the device stops using the
// GTS as soon as the coordinator acknowledged the request).
void Mac::HandleGtsRequestTxDone(Status aStatus) {
  mGtsRequestInFlight = false;
  if (aStatus != Status::kSuccess) {
    mUpper.HandleMlmeGtsConfirm(mGtsRequest, aStatus);
    return;
  }
  mGts.ExpectAnswer(mGtsRequest, mPib.shortAddress);
  if (mGtsRequest.allocation) return;
  if (!mGtsRequest.receiveOnly) mGts.FlushQueue(Status::kInvalidGts);
  mUpper.HandleMlmeGtsConfirm(mGtsRequest, Status::kSuccess);
  UpdateReceiver();
}

// Coordinator: a request from a device with a short address (7.5.7.2). A
// denial reaches the device through the beacon only; the upper layer hears
// of allocations and deallocations.
void Mac::HandleGtsRequestFrame(const Frame& aFrame) {
  if (!mGtsCoordinator || !aFrame.src.IsShort() || aFrame.src.shortAddress >= kShortAddressUseExtended) return;
  const GtsIndication result = mGtsManager.HandleRequest(aFrame.src.shortAddress, aFrame.command.gts);
  if (result.status != Status::kSuccess) return;
  mUpper.HandleMlmeGtsIndication(result.device, result.characteristics);
}

// Coordinator: a data frame whose SFD falls inside its sender's transmit
// GTS of this superframe keeps that GTS from expiring (7.5.7.6).
void Mac::NoteGtsUse(const Frame& aFrame, const phy::RxFrame& aRx) {
  if (!mGtsCoordinator || !aFrame.src.IsShort()) return;
  const Gts* gts = mGtsManager.Find(aFrame.src.shortAddress, false);
  if (gts == nullptr) return;
  const SuperframeSync sync = mBeaconTx.CurrentSync();
  const TimeUs start = sync.beaconStart + sync.timing.SlotStartUs(gts->startSlot);
  const TimeUs end = start + sync.timing.SlotDurationUs() * gts->length;
  if (aRx.sfdTime >= start && aRx.sfdTime < end) mGtsManager.NoteUsed(aFrame.src.shortAddress, false);
}

// Coordinator, after each beacon: the head frame's device gets its receive
// GTS of this superframe (frames queue in order; one device per superframe).
// A receive GTS the coordinator sends in counts as used.
void Mac::ServeReceiveGts() {
  if (!mGtsCoordinator) return;
  while (mGts.Queued() > 0 && !mGts.OwnsRadio() && !mGts.WantsReceiver()) {
    const ShortAddress owner = mGts.FrontOwner();
    const Gts* gts = mGtsManager.Find(owner, true);
    if (gts == nullptr) {
      mGts.DropFront(Status::kInvalidGts);  // expired or given back since the request
      continue;
    }
    const SuperframeSync sync = mBeaconTx.CurrentSync();
    const TimeUs start = sync.beaconStart + sync.timing.SlotStartUs(gts->startSlot);
    mGts.ServeWindow(start, start + sync.timing.SlotDurationUs() * gts->length, owner);
    mGtsManager.NoteUsed(owner, true);
    return;
  }
}

// MCPS-DATA.request with TxOptions GTS (7.1.1.1, 7.5.7.3): the frame is
// written now (secured when asked) and waits for its GTS.
Status Mac::McpsDataInGts(Frame& aFrame, const ::bsn::mac::McpsDataRequest& aRequest) {
  ShortAddress owner = GtsDevice::kAnyWindow;
  if (mGtsCoordinator) {
    if (!aFrame.dst.IsShort() || mGtsManager.Find(aFrame.dst.shortAddress, true) == nullptr) {
      return Status::kInvalidGts;
    }
    owner = aFrame.dst.shortAddress;
  } else if (!mTracker.IsSynchronised() || !mGts.HasTransmitGts()) {
    return Status::kInvalidGts;
  }
  aFrame.sequence = NextDsn();
  uint8_t psdu[kMaxPsduLength];
  uint8_t length = 0;
  const Error error = WriteTxFrame(aFrame, mFrameSecurity != nullptr ? &aRequest.security : nullptr, psdu, length);
  if (error == Error::kSecurity) return mLastSecurityStatus;
  if (error != Error::kNone) return Status::kInvalidParameter;
  if (mGts.Queue(psdu, length, aRequest.msduHandle, owner) != Error::kNone) return Status::kTransactionOverflow;
  return Status::kSuccess;
}

void Mac::HandleGtsConfirm(const GtsCharacteristics& aCharacteristics, Status aStatus) {
  mUpper.HandleMlmeGtsConfirm(aCharacteristics, aStatus);
}

// Device: the coordinator took a GTS back (expiry, 7.5.7.6); frames waiting
// for a transmit GTS that is gone end INVALID_GTS.
void Mac::HandleGtsDeallocated(bool aReceiveOnly) {
  if (!aReceiveOnly) mGts.FlushQueue(Status::kInvalidGts);
  GtsCharacteristics gone;
  gone.receiveOnly = aReceiveOnly;
  mUpper.HandleMlmeGtsIndication(mPib.shortAddress, gone);
  UpdateReceiver();
}

void Mac::HandleGtsFrameDone(uint8_t aHandle, Status aStatus, TimeUs aSfdTime, uint8_t aRetries) {
  switch (aStatus) {
    case Status::kSuccess: ++mCounters.txSuccess; break;
    case Status::kNoAck: ++mCounters.txNoAck; break;
    default: break;
  }
  mCounters.txRetries += aRetries;
  const McpsDataConfirm confirm{aHandle, aStatus, aSfdTime, aRetries};
  mUpper.HandleMcpsDataConfirm(confirm);
}

void Mac::HandleGtsReceiveWindow(bool aOpen) {
  (void)aOpen;
  UpdateReceiver();
}

void Mac::HandleGtsExpired(const Gts& aGts) {
  GtsCharacteristics gone;
  gone.length = aGts.length;
  gone.receiveOnly = aGts.receiveOnly;
  mUpper.HandleMlmeGtsIndication(aGts.device, gone);
}

}  // namespace bsn::mac
