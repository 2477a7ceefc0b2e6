// MacNwkAdapter: NWK-side MLME/MCPS calls onto bsn::mac::Mac and back.
#include "bsn/coordinator/mac_nwk_adapter.hpp"

#include "bsn/mac/beacon/bsn_schedule_payload.hpp"
#include "bsn/mac/beacon/network_clock.hpp"

namespace bsn::coordinator {
namespace {

// A refused MAC request as the NWK's Error (the MAC refuses at once with its
// status and sends no confirm).
Error ToError(mac::Status aStatus) {
  switch (aStatus) {
    case mac::Status::kSuccess:
      return Error::kNone;
    case mac::Status::kTransactionOverflow:
      return Error::kNoBufs;
    case mac::Status::kInvalidParameter:
    case mac::Status::kInvalidAddress:
    case mac::Status::kFrameTooLong:
      return Error::kInvalidArgs;
    case mac::Status::kTxActive:
      return Error::kBusy;
    default:
      return Error::kFailed;
  }
}

constexpr uint8_t kNoResponseStatus = 0xff;  // MlmeObserver::HandleAssociateConfirm: no answer

}  // namespace

Error MacNwkAdapter::StartEdScan(uint32_t aChannelMask) {
  return ToError(mMac->MlmeScanRequest(mac::ScanType::kEnergyDetect, aChannelMask, mScanDuration));
}

Error MacNwkAdapter::StartActiveScan(uint32_t aChannelMask) {
  return ToError(mMac->MlmeScanRequest(mac::ScanType::kActive, aChannelMask, mScanDuration));
}

Error MacNwkAdapter::StartNetwork(uint16_t aPanId, uint8_t aChannel, bool aPanCoordinator) {
  if (mBeaconOrder == mac::kNonBeaconOrder) return ToError(mMac->MlmeStartRequest(aPanId, aChannel, aPanCoordinator));
  mac::MlmeStartParams start;
  start.panId = aPanId;
  start.channel = aChannel;
  start.panCoordinator = aPanCoordinator;
  start.beaconOrder = mBeaconOrder;
  start.superframeOrder = mSuperframeOrder;
  return ToError(mMac->MlmeStartRequest(start));
}

bool MacNwkAdapter::SendsBeacons(uint16_t aPanId, uint16_t aShortAddress) const {
  for (const BeaconPan& pan : mBeaconPans) {
    if (pan.panId == aPanId && pan.shortAddress == aShortAddress) return true;
  }
  return false;
}

void MacNwkAdapter::RememberBeaconPan(uint16_t aPanId, uint16_t aShortAddress) {
  if (SendsBeacons(aPanId, aShortAddress)) return;
  mBeaconPans[mNextBeaconPan] = BeaconPan{aPanId, aShortAddress};
  mNextBeaconPan = (mNextBeaconPan + 1) % kBeaconPans;
}

Error MacNwkAdapter::Associate(uint8_t aChannel, uint16_t aPanId, uint16_t aCoordShortAddress, uint8_t aCapability) {
  if (mTrackBeacons && SendsBeacons(aPanId, aCoordShortAddress)) {
    // Track the parent's beacon first: the association request then waits
    // for the first beacon and goes in the CAP (slotted CSMA-CA, 7.5.1.4).
    IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kPanId, aPanId)));
    IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kCoordShortAddress, aCoordShortAddress)));
    BSN_RETURN_IF_ERROR(ToError(mMac->MlmeSyncRequest(aChannel)));
  }
  return ToError(mMac->MlmeAssociateRequest(aChannel, aPanId, mac::MacAddress::Short(aCoordShortAddress),
                                           mac::CapabilityInfo::FromByte(aCapability)));
}

Error MacNwkAdapter::RespondAssociation(uint64_t aDevice, uint16_t aShortAddress, uint8_t aStatus) {
  return ToError(mMac->MlmeAssociateResponse(aDevice, aShortAddress, static_cast<mac::AssociationStatus>(aStatus)));
}

void MacNwkAdapter::SetShortAddress(uint16_t aAddress) {
  IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kShortAddress, aAddress)));
}

void MacNwkAdapter::SetPanId(uint16_t aPanId) { IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kPanId, aPanId))); }

void MacNwkAdapter::SetChannel(uint8_t aChannel) { IgnoreError(ToError(mMac->SetChannel(aChannel))); }

void MacNwkAdapter::SetAssociationPermit(bool aPermit) {
  IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kAssociationPermit, aPermit ? 1 : 0)));
}

void MacNwkAdapter::SetBeaconPayload(ByteView aPayload) { IgnoreError(ToError(mMac->SetBeaconPayload(aPayload))); }

void MacNwkAdapter::Reset() {
  // MLME-RESET keeps macRxOnWhenIdle of a sleepy device as the NWK set it
  // only if the PIB is not reset to defaults; the NLME re-sets addresses.
  uint32_t rxOnWhenIdle = 1;
  IgnoreError(ToError(mMac->MlmeGet(mac::PibAttribute::kRxOnWhenIdle, rxOnWhenIdle)));
  mMac->MlmeResetRequest(true);
  IgnoreError(ToError(mMac->MlmeSet(mac::PibAttribute::kRxOnWhenIdle, rxOnWhenIdle)));
}

