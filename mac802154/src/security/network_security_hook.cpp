// NetworkSecurityHook: network key by default, a joiner's link key while it
// has no network key; and the link-key slots of the key table.
#include "bsn/mac/security/network_security_hook.hpp"

#include <cstring>

#include "bsn/mac/security/mac_security_hook.hpp"

namespace bsn::mac {
namespace {

KeyIdLookupDescriptor LinkKeyLookup(ExtendedAddress aJoinerExt) {
  return MakeIndexLookup(KeyIdMode::kSource8, aJoinerExt, kLinkKeyIndex);
}

bool IsNetworkKeyRequest(const McpsSecurity& aSecurity) {
  return aSecurity.level != SecurityLevel::kNone && aSecurity.keyIdMode == KeyIdMode::kIndex &&
         aSecurity.keyIndex == kNetworkKeyIndex;
}

// A retired link-key slot: no lookup entry left.
KeyDescriptor* FindFreeSlot(SecurityTables& aTables) {
  for (uint8_t handle = 0; handle < aTables.KeyCount(); ++handle) {
    if (aTables.GetKey(handle)->keyIdLookupListEntries == 0) return aTables.GetKey(handle);
  }
  return nullptr;
}

}  // namespace

const NetworkSecurityHook::Peer* NetworkSecurityHook::FindPeer(ExtendedAddress aExt) const {
  for (const Peer& peer : mPeers) {
    if (peer.inUse && peer.ext == aExt) return &peer;
  }
  return nullptr;
}

NetworkSecurityHook::Peer* NetworkSecurityHook::FindPeer(const MacAddress& aAddress) {
  for (Peer& peer : mPeers) {
    if (!peer.inUse) continue;
    if (aAddress.IsExtended() && peer.ext == aAddress.extendedAddress) return &peer;
    if (aAddress.IsShort() && peer.shortAddress != kShortAddressUseExtended &&
        peer.shortAddress == aAddress.shortAddress) {
      return &peer;
    }
  }
  return nullptr;
}

Error NetworkSecurityHook::AddLinkKeyPeer(ExtendedAddress aExt, ShortAddress aShort) {
  return AddPeer(aExt, aShort, false);
}

Error NetworkSecurityHook::AddUnsecuredPeer(ExtendedAddress aExt, ShortAddress aShort) {
  BSN_RETURN_IF_ERROR(AddPeer(aExt, aShort, true));
  return SetDeviceExempt(mSecurity, aExt, true);
}

Error NetworkSecurityHook::AddPeer(ExtendedAddress aExt, ShortAddress aShort, bool aUnsecured) {
  Peer* free = nullptr;
  for (Peer& peer : mPeers) {
    if (peer.inUse && peer.ext == aExt) {
      peer.shortAddress = aShort;
      peer.unsecured = aUnsecured;
      return Error::kNone;
    }
    if (!peer.inUse && free == nullptr) free = &peer;
  }
  if (free == nullptr) {
    ++mCounters.peersTableFull;
    return Error::kNoBufs;
  }
  free->inUse = true;
  free->unsecured = aUnsecured;
  free->ext = aExt;
  free->shortAddress = aShort;
  return Error::kNone;
}

void NetworkSecurityHook::RemoveLinkKeyPeer(ExtendedAddress aExt) {
  for (Peer& peer : mPeers) {
    if (!peer.inUse || peer.ext != aExt) continue;
    if (peer.unsecured) IgnoreError(SetDeviceExempt(mSecurity, aExt, false));
    peer = Peer{};
  }
}

Status NetworkSecurityHook::SecureFrame(Frame& aFrame, const McpsSecurity& aSecurity, ExtendedAddress aOwnExtAddress,
                                        MutableByteView aPsdu, size_t& aLength) {
  OutgoingSecurity request = ToOutgoingSecurity(aSecurity);
  if (IsNetworkKeyRequest(aSecurity)) {
    const Peer* peer = mJoining ? nullptr : FindPeer(aFrame.dst);
    // A joiner shares a key only with the trust centre; a joining child of
    // ours shares none with us.
    const bool toRouter = aFrame.dst.IsShort() && aFrame.dst.shortAddress != kTrustCentreShortAddress;
    if ((mJoining && toRouter) || (peer != nullptr && peer->unsecured)) {
      request.level = SecurityLevel::kNone;
      ++mCounters.txUnsecuredJoining;
    } else if (mJoining || peer != nullptr) {
      request.level = kLinkKeySecurityLevel;
      request.keyIdMode = KeyIdMode::kSource8;
      request.keySource = mJoining ? mOwnExt : peer->ext;
      request.keyIndex = kLinkKeyIndex;
      ++mCounters.txLinkKey;
    }
  }
  return ToMacStatus(mSecurity.SecureOutgoingFrame(aFrame, request, aOwnExtAddress, aPsdu, aLength));
}

Status NetworkSecurityHook::UnsecureFrame(MutableByteView aPsdu, Frame& aFrame) {
  const Status status = ToMacStatus(mSecurity.UnsecureIncomingFrame(aPsdu, aFrame));
  if (status != Status::kSuccess) {
    if (mRejectionObserver != nullptr) mRejectionObserver->HandleFrameRejected(aFrame.src, status);
    return status;
  }
  mLastAccepted = AcceptedFrameSecurity{};
  mLastAccepted.secured = aFrame.securityEnabled;
  mLastAccepted.source = aFrame.src;
  if (!aFrame.securityEnabled) return status;
  const SecurityHeader& header = aFrame.security;
  mLastAccepted.keySource = header.keySource;
  mLastAccepted.linkKey = header.keyIdMode == KeyIdMode::kSource8 && header.keyIndex == kLinkKeyIndex;
  if (mLastAccepted.linkKey) {
    ++mCounters.rxLinkKey;
  } else if (header.keyIdMode == KeyIdMode::kIndex) {
    // The peer proved it holds the network key: back to the network key
    // (and no longer exempt from the minimum).
    if (Peer* peer = FindPeer(aFrame.src)) {
      if (peer->unsecured) IgnoreError(SetDeviceExempt(mSecurity, peer->ext, false));
      *peer = Peer{};
      ++mCounters.peersCompleted;
    }
  }
  return status;
}

Error InstallLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt, const uint8_t aKey[crypto::kAesKeySize]) {
  SecurityTables& tables = aSecurity.Tables();
  if (KeyDescriptor* existing = tables.LookupKey(LinkKeyLookup(aJoinerExt))) {
    std::memcpy(existing->key, aKey, crypto::kAesKeySize);
    return Error::kNone;
  }
  KeyDescriptor key;
  std::memcpy(key.key, aKey, crypto::kAesKeySize);
  BSN_RETURN_IF_ERROR(key.AddLookup(LinkKeyLookup(aJoinerExt)));
  BSN_RETURN_IF_ERROR(key.AddAllUsages());
  if (KeyDescriptor* slot = FindFreeSlot(tables)) {
    *slot = key;
    return Error::kNone;
  }
  uint8_t handle = 0;
  return tables.AddKey(key, handle);
}

