// CoordinatorSecurity: network key, install-code link keys, key delivery.
#include "bsn/coordinator/coordinator_security.hpp"

#include <cstring>

#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/coordinator/trust_centre_frames.hpp"
#include "bsn/crypto/constant_time.hpp"
#include "bsn/mac/security/network_security.hpp"

namespace bsn::coordinator {

Error CoordinatorSecurity::Init(const uint8_t aNetworkKey[crypto::kAesKeySize], uint64_t aOwnIeee) {
  std::memcpy(mNetworkKey, aNetworkKey, sizeof(mNetworkKey));
  mOwnIeee = aOwnIeee;
  BSN_RETURN_IF_ERROR(mac::InstallNetworkSecurity(mSecurity, mNetworkKey));
  return mSecurity.Restore();
}

const CoordinatorSecurity::Commissioned* CoordinatorSecurity::FindCommissioned(uint64_t aIeee) const {
  for (const Commissioned& entry : mCommissioned) {
    if (entry.inUse && entry.ieee == aIeee) return &entry;
  }
  return nullptr;
}

Error CoordinatorSecurity::CommissionNode(uint64_t aIeee, ByteView aInstallCode) {
  uint8_t key[crypto::kAesKeySize] = {};
  if (DeriveLinkKey(mAes, aInstallCode, key) != Error::kNone) {
    ++mCounters.commissionRefused;
    return Error::kInvalidArgs;
  }
  Commissioned* slot = const_cast<Commissioned*>(FindCommissioned(aIeee));
  for (Commissioned& entry : mCommissioned) {
    if (slot == nullptr && !entry.inUse) slot = &entry;
  }
  if (slot == nullptr) {
    ++mCounters.commissionRefused;
    return Error::kNoBufs;
  }
  slot->inUse = true;
  slot->ieee = aIeee;
  std::memcpy(slot->linkKey, key, sizeof(key));
  std::memset(key, 0, sizeof(key));
  ++mCounters.commissioned;
  if (mPanId != 0xffff) IgnoreError(mac::AddNetworkPeer(mSecurity, aIeee, mac::kShortAddressUseExtended, mPanId));
  return Error::kNone;
}

void CoordinatorSecurity::HandleNetworkFormed(uint16_t aPanId) {
  mPanId = aPanId;
  for (const Commissioned& entry : mCommissioned) {
    // A device already in the table keeps its short address and counter.
    if (entry.inUse && !mac::IsNetworkPeer(mSecurity, entry.ieee)) {
      IgnoreError(mac::AddNetworkPeer(mSecurity, entry.ieee, mac::kShortAddressUseExtended, aPanId));
    }
  }
}

void CoordinatorSecurity::Sweep() {
  for (LinkKeyUse& use : mLinkKeyInUse) {
    if (use.ieee != 0 && !mHook.IsLinkKeyPeer(use.ieee)) {
      mac::RetireLinkKey(mSecurity, use.ieee);
      use = LinkKeyUse{};
    }
  }
}

Error CoordinatorSecurity::PrepareAdmission(uint64_t aIeee, uint16_t aPanId) {
  // A rejoin request under the network key (e.g. a router's child whose
  // router was lost): the device holds the key; it keeps its device entry
  // (and frame counter) and needs no key transport.
  const mac::AcceptedFrameSecurity& frame = mHook.LastAccepted();
  if (frame.secured && !frame.linkKey && mac::IsNetworkPeer(mSecurity, aIeee)) {
    ++mCounters.securedRejoins;
    return Error::kNone;
  }
  BSN_RETURN_IF_ERROR(mac::AddNetworkPeer(mSecurity, aIeee, mac::kShortAddressUseExtended, aPanId));
  const Commissioned* entry = FindCommissioned(aIeee);
  if (entry == nullptr) {
    ++mCounters.admittedByAllowList;
    return Error::kNone;
  }
  Sweep();
  LinkKeyUse* slot = nullptr;
  for (LinkKeyUse& use : mLinkKeyInUse) {
    if (use.ieee == aIeee) slot = &use;
  }
  for (LinkKeyUse& use : mLinkKeyInUse) {
    if (slot == nullptr && use.ieee == 0) slot = &use;
  }
  if (slot == nullptr) return Error::kNoBufs;  // Too many admissions at once: refuse, the node retries.
  BSN_RETURN_IF_ERROR(mac::InstallLinkKey(mSecurity, aIeee, entry->linkKey));
  BSN_RETURN_IF_ERROR(mac::AddLinkKeyDevice(mSecurity, aIeee, aIeee, mac::kShortAddressUseExtended, aPanId));
  BSN_RETURN_IF_ERROR(mHook.AddLinkKeyPeer(aIeee));
  *slot = LinkKeyUse{aIeee, 0xffff, aPanId};
  ++mCounters.admittedByInstallCode;
  return Error::kNone;
}

void CoordinatorSecurity::HandleChildJoined(uint64_t aIeee, uint16_t aShortAddress, uint16_t aPanId) {
  for (RemoteJoiner& joiner : mRemoteJoiners) {
    if (joiner.ieee == aIeee) joiner = RemoteJoiner{};  // Now our own child.
  }
  if (mac::AddNetworkPeer(mSecurity, aIeee, aShortAddress, aPanId) != Error::kNone) {
    ++mCounters.keySendFailures;
    return;
  }
  if (!mHook.IsLinkKeyPeer(aIeee)) return;  // Holds the network key already (allow-list).
  for (LinkKeyUse& use : mLinkKeyInUse) {
    if (use.ieee != aIeee) continue;
    use.shortAddress = aShortAddress;
    use.panId = aPanId;
    IgnoreError(mHook.AddLinkKeyPeer(aIeee, aShortAddress));
    IgnoreError(mac::AddLinkKeyDevice(mSecurity, aIeee, aIeee, aShortAddress, aPanId));
  }
}

void CoordinatorSecurity::SendPendingKey(uint64_t aIeee, nwk::NldeDataSink& aNwk) {
  if (!mHook.IsLinkKeyPeer(aIeee)) return;
  for (const LinkKeyUse& use : mLinkKeyInUse) {
    if (use.ieee == aIeee && use.shortAddress != 0xffff) SendKey(use, aNwk);
  }
}

void CoordinatorSecurity::ResendPendingKeys(nwk::NldeDataSink& aNwk) {
  Sweep();
  for (const LinkKeyUse& use : mLinkKeyInUse) {
    if (use.ieee != 0 && use.shortAddress != 0xffff) SendKey(use, aNwk);
  }
  for (RemoteJoiner& joiner : mRemoteJoiners) {
    if (joiner.ieee == 0) continue;
    if (joiner.keysSent >= kMaxRemoteKeySends) {
      // Its router sends it away (and forgets its exemption); the
      // application drops its row (node_left).
      SendRemoveDevice(joiner.ieee, joiner.parent, aNwk);
      const uint16_t address = joiner.shortAddress;
      joiner = RemoteJoiner{};
      if (mApp != nullptr) mApp->HandleChildLeft(address);
      ++mCounters.remoteJoinsExpired;
      continue;
    }
    SendTunnelledKey(joiner, aNwk);
  }
}

size_t CoordinatorSecurity::PendingRemoteJoiners() const {
  size_t count = 0;
  for (const RemoteJoiner& joiner : mRemoteJoiners) count += joiner.ieee != 0 ? 1 : 0;
  return count;
}

void CoordinatorSecurity::HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) {
  UpdateDevice update;
  if (ParseUpdateDeviceFrame(aNsdu, update) != Error::kNotFound) {
    HandleUpdateDevice(aSrc, aNsdu);
    return;
  }
  // A router relays a child's frames only once the child uses the network
  // key (it is exempt from the minimum for data requests alone).
  CompleteRemoteJoiner(aSrc);
  if (mAps != nullptr) mAps->HandleNwkData(aSrc, aDst, aNsdu, aLqi);
}

