// RouterSecurity: a router's children admitted by the trust centre.
#include "bsn/coordinator/router_security.hpp"

#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/coordinator/trust_centre_frames.hpp"
#include "bsn/mac/security/network_security.hpp"

namespace bsn::coordinator {

Error RouterSecurity::Init() {
  return mac::AllowExemptDevices(mOwn.Security(), mac::FrameType::kCommand, mac::CommandId::kDataRequest);
}

Error RouterSecurity::PrepareChild(uint64_t aIeee) {
  if (!mOwn.HasNetworkKey()) return Error::kInvalidState;
  Error error = mac::AddNetworkPeer(mOwn.Security(), aIeee, mac::kShortAddressUseExtended, mOwn.PanId());
  if (error == Error::kNone) error = mOwn.Hook().AddUnsecuredPeer(aIeee);
  ++(error == Error::kNone ? mCounters.childrenPrepared : mCounters.prepareFailures);
  return error;
}

const nwk::Neighbor* RouterSecurity::FindChild(uint64_t aIeee) const {
  const nwk::NeighborTable& neighbors = mNlme.Neighbors();
  for (size_t i = 0; i < neighbors.Count(); ++i) {
    const nwk::Neighbor& n = neighbors.At(i);
    if (n.extendedAddress == aIeee && n.relationship == nwk::Relationship::kChild) return &n;
  }
  return nullptr;
}

void RouterSecurity::HandleAssociationResponseSent(uint64_t aIeee, bool aDelivered) {
  const nwk::Neighbor* child = FindChild(aIeee);
  if (!aDelivered || child == nullptr) {
    mOwn.Hook().RemoveLinkKeyPeer(aIeee);  // Not our child: no unsecured frames to or from it.
    return;
  }
  const uint16_t address = child->shortAddress;
  IgnoreError(mac::AddNetworkPeer(mOwn.Security(), aIeee, address, mOwn.PanId()));
  if (mOwn.Hook().IsUnsecuredPeer(aIeee)) IgnoreError(mOwn.Hook().AddUnsecuredPeer(aIeee, address));
  UpdateDevice update;
  update.deviceIeee = aIeee;
  update.deviceShort = address;
  update.status = UpdateDeviceStatus::kUnsecuredJoin;
  uint8_t nsdu[kUpdateDeviceFrameLength] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  if (WriteUpdateDeviceFrame(update, mApsCounter++, writer) == Error::kNone &&
      mNwk.SendNwkData(mac::kTrustCentreShortAddress, writer.Written(), 0) == Error::kNone) {
    ++mCounters.updatesSent;
  } else {
    ++mCounters.updateSendFailures;
  }
}

void RouterSecurity::HandleChildLeft(uint16_t aShortAddress) {
  // The NLME has forgotten the child already; its hook peer (if any) goes
  // with its device entry's address.
  for (uint8_t i = 0; i < mOwn.Security().Tables().DeviceCount(); ++i) {
    const mac::DeviceDescriptor* device = mOwn.Security().Tables().GetDevice(i);
    if (device->shortAddress == aShortAddress && mOwn.Hook().IsUnsecuredPeer(device->extAddress)) {
      mOwn.Hook().RemoveLinkKeyPeer(device->extAddress);
    }
  }
}

bool RouterSecurity::FromTrustCentre(uint16_t aSrc) const {
  // Commands of the trust centre come from 0x0000 under the network key
  // (so from a device that holds it), never under a link key or in clear.
  const mac::AcceptedFrameSecurity& frame = mOwn.Hook().LastAccepted();
  return aSrc == mac::kTrustCentreShortAddress && frame.secured && !frame.linkKey && mOwn.HasNetworkKey();
}

void RouterSecurity::HandleTunnel(uint16_t aSrc, ByteView aNsdu) {
  uint64_t destination = 0;
  ByteView inner;
  const nwk::Neighbor* child = nullptr;
  if (ParseTunnelFrame(aNsdu, destination, inner) != Error::kNone || !FromTrustCentre(aSrc) ||
      (child = FindChild(destination)) == nullptr) {
    ++mCounters.tunnelsRefused;
    return;
  }
  // One hop, to the child; the hook sends it unsecured while the child
  // has no network key (the frame itself is APS-secured for the child).
  if (mNwk.SendNwkData(child->shortAddress, inner, 1) == Error::kNone) {
    ++mCounters.keysRelayed;
  } else {
    ++mCounters.tunnelsRefused;
  }
}

void RouterSecurity::HandleRemoveDevice(uint16_t aSrc, ByteView aNsdu) {
  uint64_t target = 0;
  const nwk::Neighbor* child = nullptr;
  if (ParseRemoveDeviceFrame(aNsdu, target) != Error::kNone || !FromTrustCentre(aSrc) ||
      (child = FindChild(target)) == nullptr) {
    ++mCounters.removalsRefused;
    return;
  }
  // The leave request first: the MAC secures (here: does not) a frame as
  // it queues it, and the device has no network key to read it under.
  IgnoreError(mNlme.RequestLeave(child->shortAddress, false));
  mOwn.Hook().RemoveLinkKeyPeer(target);
  IgnoreError(mac::RevokeNetworkPeer(mOwn.Security(), target));
  ++mCounters.removals;
}

void RouterSecurity::HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) {
  uint64_t ieee = 0;
  ByteView inner;
  const Error tunnel = ParseTunnelFrame(aNsdu, ieee, inner);
  if (tunnel != Error::kNotFound) {
    HandleTunnel(aSrc, aNsdu);
    return;
  }
  if (ParseRemoveDeviceFrame(aNsdu, ieee) != Error::kNotFound) {
    HandleRemoveDevice(aSrc, aNsdu);
    return;
  }
  uint8_t sequence = 0;
  // Our own JoinerSecurity switches next: the copies are queued (and
  // secured) first.
  if (ParseSwitchKeyFrame(aNsdu, sequence) == Error::kNone && FromTrustCentre(aSrc)) RelaySwitchKey(aNsdu);
  if (mNext != nullptr) mNext->HandleNwkData(aSrc, aDst, aNsdu, aLqi);
}

void RouterSecurity::RelaySwitchKey(ByteView aNsdu) {
  const nwk::NeighborTable& neighbors = mNlme.Neighbors();
  for (size_t i = 0; i < neighbors.Count(); ++i) {
    const nwk::Neighbor& n = neighbors.At(i);
    if (n.relationship != nwk::Relationship::kChild || mOwn.Hook().IsUnsecuredPeer(n.extendedAddress)) continue;
    if (mNwk.SendNwkData(n.shortAddress, aNsdu, 1) == Error::kNone) ++mCounters.switchKeysRelayed;
  }
}

}  // namespace bsn::coordinator