Error MacNwkAdapter::SendMacData(uint16_t aMacDst, ByteView aMsdu) {
  return Submit(aMacDst, aMsdu, kChannelAccessRetries);
}

Error MacNwkAdapter::Submit(uint16_t aMacDst, ByteView aMsdu, uint8_t aRetriesLeft) {
  mac::McpsDataRequest request;
  request.srcAddrMode = mac::AddressMode::kShort;
  request.dstPanId = mMac->Pib().panId;
  request.dst = mac::MacAddress::Short(aMacDst);
  request.msdu = aMsdu;
  request.msduHandle = mNextHandle;
  const bool broadcast = aMacDst == mac::kBroadcastShortAddress;
  request.ackTx = !broadcast;
  request.indirect = !broadcast && mPolicy != nullptr && mPolicy->IsRxOffWhenIdle(aMacDst);
  BSN_RETURN_IF_ERROR(ToError(mMac->McpsDataRequest(request)));
  mHandleDst[mNextHandle % kHandleSlots] = aMacDst;
  if (!broadcast && !request.indirect && aRetriesLeft > 0 && aMsdu.size <= mac::kMaxMacPayloadLength) {
    for (RetrySlot& slot : mRetry) {
      if (slot.inUse) continue;
      slot.inUse = true;
      slot.handle = mNextHandle;
      slot.retriesLeft = aRetriesLeft;
      slot.dst = aMacDst;
      slot.length = static_cast<uint8_t>(aMsdu.size);
      for (size_t i = 0; i < aMsdu.size; ++i) slot.msdu[i] = aMsdu.data[i];
      break;
    }
  }
  ++mNextHandle;
  if (request.indirect) {
    ++mCounters.txIndirect;
  } else {
    ++mCounters.txDirect;
  }
  return Error::kNone;
}

void MacNwkAdapter::HandleMcpsDataConfirm(const mac::McpsDataConfirm& aConfirm) {
  for (RetrySlot& slot : mRetry) {
    if (!slot.inUse || slot.handle != aConfirm.msduHandle) continue;
    slot.inUse = false;
    if (aConfirm.status == mac::Status::kChannelAccessFailure &&
        Submit(slot.dst, ByteView(slot.msdu, slot.length), static_cast<uint8_t>(slot.retriesLeft - 1)) ==
            Error::kNone) {
      ++mCounters.txChannelAccessRetries;
      return;  // Its confirm will tell.
    }
  }
  if (aConfirm.status == mac::Status::kSuccess) return;
  if (aConfirm.status != mac::Status::kNoAck && aConfirm.status != mac::Status::kChannelAccessFailure &&
      aConfirm.status != mac::Status::kTransactionExpired) {
    return;
  }
  ++mCounters.txFailures;
  if (mNlme != nullptr) mNlme->HandleMacDataFailure(mHandleDst[aConfirm.msduHandle % kHandleSlots]);
}

void MacNwkAdapter::HandleMcpsDataIndication(const mac::McpsDataIndication& aIndication) {
  if (mData == nullptr) return;
  if (!aIndication.src.IsShort()) {
    ++mCounters.rxNotShortSource;
    return;
  }
  mCurrentRx.valid = true;
  mCurrentRx.macSource = aIndication.src.shortAddress;
  mCurrentRx.sfdTime = aIndication.timestamp;
  mCurrentRx.rssiDbm = aIndication.rssiDbm;
  mCurrentRx.lqi = aIndication.mpduLinkQuality;
  mData->HandleMacData(aIndication.src.shortAddress, aIndication.msdu, aIndication.mpduLinkQuality);
  mCurrentRx = RxMetadata{};
}

void MacNwkAdapter::HandleMlmeAssociateIndication(mac::ExtendedAddress aDevice,
                                                  const mac::CapabilityInfo& aCapability) {
  const uint8_t capability = aCapability.ToByte();
  SetAssociated(aDevice, false);  // A new request: its response decides anew.
  if (mPolicy != nullptr && !mPolicy->AllowAssociation(aDevice, capability)) {
    ++mCounters.associationsRefused;
    IgnoreError(ToError(mMac->MlmeAssociateResponse(aDevice, mac::kBroadcastShortAddress,
                                                   mac::AssociationStatus::kPanAccessDenied)));
    return;
  }
  // MLME-ASSOCIATE.indication carries no link quality (Table 49); 0 means
  // unknown to the NWK's link cost (the highest cost, 7).
  if (mNlme != nullptr) mNlme->HandleAssociateIndication(aDevice, capability, 0);
}