void CoordinatorSecurity::CompleteRemoteJoiner(uint16_t aShortAddress) {
  for (RemoteJoiner& joiner : mRemoteJoiners) {
    if (joiner.ieee == 0 || joiner.shortAddress != aShortAddress) continue;
    joiner = RemoteJoiner{};
    ++mCounters.remoteJoinsCompleted;
  }
}

bool CoordinatorSecurity::IsRouterChildFrame(uint16_t aAddress) const {
  const mac::AcceptedFrameSecurity& frame = mHook.LastAccepted();
  if (mNlme == nullptr || !frame.secured || frame.linkKey || !frame.source.IsShort() ||
      frame.source.shortAddress != aAddress) {
    return false;
  }
  const nwk::NeighborTable& neighbors = mNlme->Neighbors();
  for (size_t i = 0; i < neighbors.Count(); ++i) {
    const nwk::Neighbor& n = neighbors.At(i);
    if (n.shortAddress == aAddress && n.relationship == nwk::Relationship::kChild &&
        n.deviceType == nwk::DeviceType::kRouter) {
      return true;
    }
  }
  return false;
}

void CoordinatorSecurity::HandleUpdateDevice(uint16_t aRouter, ByteView aNsdu) {
  UpdateDevice update;
  // From a router of ours that holds the network key, sent by itself (not
  // relayed, not under a link key): an end device holding the key cannot
  // claim children, nor move another device's address in our tables.
  if (ParseUpdateDeviceFrame(aNsdu, update) != Error::kNone || !IsRouterChildFrame(aRouter) || mNwk == nullptr ||
      update.status != UpdateDeviceStatus::kUnsecuredJoin || update.deviceIeee == 0) {
    ++mCounters.updatesRefused;
    return;
  }
  ++mCounters.updatesReceived;
  if (FindCommissioned(update.deviceIeee) == nullptr) {
    SendRemoveDevice(update.deviceIeee, aRouter, *mNwk);
    ++mCounters.remoteJoinsRefused;
    return;
  }
  RemoteJoiner* slot = nullptr;
  for (RemoteJoiner& joiner : mRemoteJoiners) {
    if (joiner.ieee == update.deviceIeee) slot = &joiner;
  }
  for (RemoteJoiner& joiner : mRemoteJoiners) {
    if (slot == nullptr && joiner.ieee == 0) slot = &joiner;
  }
  // The device's frames reach us through the router, but a rejoin request
  // of its own (its router lost) comes from its address under the key.
  if (slot == nullptr || mac::AddNetworkPeer(mSecurity, update.deviceIeee, update.deviceShort, mPanId) != Error::kNone) {
    ++mCounters.updatesRefused;  // The device gets no key; the router's table entry times out with it.
    return;
  }
  // A device that joins again before its first frame (its key wait ended:
  // JoinerSecurity) keeps its count of keys sent, so one that can never
  // read them (a wrong install code) is still given up after
  // kMaxRemoteKeySends (by the next ResendPendingKeys).
  const uint8_t keysSent = slot->ieee == update.deviceIeee ? slot->keysSent : 0;
  // The application first: it reports the node (HandleChildJoined, which
  // also ends any direct-child state of the device here, this slot too).
  if (mApp != nullptr) mApp->HandleChildJoined(update.deviceShort, update.deviceIeee);
  *slot = RemoteJoiner{update.deviceIeee, update.deviceShort, aRouter, keysSent};
  if (keysSent < kMaxRemoteKeySends) SendTunnelledKey(*slot, *mNwk);
}

