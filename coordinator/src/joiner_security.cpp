// JoinerSecurity: link key until the coordinator sends the network key.
#include "bsn/coordinator/joiner_security.hpp"

#include <cstring>

#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/crypto/constant_time.hpp"
#include "bsn/mac/security/network_security.hpp"

namespace bsn::coordinator {

Error JoinerSecurity::InitWithInstallCode(uint64_t aOwnIeee, ByteView aInstallCode) {
  uint8_t linkKey[crypto::kAesKeySize] = {};
  BSN_RETURN_IF_ERROR(DeriveLinkKey(mAes, aInstallCode, linkKey));
  mOwnIeee = aOwnIeee;
  mHasKeyTransportKey = DeriveKeyTransportKey(mAes, linkKey, mKeyTransportKey) == Error::kNone;
  BSN_RETURN_IF_ERROR(mac::PrepareNetworkSecurity(mSecurity));
  const Error installed = mac::InstallLinkKey(mSecurity, aOwnIeee, linkKey);
  std::memset(linkKey, 0, sizeof(linkKey));
  BSN_RETURN_IF_ERROR(installed);
  // A router parent relays our key in an unsecured data frame (it is
  // exempt from the minimum while we join through it; the override ends
  // with the joining phase, so a router never accepts its own joining
  // children's data unsecured).
  BSN_RETURN_IF_ERROR(mac::AllowExemptDevices(mSecurity, mac::FrameType::kData, mac::CommandId::kDataRequest));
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
  const bool trustCentre = aParentShort == mac::kTrustCentreShortAddress;
  // An NWK rejoin does not associate: the MAC still names the old parent.
  mParentIeee = trustCentre && mTrustCentreIeee != 0 ? mTrustCentreIeee : aMac.Pib().coordExtendedAddress;
  mParentShort = aParentShort;
  mPanId = aMac.Pib().panId;
  // Frames without addresses, and the implicit lookup, mean the coordinator.
  mSecurity.SetPanCoordinator(aParentShort, mParentIeee);
  if (mac::HasLinkKey(mSecurity, mOwnIeee)) {
    IgnoreError(mac::AddLinkKeyDevice(mSecurity, mOwnIeee, mParentIeee, aParentShort, mPanId));
  }
  if (HasNetworkKey()) {
    IgnoreError(mac::AddNetworkPeer(mSecurity, mParentIeee, aParentShort, mPanId));
  } else if (!trustCentre) {
    // Joining through a router: it may send us its relayed frame unsecured.
    IgnoreError(mac::SetDeviceExempt(mSecurity, mParentIeee, true));
  }
  if (!HasNetworkKey()) mKeyWaitTimer.StartIn(kKeyWaitTimeoutUs);
}

void JoinerSecurity::HandleKeyWaitTimer() {
  if (HasNetworkKey()) return;
  ++mCounters.keyWaitsExpired;
  if (mObserver != nullptr) mObserver->HandleKeyWaitExpired();
}

void JoinerSecurity::HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) {
  if (!mHook.LastAccepted().secured) {
    HandleRelayedKeyTransport(aSrc, aNsdu);  // Nothing else unsecured goes further.
    return;
  }
  TransportKey key;
  const Error parsed = ParseTransportKeyFrame(aNsdu, key);
  if (parsed != Error::kNotFound) {
    HandleKeyTransport(aSrc, parsed, key);
    return;
  }
  if (HandleRotationCommand(aSrc, aNsdu)) return;
  if (mAps != nullptr) mAps->HandleNwkData(aSrc, aDst, aNsdu, aLqi);
}

void JoinerSecurity::HandleKeyTransport(uint16_t aSrc, Error aParsed, TransportKey& aKey) {
  // Only a key sent under our own link key (which only we and the
  // coordinator that holds our install code know), by the coordinator we
  // associated with, to us.
  const mac::AcceptedFrameSecurity& frame = mHook.LastAccepted();
  const bool genuine = aParsed == Error::kNone && frame.linkKey && frame.keySource == mOwnIeee &&
                       aSrc == mParentShort && aKey.sourceIeee == mParentIeee && aKey.destinationIeee == mOwnIeee;
  if (!genuine || mac::InstallNetworkKey(mSecurity, aKey.key) != Error::kNone ||
      mac::AddNetworkPeer(mSecurity, mParentIeee, mParentShort, mPanId) != Error::kNone) {
    crypto::SecureZero(aKey.key, sizeof(aKey.key));
    ++mCounters.keysRefused;
    return;
  }
  CompleteKeyInstall(aKey);
}