void MacNwkAdapter::HandleMlmeAssociateConfirm(mac::ShortAddress aAssocShortAddress, mac::Status aStatus) {
  if (mNlme == nullptr) return;
  const uint8_t status = aStatus == mac::Status::kSuccess          ? 0
                         : aStatus == mac::Status::kPanAtCapacity    ? static_cast<uint8_t>(aStatus)
                         : aStatus == mac::Status::kPanAccessDenied  ? static_cast<uint8_t>(aStatus)
                                                                     : kNoResponseStatus;
  mNlme->HandleAssociateConfirm(aAssocShortAddress, status);
}

bool MacNwkAdapter::WasAssociated(uint64_t aDevice) const {
  for (uint64_t device : mAssociated) {
    if (device == aDevice && aDevice != 0) return true;
  }
  return false;
}

void MacNwkAdapter::SetAssociated(uint64_t aDevice, bool aAssociated) {
  for (uint64_t& device : mAssociated) {
    if (device == aDevice) device = 0;
  }
  if (!aAssociated) return;
  mAssociated[mNextAssociated] = aDevice;
  mNextAssociated = (mNextAssociated + 1) % kAssociated;
}

void MacNwkAdapter::HandleMlmeCommStatusIndication(const mac::MacAddress& aDst, mac::Status aStatus) {
  // Association responses go to the device's extended address (802.15.4-2006
  // 7.3.2); a refusal we sent ourselves (allow-list) concerns no NWK slot,
  // and the NLME ignores devices that are not its children.
  if (aDst.IsExtended()) {
    const bool delivered = aStatus == mac::Status::kSuccess;
    // A stale response (to a retried request) whose twin was delivered.
    if (!delivered && WasAssociated(aDst.extendedAddress)) return;
    if (delivered) SetAssociated(aDst.extendedAddress, true);
  }
  if (mNlme != nullptr && aDst.IsExtended()) {
    mNlme->HandleAssociateResponseStatus(aDst.extendedAddress, aStatus == mac::Status::kSuccess);
  }
  if (mPolicy != nullptr && aDst.IsExtended()) {
    mPolicy->HandleAssociationResponseSent(aDst.extendedAddress, aStatus == mac::Status::kSuccess);
  }
}

void MacNwkAdapter::HandleMlmeSyncLossIndication(mac::Status) {
  // The tracked beacon is gone (4 missed): search for it again; frames
  // fail until it is found (the NWK's parent-loss rules see them).
  if (mTrackBeacons) IgnoreError(ToError(mMac->MlmeSyncRequest(mMac->GetChannel())));
}

void MacNwkAdapter::HandleMlmeBeaconNotifyIndication(const mac::PanDescriptor& aPan, ByteView aBeaconPayload) {
  if (mNlme == nullptr) return;
  if (aPan.superframe.beaconOrder != mac::kNonBeaconOrder) {
    // A BSN schedule beacon: the network timestamp and the schedule come
    // before the ZigBee payload (docs/streaming.md, "Beacon payload
    // layout"); the NWK reads only the latter.
    TimeUs networkTime = 0;
    mac::BsnSchedule schedule;
    if (mac::ParseBeaconTimestamp(aBeaconPayload, networkTime) == Error::kNone &&
        mac::ParseBsnSchedule(aBeaconPayload.Subview(mac::kBeaconTimestampLength,
                                                     aBeaconPayload.size - mac::kBeaconTimestampLength),
                              schedule) == Error::kNone) {
      const size_t skip = mac::kBeaconTimestampLength + schedule.EncodedLength();
      aBeaconPayload = skip <= aBeaconPayload.size ? aBeaconPayload.Subview(skip, aBeaconPayload.size - skip) : ByteView();
    }
    if (aPan.coordAddress.IsShort()) RememberBeaconPan(aPan.coordPanId, aPan.coordAddress.shortAddress);
  }
  nwk::PanDescriptor descriptor;
  descriptor.channel = aPan.logicalChannel;
  descriptor.panId = aPan.coordPanId;
  descriptor.coordShortAddress = aPan.coordAddress.IsShort() ? aPan.coordAddress.shortAddress : 0xfffe;
  descriptor.coordExtendedAddress = aPan.coordAddress.IsExtended() ? aPan.coordAddress.extendedAddress : 0;
  descriptor.associationPermit = aPan.superframe.associationPermit;
  descriptor.lqi = aPan.linkQuality;
  descriptor.beaconPayload = aBeaconPayload;
  mNlme->HandleBeacon(descriptor);
}

void MacNwkAdapter::HandleMlmeScanConfirm(const mac::ScanConfirm& aConfirm) {
  if (mNlme == nullptr) return;
  if (aConfirm.type == mac::ScanType::kEnergyDetect) {
    nwk::ChannelEnergy energies[mac::kNumChannels];
    size_t count = 0;
    for (size_t i = 0; i < aConfirm.resultListSize && i < mac::kNumChannels; ++i) {
      energies[count].channel = aConfirm.energyChannels[i];
      energies[count].energy = nwk::EnergyFromDbm(aConfirm.energyDbm[i]);
      ++count;
    }
    mNlme->HandleEdScanDone(energies, count);
  } else if (aConfirm.type == mac::ScanType::kActive) {
    mNlme->HandleActiveScanDone();
  }
}

}  // namespace bsn::coordinator
