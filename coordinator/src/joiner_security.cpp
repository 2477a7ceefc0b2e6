// JoinerSecurity: link key until the coordinator sends the network key.
#include "bsn/coordinator/joiner_security.hpp"

#include <cstring>

#include "bsn/mac/security/network_security.hpp"

namespace bsn::coordinator {

Error JoinerSecurity::InitWithInstallCode(uint64_t aOwnIeee, ByteView aInstallCode) {
  uint8_t linkKey[crypto::kAesKeySize] = {};
  BSN_RETURN_IF_ERROR(DeriveLinkKey(mAes, aInstallCode, linkKey));
  mOwnIeee = aOwnIeee;
  BSN_RETURN_IF_ERROR(mac::PrepareNetworkSecurity(mSecurity));
  const Error installed = mac::InstallLinkKey(mSecurity, aOwnIeee, linkKey);
  std::memset(linkKey, 0, sizeof(linkKey));
  BSN_RETURN_IF_ERROR(installed);
  mHook.SetJoining(true, aOwnIeee);
  return mSecurity.Restore();
}

Error JoinerSecurity::InitWithNetworkKey(uint64_t aOwnIeee, const uint8_t aNetworkKey[crypto::kAesKeySize]) {
  mOwnIeee = aOwnIeee;
  BSN_RETURN_IF_ERROR(mac::InstallNetworkSecurity(mSecurity, aNetworkKey));
  mHook.SetJoining(false, aOwnIeee);
  return mSecurity.Restore();
}

void JoinerSecurity::HandleJoined(const mac::Mac& aMac, uint16_t aParentShort) {
  mParentIeee = aMac.Pib().coordExtendedAddress;
  mParentShort = aParentShort;
  mPanId = aMac.Pib().panId;
  // Frames without addresses, and the implicit lookup, mean the coordinator.
  mSecurity.SetPanCoordinator(aParentShort, mParentIeee);
  if (mac::HasLinkKey(mSecurity, mOwnIeee)) {
    IgnoreError(mac::AddLinkKeyDevice(mSecurity, mOwnIeee, mParentIeee, aParentShort, mPanId));
  }
  if (HasNetworkKey()) IgnoreError(mac::AddNetworkPeer(mSecurity, mParentIeee, aParentShort, mPanId));
}

void JoinerSecurity::HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) {
  TransportKey key;
  const Error parsed = ParseTransportKeyFrame(aNsdu, key);
  if (parsed == Error::kNotFound) {
    if (mAps != nullptr) mAps->HandleNwkData(aSrc, aDst, aNsdu, aLqi);
    return;
  }
  // Only a key sent under our own link key (which only we and the
  // coordinator that holds our install code know), by the coordinator we
  // associated with, to us.
  const mac::AcceptedFrameSecurity& frame = mHook.LastAccepted();
  const bool genuine = parsed == Error::kNone && frame.linkKey && frame.keySource == mOwnIeee &&
                       aSrc == mParentShort && key.sourceIeee == mParentIeee && key.destinationIeee == mOwnIeee;
  if (!genuine || mac::InstallNetworkKey(mSecurity, key.key) != Error::kNone ||
      mac::AddNetworkPeer(mSecurity, mParentIeee, mParentShort, mPanId) != Error::kNone) {
    std::memset(key.key, 0, sizeof(key.key));
    ++mCounters.keysRefused;
    return;
  }
  std::memset(key.key, 0, sizeof(key.key));
  ++mCounters.keysInstalled;
  const bool first = mHook.IsJoining();
  mHook.SetJoining(false, mOwnIeee);
  if (first && mObserver != nullptr) mObserver->HandleNetworkKeyInstalled();
}

}  // namespace bsn::coordinator