void JoinerSecurity::HandleRelayedKeyTransport(uint16_t aSrc, ByteView aNsdu) {
  TransportKey key;
  uint32_t frameCounter = 0;
  // Only while we join, from the router we associated with, under our own
  // key-transport key (which only the trust centre holding our install
  // code can have used), to us.
  const Error parsed = mHasKeyTransportKey && mHook.IsJoining() && aSrc == mParentShort &&
                               aSrc != mac::kTrustCentreShortAddress
                           ? ParseSecuredTransportKeyFrame(mAes, mKeyTransportKey, aNsdu, key, frameCounter)
                           : Error::kNotFound;
  if (parsed == Error::kNotFound) {
    ++mCounters.unsecuredDropped;
    return;
  }
  if (parsed != Error::kNone || key.destinationIeee != mOwnIeee ||
      mac::InstallNetworkKey(mSecurity, key.key) != Error::kNone ||
      mac::AddNetworkPeer(mSecurity, mParentIeee, mParentShort, mPanId) != Error::kNone ||
      mac::AddNetworkPeer(mSecurity, key.sourceIeee, mac::kTrustCentreShortAddress, mPanId) != Error::kNone) {
    crypto::SecureZero(key.key, sizeof(key.key));
    ++mCounters.keysRefused;
    return;
  }
  IgnoreError(mac::SetDeviceExempt(mSecurity, mParentIeee, false));
  mParentApsFrameCounter = frameCounter;
  mHaveParentApsFrameCounter = true;
  CompleteKeyInstall(key);
}

void JoinerSecurity::CompleteKeyInstall(TransportKey& aKey) {
  mTrustCentreIeee = aKey.sourceIeee;
  crypto::SecureZero(aKey.key, sizeof(aKey.key));
  mKeySequence = aKey.sequenceNumber;
  mHasNextKey = false;
  mKeyWaitTimer.Stop();
  ++mCounters.keysInstalled;
  const bool first = mHook.IsJoining();
  mHook.SetJoining(false, mOwnIeee);
  IgnoreError(mac::AllowExemptDevices(mSecurity, mac::FrameType::kData, mac::CommandId::kDataRequest, false));
  if (first && mObserver != nullptr) mObserver->HandleNetworkKeyInstalled();
}

bool JoinerSecurity::HandleRotationCommand(uint16_t aSrc, ByteView aNsdu) {
  // Both commands come from the trust centre (our parent, or relayed by
  // it) under the network key at the MAC.
  const mac::AcceptedFrameSecurity& frame = mHook.LastAccepted();
  const bool fromParent = frame.secured && !frame.linkKey &&
                          (aSrc == mParentShort || aSrc == mac::kTrustCentreShortAddress);
  uint8_t sequence = 0;
  const Error switchParsed = ParseSwitchKeyFrame(aNsdu, sequence);
  if (switchParsed != Error::kNotFound) {
    if (switchParsed != Error::kNone || !fromParent || !mHasNextKey || sequence != mNextSequence ||
        !SwitchToNextKey()) {
      ++mCounters.switchesRefused;
    }
    return true;
  }
  TransportKey key;
  uint32_t frameCounter = 0;
  const Error parsed = mHasKeyTransportKey
                           ? ParseSecuredTransportKeyFrame(mAes, mKeyTransportKey, aNsdu, key, frameCounter)
                           : Error::kNotFound;
  if (parsed == Error::kNotFound) return false;
  const bool fresh = !mHaveParentApsFrameCounter || frameCounter > mParentApsFrameCounter;
  const uint64_t trustCentre = mTrustCentreIeee != 0 ? mTrustCentreIeee : mParentIeee;
  if (parsed != Error::kNone || !fromParent || !fresh || key.sourceIeee != trustCentre ||
      key.destinationIeee != mOwnIeee || key.sequenceNumber == mKeySequence) {
    crypto::SecureZero(key.key, sizeof(key.key));
    ++mCounters.nextKeysRefused;
    return true;
  }
  mParentApsFrameCounter = frameCounter;
  mHaveParentApsFrameCounter = true;
  std::memcpy(mNextKey, key.key, sizeof(mNextKey));
  crypto::SecureZero(key.key, sizeof(key.key));
  mNextSequence = key.sequenceNumber;
  const bool first = !mHasNextKey;
  mHasNextKey = true;
  ++mCounters.nextKeysHeld;
  if (first && mObserver != nullptr) mObserver->HandleNextKeyHeld();
  return true;
}

bool JoinerSecurity::SwitchToNextKey() {
  if (!mHasNextKey || mac::InstallNetworkKey(mSecurity, mNextKey) != Error::kNone) return false;
  crypto::SecureZero(mNextKey, sizeof(mNextKey));
  mHasNextKey = false;
  mKeySequence = mNextSequence;
  ++mCounters.keySwitches;
  return true;
}

}  // namespace bsn::coordinator