void CoordinatorSecurity::SendRemoveDevice(uint64_t aIeee, uint16_t aRouter, nwk::NldeDataSink& aNwk) {
  uint8_t nsdu[kRemoveDeviceFrameLength] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  if (WriteRemoveDeviceFrame(aIeee, mApsCounter++, writer) == Error::kNone) {
    IgnoreError(aNwk.SendNwkData(aRouter, writer.Written(), 0));
  }
}

void CoordinatorSecurity::SendTunnelledKey(RemoteJoiner& aJoiner, nwk::NldeDataSink& aNwk) {
  ++aJoiner.keysSent;
  const Commissioned* entry = FindCommissioned(aJoiner.ieee);
  uint8_t inner[kSecuredTransportKeyFrameLength] = {};
  uint8_t nsdu[kTunnelledTransportKeyFrameLength] = {};
  ByteWriter innerWriter(inner, sizeof(inner));
  ByteWriter writer(nsdu, sizeof(nsdu));
  Error error = entry != nullptr ? WriteSecuredKey(*entry, false, innerWriter) : Error::kNotFound;
  if (error == Error::kNone) error = WriteTunnelFrame(aJoiner.ieee, innerWriter.Written(), mApsCounter++, writer);
  // To the router, one hop; it relays the inner frame to its child.
  if (error == Error::kNone) error = aNwk.SendNwkData(aJoiner.parent, writer.Written(), 1);
  ++(error == Error::kNone ? mCounters.remoteKeysSent : mCounters.remoteKeySendFailures);
  crypto::SecureZero(inner, sizeof(inner));
  crypto::SecureZero(nsdu, sizeof(nsdu));
}

Error CoordinatorSecurity::WriteSecuredKey(const Commissioned& aEntry, bool aNext, ByteWriter& aWriter) {
  uint8_t transportKey[crypto::kAesKeySize] = {};
  TransportKey key;
  std::memcpy(key.key, aNext ? mNextKey : mNetworkKey, sizeof(key.key));
  key.sequenceNumber = static_cast<uint8_t>(aNext ? mKeySequence + 1 : mKeySequence);
  key.destinationIeee = aEntry.ieee;
  key.sourceIeee = mOwnIeee;
  Error error = DeriveKeyTransportKey(mAes, aEntry.linkKey, transportKey);
  if (error == Error::kNone) {
    error = WriteSecuredTransportKeyFrame(mAes, transportKey, key, mApsCounter++, NextApsFrameCounter(), aWriter);
  }
  crypto::SecureZero(key.key, sizeof(key.key));
  crypto::SecureZero(transportKey, sizeof(transportKey));
  return error;
}

