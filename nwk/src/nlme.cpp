// NLME sequencing (05-3474 3.6.1): formation, permit joining, discovery and
// join by association, router start, admission, leave, rejoin.
#include "bsn/nwk/nlme.hpp"

#include "bsn/nwk/nwk_beacon.hpp"

namespace bsn::nwk {
namespace {

constexpr uint8_t kNoResponse = 0xff;  // association: no response from the parent
constexpr TimeUs kLeaveFlushTime = Milliseconds(50);  // let the leave frames go out before the MAC reset

}  // namespace

Nlme::Nlme(Scheduler& aScheduler, MlmeSap& aMlme, NwkDataService& aData, Rng& aRng, NlmeObserver& aObserver)
    : mScheduler(aScheduler),
      mMlme(aMlme),
      mData(aData),
      mRng(aRng),
      mObserver(aObserver),
      mTimer(aScheduler, &Timer::Member<Nlme, &Nlme::HandleTimer>, this),
      mPermitTimer(aScheduler, &Timer::Member<Nlme, &Nlme::HandlePermitTimer>, this) {
  mData.SetCommandObserver(this);
}

uint8_t Nlme::Capability() const {
  uint8_t capability = kCapabilityAllocateAddress;
  if (IsRouterRole()) capability |= kCapabilityFullFunctionDevice | kCapabilityMainsPowered;
  if (mConfig.rxOnWhenIdle || IsRouterRole()) capability |= kCapabilityRxOnWhenIdle;
  return capability;
}

// --- Formation ---------------------------------------------------------------

Error Nlme::FormNetwork(const NlmeConfig& aConfig) {
  if (mState != State::kIdle) return Error::kInvalidState;
  BSN_RETURN_IF_ERROR(ValidateTreeParameters(aConfig.tree));
  mConfig = aConfig;
  mConfig.role = DeviceType::kCoordinator;
  mEnergyCount = 0;
  mNetworkCount = 0;
  BSN_RETURN_IF_ERROR(mMlme.StartEdScan(mConfig.channelMask));
  mState = State::kFormingEdScan;
  return Error::kNone;
}

void Nlme::HandleEdScanDone(const ChannelEnergy* aResults, size_t aCount) {
  if (mState != State::kFormingEdScan) return;
  mEnergyCount = aCount < kMaxScanResults ? aCount : kMaxScanResults;
  for (size_t i = 0; i < mEnergyCount; ++i) mEnergies[i] = aResults[i];
  // 3.6.1.2: networks already present are found by an active scan next.
  if (mMlme.StartActiveScan(mConfig.channelMask) != Error::kNone) {
    mState = State::kIdle;
    mObserver.HandleNetworkFormed(Error::kFailed);
    return;
  }
  mState = State::kFormingActiveScan;
}

Error Nlme::RestoreNetwork(const NlmeConfig& aConfig, const NetworkParameters& aSaved) {
  if (mState != State::kIdle) return Error::kInvalidState;
  BSN_RETURN_IF_ERROR(ValidateTreeParameters(aConfig.tree));
  mConfig = aConfig;
  mConfig.role = DeviceType::kCoordinator;
  mNetwork = aSaved;
  mMlme.SetChannel(mNetwork.channel);
  mMlme.SetPanId(mNetwork.panId);
  mMlme.SetShortAddress(kCoordinatorAddress);
  BSN_RETURN_IF_ERROR(mMlme.StartNetwork(mNetwork.panId, mNetwork.channel, true));
  BecomeParent(kCoordinatorAddress, 0, true);
  return Error::kNone;
}

void Nlme::BecomeParent(uint16_t aAddress, uint8_t aDepth, bool aPanCoordinator) {
  NodePosition position;
  position.address = aAddress;
  position.depth = aDepth;
  position.parent = aPanCoordinator ? kNoShortAddress : mData.Position().parent;
  position.role = aPanCoordinator ? DeviceType::kCoordinator : DeviceType::kRouter;
  position.rxOnWhenIdle = true;
  position.tree = mConfig.tree;
  mData.SetPosition(position);
  mChildren.Configure(mConfig.tree, aAddress, aDepth);
  mState = State::kJoined;
  UpdateBeacon();
}

void Nlme::UpdateBeacon() {
  BeaconPayload beacon;
  beacon.routerCapacity = mChildren.HasCapacity(true);
  beacon.endDeviceCapacity = mChildren.HasCapacity(false);
  beacon.deviceDepth = mData.Position().depth;
  beacon.extendedPanId = mNetwork.extendedPanId;
  uint8_t bytes[kBeaconPayloadLength];
  ByteWriter writer(bytes, sizeof(bytes));
  if (WriteBeaconPayload(beacon, writer) == Error::kNone) mMlme.SetBeaconPayload(writer.Written());
  mMlme.SetAssociationPermit(mPermitJoining && (beacon.routerCapacity || beacon.endDeviceCapacity));
}

Error Nlme::PermitJoining(TimeUs aDuration) {
  if (mState != State::kJoined || !IsRouterRole()) return Error::kInvalidState;
  mPermitTimer.Stop();
  mPermitJoining = aDuration > 0;
  if (mPermitJoining && aDuration != kTimeNever) mPermitTimer.StartIn(aDuration);
  UpdateBeacon();
  return Error::kNone;
}

void Nlme::HandlePermitTimer() {
  mPermitJoining = false;
  UpdateBeacon();
}

// --- Scans: formation, discovery, rejoin ------------------------------------

void Nlme::HandleBeacon(const PanDescriptor& aDescriptor) {
  BeaconPayload beacon;
  const bool zigbee = ParseBeaconPayload(aDescriptor.beaconPayload, beacon) == Error::kNone &&
                      beacon.protocolVersion == kNwkProtocolVersion && beacon.stackProfile == kStackProfilePro;
  if (mState == State::kFormingActiveScan) {
    if (mNetworkCount < kMaxScanResults) {
      mNetworks[mNetworkCount++] = {aDescriptor.channel, aDescriptor.panId, zigbee ? beacon.extendedPanId : 0};
    }
    return;
  }
  if (mState != State::kDiscovering && mState != State::kRejoinScanning) return;
  if (!zigbee) return;
  if (mConfig.extendedPanId != 0 && beacon.extendedPanId != mConfig.extendedPanId) return;
  Neighbor n;
  n.extendedAddress = aDescriptor.coordExtendedAddress;
  n.shortAddress = aDescriptor.coordShortAddress;
  n.panId = aDescriptor.panId;
  n.extendedPanId = beacon.extendedPanId;
  n.channel = aDescriptor.channel;
  n.deviceType = beacon.deviceDepth == 0 ? DeviceType::kCoordinator : DeviceType::kRouter;
  n.depth = beacon.deviceDepth;
  n.permitJoining = aDescriptor.associationPermit;
  n.routerCapacity = beacon.routerCapacity;
  n.endDeviceCapacity = beacon.endDeviceCapacity;
  n.lqi = aDescriptor.lqi;
  n.rxOnWhenIdle = true;
  n.lastHeard = mScheduler.Now();
  Neighbor* entry = nullptr;
  IgnoreError(mNeighbors.Update(n, entry));  // a full table only loses a candidate
}

void Nlme::HandleActiveScanDone() {
  switch (mState) {
    case State::kFormingActiveScan: {
      uint8_t channel = 0;
      uint16_t panId = 0;
      Error error = ChooseFormationChannel(mEnergies, mEnergyCount, mNetworks, mNetworkCount, mConfig.maxEdEnergy,
                                           channel);
      if (error == Error::kNone) error = ChoosePanId(mRng, mNetworks, mNetworkCount, panId);
      if (error == Error::kNone) {
        mNetwork.channel = channel;
        mNetwork.panId = panId;
        mNetwork.extendedPanId = mConfig.extendedPanId != 0 ? mConfig.extendedPanId : mMlme.ExtendedAddress();
        mMlme.SetChannel(channel);
        mMlme.SetPanId(panId);
        mMlme.SetShortAddress(kCoordinatorAddress);
        error = mMlme.StartNetwork(panId, channel, true);
      }
      if (error != Error::kNone) {
        mState = State::kIdle;
        mObserver.HandleNetworkFormed(error);
        return;
      }
      BecomeParent(kCoordinatorAddress, 0, true);
      mObserver.HandleNetworkFormed(Error::kNone);
      return;
    }
    case State::kDiscovering: TryNextParent(); return;
    case State::kRejoinScanning: TryNextRejoinParent(); return;
    default: return;
  }
}

// --- Join by association ---------------------------------------------------

Error Nlme::Join(const NlmeConfig& aConfig) {
  if (mState != State::kIdle) return Error::kInvalidState;
  BSN_RETURN_IF_ERROR(ValidateTreeParameters(aConfig.tree));
  if (aConfig.role == DeviceType::kCoordinator) return Error::kInvalidArgs;
  mConfig = aConfig;
  mNeighbors.Clear();
  NodePosition unjoined;
  unjoined.address = kNoShortAddress;
  unjoined.role = mConfig.role;
  unjoined.tree = mConfig.tree;
  mData.SetPosition(unjoined);
  BSN_RETURN_IF_ERROR(mMlme.StartActiveScan(mConfig.channelMask));
  mState = State::kDiscovering;
  return Error::kNone;
}

void Nlme::TryNextParent() {
  // With no network named, join the one whose best beacon is strongest.
  uint64_t extendedPanId = mConfig.extendedPanId;
  if (extendedPanId == 0) {
    uint8_t bestLqi = 0;
    for (size_t i = 0; i < mNeighbors.Count(); ++i) {
      const Neighbor& n = mNeighbors.At(i);
      if (n.permitJoining && n.potentialParent && n.lqi >= bestLqi) {
        bestLqi = n.lqi;
        extendedPanId = n.extendedPanId;
      }
    }
  }
  const Neighbor* parent = mNeighbors.ChooseParent(extendedPanId, IsRouterRole(), mConfig.tree.maxDepth);
  if (parent == nullptr) {
    mState = State::kIdle;
    mObserver.HandleJoined(Error::kNotFound, kNoShortAddress, false);
    return;
  }
  mCandidateParent = parent->shortAddress;
  mNetwork.channel = parent->channel;
  mNetwork.panId = parent->panId;
  mNetwork.extendedPanId = parent->extendedPanId;
  mMlme.SetChannel(parent->channel);
  mMlme.SetPanId(parent->panId);
  if (mMlme.Associate(parent->channel, parent->panId, parent->shortAddress, Capability()) != Error::kNone) {
    HandleAssociateConfirm(kNoShortAddress, kNoResponse);
    return;
  }
  mState = State::kAssociating;
}

void Nlme::HandleAssociateConfirm(uint16_t aShortAddress, uint8_t aStatus) {
  if (mState != State::kAssociating) return;
  Neighbor* parent = mNeighbors.FindByShort(mCandidateParent);
  if (parent == nullptr) {
    mState = State::kIdle;
    mObserver.HandleJoined(Error::kFailed, kNoShortAddress, false);
    return;
  }
  if (aStatus != kAssociationSuccess) {
    parent->potentialParent = false;  // 3.6.1.4.1.1: try the next best parent
    TryNextParent();
    return;
  }
  FinishJoin(aShortAddress, *parent, false);
}

void Nlme::FinishJoin(uint16_t aShortAddress, const Neighbor& aParent, bool aRejoin) {
  mParentFailures = 0;
  const bool sameAddress = aRejoin && aShortAddress == mData.Position().address;
  for (size_t i = 0; i < mNeighbors.Count(); ++i) {
    Neighbor& n = mNeighbors.At(i);
    if (n.relationship == Relationship::kParent) n.relationship = Relationship::kNone;
  }
  Neighbor* parent = mNeighbors.FindByShort(aParent.shortAddress);
  if (parent != nullptr) parent->relationship = Relationship::kParent;
  mMlme.SetShortAddress(aShortAddress);
  NodePosition position;
  position.address = aShortAddress;
  position.depth = static_cast<uint8_t>(aParent.depth + 1);
  position.parent = aParent.shortAddress;
  position.role = mConfig.role;
  position.rxOnWhenIdle = mConfig.rxOnWhenIdle || IsRouterRole();
  position.tree = mConfig.tree;
  mData.SetPosition(position);
  if (IsRouterRole()) {
    // A router that rejoins with its address keeps its children (their addresses stay valid).
    if (!sameAddress) mChildren.Configure(mConfig.tree, aShortAddress, position.depth);
    IgnoreError(mMlme.StartNetwork(mNetwork.panId, mNetwork.channel, false));
    mPermitJoining = mConfig.routerPermitsJoining;
    UpdateBeacon();
  }
  mState = State::kJoined;
  mObserver.HandleJoined(Error::kNone, aShortAddress, aRejoin);
}

void Nlme::HandleAssociateIndication(uint64_t aDevice, uint8_t aCapability, uint8_t aLqi) {
  if (mState != State::kJoined || !IsRouterRole()) return;
  JoinRequest request;
  request.extendedAddress = aDevice;
  request.capabilityInformation = aCapability;
  request.lqi = aLqi;
  const JoinDecision decision = mChildren.Admit(request, mPermitJoining, mScheduler.Now());
  IgnoreError(mMlme.RespondAssociation(aDevice, decision.shortAddress, decision.status));
  if (decision.status == kAssociationSuccess) {
    UpdateBeacon();
    mObserver.HandleChildJoined(decision.shortAddress, aDevice);
  }
}

void Nlme::HandleAssociateResponseStatus(uint64_t aDevice, bool aDelivered) {
  if (aDelivered) return;
  // The device never got its address: free the slot, or a full parent would
  // keep refusing the same device when it tries again.
  const Neighbor* child = mNeighbors.FindByExtended(aDevice);
  if (child == nullptr || child->relationship != Relationship::kChild) return;
  const uint16_t address = child->shortAddress;
  if (mChildren.Remove(address) == Error::kNone) {
    UpdateBeacon();
    mObserver.HandleChildLeft(address);
  }
}

// --- Parent loss and rejoin (3.6.1.4.2) -------------------------------------

void Nlme::HandleMacDataFailure(uint16_t aMacDst) {
  if (mState != State::kJoined || aMacDst != mData.Position().parent) return;
  if (++mParentFailures < mConfig.parentFailureThreshold) return;
  StartRejoin();
}

void Nlme::StartRejoin() {
  for (size_t i = 0; i < mNeighbors.Count(); ++i) {
    Neighbor& n = mNeighbors.At(i);
    n.potentialParent = true;  // every parent may be back by now
  }
  if (mMlme.StartActiveScan(mConfig.channelMask) != Error::kNone) {
    mState = State::kRejoinBackoff;
    mTimer.StartIn(mConfig.rejoinRetryInterval);
    return;
  }
  mState = State::kRejoinScanning;
}

void Nlme::TryNextRejoinParent() {
  const Neighbor* parent = mNeighbors.ChooseParent(mNetwork.extendedPanId, IsRouterRole(), mConfig.tree.maxDepth,
                                                   false);
  // A router never rejoins below one of its own descendants.
  while (parent != nullptr && IsRouterRole() &&
         IsTreeDescendant(mConfig.tree, mData.Position().address, mData.Position().depth, parent->shortAddress)) {
    mNeighbors.FindByShort(parent->shortAddress)->potentialParent = false;
    parent = mNeighbors.ChooseParent(mNetwork.extendedPanId, IsRouterRole(), mConfig.tree.maxDepth, false);
  }
  if (parent == nullptr) {
    mState = State::kRejoinBackoff;
    mTimer.StartIn(mConfig.rejoinRetryInterval);
    return;
  }
  mCandidateParent = parent->shortAddress;
  mMlme.SetChannel(parent->channel);
  mMlme.SetPanId(parent->panId);
  NwkCommand request;
  request.id = NwkCommandId::kRejoinRequest;
  request.rejoinRequest.capabilityInformation = Capability();
  // 3.4.6: sent to the new parent, from our old address, with our IEEE address.
  IgnoreError(mData.SendNwkCommand(parent->shortAddress, request, 1, 0, mMlme.ExtendedAddress(), parent->shortAddress));
  mState = State::kRejoinWaitingResponse;
  mTimer.StartIn(mConfig.rejoinResponseTimeout);
}

void Nlme::HandleRejoinRequest(const NwkHeader& aHeader, const NwkCommand& aCommand, uint8_t aLqi) {
  if (mState != State::kJoined || !IsRouterRole() || !aHeader.srcIeeePresent) return;
  JoinRequest request;
  request.extendedAddress = aHeader.srcIeee;
  request.capabilityInformation = aCommand.rejoinRequest.capabilityInformation;
  request.rejoin = true;
  request.previousShortAddress = aHeader.src;
  request.lqi = aLqi;
  const JoinDecision decision = mChildren.Admit(request, mPermitJoining, mScheduler.Now());
  NwkCommand response;
  response.id = NwkCommandId::kRejoinResponse;
  response.rejoinResponse.networkAddress = decision.shortAddress;
  response.rejoinResponse.status = decision.status;
  // 3.4.7: to the device's old address, one hop, with both IEEE addresses.
  IgnoreError(mData.SendNwkCommand(aHeader.src, response, 1, aHeader.srcIeee, mMlme.ExtendedAddress(), aHeader.src));
  if (decision.status == kAssociationSuccess) {
    UpdateBeacon();
    mObserver.HandleChildJoined(decision.shortAddress, aHeader.srcIeee);
  }
}

void Nlme::HandleRejoinResponse(const NwkHeader& aHeader, const NwkCommand& aCommand) {
  if (mState != State::kRejoinWaitingResponse || aHeader.src != mCandidateParent) return;
  mTimer.Stop();
  Neighbor* parent = mNeighbors.FindByShort(mCandidateParent);
  if (aCommand.rejoinResponse.status != kAssociationSuccess || parent == nullptr) {
    if (parent != nullptr) parent->potentialParent = false;
    TryNextRejoinParent();
    return;
  }
  FinishJoin(aCommand.rejoinResponse.networkAddress, *parent, true);
}

void Nlme::HandleTimer() {
  switch (mState) {
    case State::kRejoinWaitingResponse: {
      Neighbor* parent = mNeighbors.FindByShort(mCandidateParent);
      if (parent != nullptr) parent->potentialParent = false;
      TryNextRejoinParent();
      return;
    }
    case State::kRejoinBackoff: StartRejoin(); return;
    case State::kLeaving:
      mMlme.Reset();
      mNeighbors.Clear();
      mChildren.Configure(mConfig.tree, kNoShortAddress, 0);
      mPermitJoining = false;
      mPermitTimer.Stop();
      {
        NodePosition unjoined;
        unjoined.address = kNoShortAddress;
        unjoined.role = mConfig.role;
        unjoined.tree = mConfig.tree;
        mData.SetPosition(unjoined);
      }
      mState = State::kIdle;
      mObserver.HandleLeft(mLeaveRejoin);
      return;
    default: return;
  }
}

// --- Leave (3.6.1.10) --------------------------------------------------------

Error Nlme::Leave(bool aRemoveChildren) {
  if (mState != State::kJoined) return Error::kInvalidState;
  LeaveNetwork(false, aRemoveChildren);
  return Error::kNone;
}

Error Nlme::RequestLeave(uint16_t aChild, bool aRemoveChildren) {
  if (mState != State::kJoined) return Error::kInvalidState;
  Neighbor* child = mNeighbors.FindByShort(aChild);
  if (child == nullptr || child->relationship != Relationship::kChild) return Error::kNotFound;
  NwkCommand leave;
  leave.id = NwkCommandId::kLeave;
  leave.leave.request = true;
  leave.leave.removeChildren = aRemoveChildren;
  const uint64_t childIeee = child->extendedAddress;
  BSN_RETURN_IF_ERROR(mData.SendNwkCommand(aChild, leave, 1, childIeee, 0, aChild));
  // The child is gone from our tables now; its leave indication is then a no-op.
  IgnoreError(mChildren.Remove(aChild));
  UpdateBeacon();
  mObserver.HandleChildLeft(aChild);
  return Error::kNone;
}

void Nlme::LeaveNetwork(bool aRejoin, bool aRemoveChildren) {
  if (aRemoveChildren && IsRouterRole()) {
    // Tell our children to leave (and theirs) before we go.
    for (size_t i = mNeighbors.Count(); i > 0; --i) {
      const Neighbor& n = mNeighbors.At(i - 1);
      if (n.relationship == Relationship::kChild) IgnoreError(RequestLeave(n.shortAddress, true));
    }
  }
  NwkCommand indication;
  indication.id = NwkCommandId::kLeave;
  indication.leave.rejoin = aRejoin;
  // 3.4.4: the leave indication is broadcast to rx-on devices, radius 1, with our IEEE address.
  IgnoreError(mData.SendNwkCommand(kBroadcastRxOnWhenIdle, indication, 1, 0, mMlme.ExtendedAddress()));
  mLeaveRejoin = aRejoin;
  mState = State::kLeaving;
  mTimer.StartIn(kLeaveFlushTime);
}

void Nlme::HandleLeaveRequest(const NwkHeader& aHeader, const NwkCommand& aCommand) {
  if (aCommand.leave.request) {
    // Only our parent may tell us to leave. While rejoining it is the parent
    // we are trying (or the one we lost): a coordinator that restarted
    // refuses our rejoin request from an address it no longer knows and
    // answers with a leave with rejoin (05-3474 3.6.1.10); obeying it makes us
    // join afresh by association instead of retrying the rejoin forever.
    const bool rejoining = mState == State::kRejoinScanning || mState == State::kRejoinWaitingResponse ||
                           mState == State::kRejoinBackoff;
    if (mState == State::kJoined) {
      if (aHeader.src != mData.Position().parent) return;
    } else if (!rejoining || (aHeader.src != mData.Position().parent && aHeader.src != mCandidateParent)) {
      return;
    }
    LeaveNetwork(aCommand.leave.rejoin, aCommand.leave.removeChildren);
    return;
  }
  // A leave indication: if it came from a child of ours, forget it.
  const Neighbor* child = mNeighbors.FindByShort(aHeader.src);
  if (child == nullptr || child->relationship != Relationship::kChild) return;
  if (mChildren.Remove(aHeader.src) == Error::kNone) {
    UpdateBeacon();
    mObserver.HandleChildLeft(aHeader.src);
  }
}

void Nlme::HandleNwkCommand(const NwkHeader& aHeader, const NwkCommand& aCommand, uint8_t aLqi) {
  switch (aCommand.id) {
    case NwkCommandId::kLeave: HandleLeaveRequest(aHeader, aCommand); return;
    case NwkCommandId::kRejoinRequest: HandleRejoinRequest(aHeader, aCommand, aLqi); return;
    case NwkCommandId::kRejoinResponse: HandleRejoinResponse(aHeader, aCommand); return;
    default: return;  // network status, link status, routing: not acted on (tree routing only)
  }
}

}  // namespace bsn::nwk