Error AddLinkKeyDevice(MacSecurity& aSecurity, ExtendedAddress aJoinerExt, ExtendedAddress aPeerExt,
                       ShortAddress aPeerShort, PanId aPanId) {
  SecurityTables& tables = aSecurity.Tables();
  KeyDescriptor* key = tables.LookupKey(LinkKeyLookup(aJoinerExt));
  if (key == nullptr) return Error::kNotFound;
  uint8_t handle = 0;
  bool found = false;
  for (uint8_t i = 0; i < tables.DeviceCount(); ++i) {
    if (tables.GetDevice(i)->extAddress == aPeerExt) {
      handle = i;
      found = true;
      break;
    }
  }
  if (found) {
    tables.GetDevice(handle)->shortAddress = aPeerShort;
    tables.GetDevice(handle)->panId = aPanId;
  } else {
    DeviceDescriptor device;
    device.extAddress = aPeerExt;
    device.shortAddress = aPeerShort;
    device.panId = aPanId;
    BSN_RETURN_IF_ERROR(tables.AddDevice(device, handle));
  }
  // A link key belongs to one device: the new peer replaces any other.
  key->keyDeviceListEntries = 0;
  return key->AddDevice(handle, true);
}

void RetireLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt) {
  if (KeyDescriptor* key = aSecurity.Tables().LookupKey(LinkKeyLookup(aJoinerExt))) *key = KeyDescriptor{};
}

bool HasLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt) {
  return aSecurity.Tables().LookupKey(LinkKeyLookup(aJoinerExt)) != nullptr;
}

Error AllowExemptDevices(MacSecurity& aSecurity, FrameType aType, CommandId aCommand, bool aAllow) {
  SecurityTables& tables = aSecurity.Tables();
  for (uint8_t i = 0; i < tables.SecurityLevelCount(); ++i) {
    SecurityLevelDescriptor* level = tables.GetSecurityLevel(i);
    if (level->frameType != aType || (aType == FrameType::kCommand && level->commandFrameIdentifier != aCommand)) {
      continue;
    }
    level->deviceOverrideSecurityMinimum = aAllow;
    return Error::kNone;
  }
  return Error::kNotFound;
}

Error SetDeviceExempt(MacSecurity& aSecurity, ExtendedAddress aExt, bool aExempt) {
  SecurityTables& tables = aSecurity.Tables();
  for (uint8_t i = 0; i < tables.DeviceCount(); ++i) {
    if (tables.GetDevice(i)->extAddress != aExt) continue;
    tables.GetDevice(i)->exempt = aExempt;
    return Error::kNone;
  }
  return Error::kNotFound;
}

}  // namespace bsn::mac