void CoordinatorSecurity::SendKey(const LinkKeyUse& aUse, nwk::NldeDataSink& aNwk) {
  TransportKey key;
  std::memcpy(key.key, mNetworkKey, sizeof(key.key));
  key.sequenceNumber = mKeySequence;
  key.destinationIeee = aUse.ieee;
  key.sourceIeee = mOwnIeee;
  uint8_t nsdu[kTransportKeyFrameLength] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  const Error written = WriteTransportKeyFrame(key, mApsCounter++, writer);
  std::memset(key.key, 0, sizeof(key.key));
  // Radius 1: the key goes to a child, never through a router.
  if (written != Error::kNone || aNwk.SendNwkData(aUse.shortAddress, writer.Written(), 1) != Error::kNone) {
    ++mCounters.keySendFailures;
  } else {
    ++mCounters.keysSent;
  }
  std::memset(nsdu, 0, sizeof(nsdu));
}

uint32_t CoordinatorSecurity::NextApsFrameCounter() {
  const uint32_t mac = mSecurity.FrameCounter().Value();
  if (mApsFrameCounter < mac) mApsFrameCounter = mac;
  return mApsFrameCounter++;
}

Error CoordinatorSecurity::BeginKeyRotation() {
  if (mKeySource == nullptr || mOwnIeee == 0) return Error::kInvalidState;
  // A draw equal to the current key (a broken generator) would not revoke anything.
  for (int attempt = 0; attempt < 4; ++attempt) {
    mKeySource->GenerateNetworkKey(mNextKey);
    if (!crypto::ConstantTimeEquals(mNextKey, mNetworkKey, sizeof(mNextKey))) break;
  }
  if (crypto::ConstantTimeEquals(mNextKey, mNetworkKey, sizeof(mNextKey))) return Error::kInvalidState;
  mRotating = true;
  mNextKeyRoomWaits = 0;
  ++mCounters.keyRotations;
  return Error::kNone;
}

Error CoordinatorSecurity::SendNextKey(uint64_t aIeee, uint16_t aShortAddress, nwk::NldeDataSink& aNwk) {
  if (!mRotating) return Error::kInvalidState;
  const Commissioned* entry = FindCommissioned(aIeee);
  if (entry == nullptr) {
    ++mCounters.nextKeySendFailures;
    return Error::kNotFound;
  }
  uint8_t nsdu[kSecuredTransportKeyFrameLength] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  Error error = WriteSecuredKey(*entry, true, writer);
  // The default radius: a router relays it to its children (under the
  // current key at the MAC; the payload is theirs alone to read).
  if (error == Error::kNone) error = aNwk.SendNwkData(aShortAddress, writer.Written(), 0);
  if (error == Error::kNone) {
    ++mCounters.nextKeysSent;
  } else if (error == Error::kNoBufs && mNextKeyRoomWaits < kMaxNextKeyRoomWaits) {
    // The queue is full (in a beacon-enabled PAN it drains only in the
    // CAP): this copy waits for room instead of being lost.
    ++mNextKeyRoomWaits;
    ++mCounters.nextKeySendsDeferred;
    error = Error::kBusy;
  } else {
    ++mCounters.nextKeySendFailures;
  }
  return error;
}

Error CoordinatorSecurity::SwitchKey(nwk::NldeDataSink& aNwk, bool aSwitchIfQueueFull) {
  if (!mRotating) return Error::kInvalidState;
  const uint8_t next = static_cast<uint8_t>(mKeySequence + 1);
  uint8_t nsdu[kSwitchKeyFrameLength] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  BSN_RETURN_IF_ERROR(WriteSwitchKeyFrame(next, mApsCounter++, writer));
  // The MAC secures the broadcast as it queues it: under the old key.
  const Error sent = aNwk.SendNwkData(0xffff, writer.Written(), 1);
  if (sent == Error::kNoBufs && !aSwitchIfQueueFull) return sent;
  // Switched even if the broadcast was refused: the removed device's key
  // must stop working now; a node that missed the switch rejoins.
  BSN_RETURN_IF_ERROR(mac::InstallNetworkKey(mSecurity, mNextKey));
  std::memcpy(mNetworkKey, mNextKey, sizeof(mNetworkKey));
  crypto::SecureZero(mNextKey, sizeof(mNextKey));
  mKeySequence = next;
  mRotating = false;
  ++mCounters.keySwitches;
  return sent;
}

void CoordinatorSecurity::Revoke(uint64_t aIeee) {
  IgnoreError(mac::RevokeNetworkPeer(mSecurity, aIeee));
  mHook.RemoveLinkKeyPeer(aIeee);
  Sweep();
  for (Commissioned& entry : mCommissioned) {
    if (entry.inUse && entry.ieee == aIeee) entry = Commissioned{};
  }
  ++mCounters.revoked;
}

}  // namespace bsn::coordinator
