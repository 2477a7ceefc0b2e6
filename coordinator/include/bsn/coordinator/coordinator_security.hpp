// The coordinator's half of MAC security and admission (docs/security.md):
// the network key (ENC-MIC-32, key id mode 1) on every data frame, the
// commissioning table of install-code link keys, and the admission steps:
//  1. association indication of an admitted device (commissioned by install
//     code, or on the allow-list and holding the network key already):
//     PrepareAdmission makes it a peer of the network key (short 0xfffe)
//     and, for an install-code device, installs its link key and makes it
//     a link-key peer of the hook, so its association poll (secured under
//     its link key) is accepted;
//  2. child joined: the assigned short address goes into the device table,
//     and an install-code device is sent the network key in an APS
//     Transport-Key command, secured at the MAC under its link key;
//  3. the device's first network-key frame ends the link-key phase (the
//     hook drops the peer; the link-key slot is retired on the next sweep);
//  4. Revoke: the device is blacklisted for the network key and its link
//     key and commissioning entry are deleted;
//  5. key rotation (after a removal, since the removed device still knows
//     the network key): a new key (sequence number + 1) from the
//     NetworkKeySource goes to every remaining device in a Transport-Key
//     command APS-secured under that device's key-transport key
//     (key_rotation_frames.hpp), then a Switch-Key broadcast, secured under
//     the old key, makes it current at both ends;
//  6. a device that joined one of our routers (docs/security.md "Children
//     of a router"): the router's Update-Device (under the network key)
//     names it; if commissioned, its Transport-Key, APS-secured under its
//     key-transport key, goes to the router in a Tunnel command (resent
//     until the device's first frame arrives) and the application hears of
//     the child; if not, a Remove-Device makes the router send it away.
//     A device that rejoins with an NWK rejoin request secured under the
//     network key is re-admitted without a link-key phase.
// Sits between the NWK and the APS (NldeObserver): Update-Device ends here.
// Portable core: fixed tables, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/coordinator/key_transport.hpp"
#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/mac/security/network_security_hook.hpp"
#include "bsn/nwk/nlde.hpp"
#include "bsn/nwk/nlme.hpp"

namespace bsn::coordinator {

// Install codes the coordinator holds (one per body sensor and spare).
constexpr size_t kMaxCommissionedNodes = 32;
// Devices joining through routers at once (until their first frame).
constexpr size_t kMaxRemoteJoiners = 8;
// Tunneled Transport-Keys per such device (the first and the periodic
// resends, one per status interval) before it is given up: one that never
// verifies its key (wrong install code) or whose router is gone must not
// hold a slot, and keep the NWK busy, for ever.
constexpr uint8_t kMaxRemoteKeySends = 8;
// Transport-Keys of one rotation that may wait for room in the MAC queue
// (SendNextKey's kBusy) before a refused one is skipped as a failure. In a
// beacon-enabled PAN frames drain only through the CAP, so the queue can
// stay full for a beacon interval; the rotation driver tries again every
// kKeyRotationSendInterval (10 ms): 100 waits, 1 s in all, against a
// channel that lets nothing out. The removed device's key works until the
// switch, so the waits must stay bounded.
constexpr uint16_t kMaxNextKeyRoomWaits = 100;

struct CoordinatorSecurityCounters {
  uint32_t commissioned = 0;          // Install codes accepted.
  uint32_t commissionRefused = 0;     // Install codes with a bad length or CRC, or table full.
  uint32_t admittedByInstallCode = 0; // Admissions that took the link-key path.
  uint32_t admittedByAllowList = 0;   // Admissions of devices expected to hold the network key.
  uint32_t keysSent = 0;              // Transport-Key commands handed to the NWK.
  uint32_t keySendFailures = 0;       // The NWK refused one (queue full), or a table was full.
  uint32_t revoked = 0;
  uint32_t keyRotations = 0;          // Rotations begun (a new network key drawn).
  uint32_t nextKeysSent = 0;          // APS-secured Transport-Key commands of a rotation handed to the NWK.
  uint32_t nextKeySendFailures = 0;   // The NWK refused one, or the device has no link key here.
  uint32_t nextKeySendsDeferred = 0;  // Refused for want of room in the NWK/MAC queue: to be tried again (kBusy).
  uint32_t keySwitches = 0;           // Switch-Key broadcasts (the new key current here).
  uint32_t updatesReceived = 0;       // Update-Device commands from routers (under the network key).
  uint32_t updatesRefused = 0;        // Update-Device commands not from a router child under the network key, malformed, or table full.
  uint32_t remoteKeysSent = 0;        // Tunnel commands (a child's Transport-Key) handed to the NWK.
  uint32_t remoteKeySendFailures = 0;
  uint32_t remoteJoinsRefused = 0;    // Devices of a router that were not commissioned: Remove-Device sent.
  uint32_t remoteJoinsCompleted = 0;  // Devices of a router whose first frame arrived (they hold the key).
  uint32_t securedRejoins = 0;        // Rejoins under the network key admitted without a link-key phase.
  uint32_t remoteJoinsExpired = 0;    // Devices of a router given up after kMaxRemoteKeySends keys without a frame (then removed).
};

// Where new network keys come from: firmware passes its true random
// generator (the MC13224 has none: an entropy-seeded DRBG), a simulation a
// seeded stream.
class NetworkKeySource {
 protected:
  ~NetworkKeySource() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void GenerateNetworkKey(uint8_t aKey[crypto::kAesKeySize]) = 0;
};

class CoordinatorSecurity final : public nwk::NldeObserver {
 public:
  // aStore persists the outgoing frame counter (nullptr: in memory only, a
  // simulation that never reboots the device).
  CoordinatorSecurity(crypto::AesEngine& aAes, mac::NonVolatileStore* aStore)
      : mAes(aAes), mSecurity(aAes, aStore), mHook(mSecurity) {}
  CoordinatorSecurity(const CoordinatorSecurity&) = delete;
  CoordinatorSecurity& operator=(const CoordinatorSecurity&) = delete;

  // Boot: the network key, the level policy, the frame counter restored.
  [[nodiscard]] Error Init(const uint8_t aNetworkKey[crypto::kAesKeySize], uint64_t aOwnIeee);
  // Step 6's wiring: frames that are not ours go to aAps; aApp hears of a
  // router's children (HandleChildJoined); aNwk sends Tunnel/Remove-Device;
  // aNlme says which devices joined us as routers (only they may send
  // Update-Device).
  void Bind(nwk::NldeObserver& aAps, nwk::NlmeObserver& aApp, nwk::NldeDataSink& aNwk, const nwk::Nlme& aNlme) {
    mAps = &aAps;
    mApp = &aApp;
    mNwk = &aNwk;
    mNlme = &aNlme;
  }

  // Commissioning (from the host): aInstallCode is kInstallCodeLength
  // octets with a valid CRC. kInvalidArgs: bad code; kNoBufs: table full.
  [[nodiscard]] Error CommissionNode(uint64_t aIeee, ByteView aInstallCode);
  bool IsCommissioned(uint64_t aIeee) const { return FindCommissioned(aIeee) != nullptr; }

  // The network is up on aPanId: every commissioned device becomes a peer
  // of the network key (by its EUI-64), so one that still holds the key
  // from before a restart of this coordinator can send its NWK rejoin
  // request (secured, from its extended address) and be heard.
  void HandleNetworkFormed(uint16_t aPanId);

  // Step 1 (the device is admitted). kNoBufs: a security table is full
  // (the association must then be refused). For an NWK rejoin request
  // that came under the network key (the device proved it holds it), no
  // link-key phase.
  [[nodiscard]] Error PrepareAdmission(uint64_t aIeee, uint16_t aPanId);
  // Step 2: the assigned short address (the NLME's child joined).
  void HandleChildJoined(uint64_t aIeee, uint16_t aShortAddress, uint16_t aPanId);
  // Step 2, once the association response was delivered: aNwk sends the
  // Transport-Key command (if aIeee is in its link-key phase).
  void SendPendingKey(uint64_t aIeee, nwk::NldeDataSink& aNwk);
  // Step 4: blacklisted for the network key, link key and install code deleted.
  void Revoke(uint64_t aIeee);
  // Retires the link keys of devices that completed step 3.
  void Sweep();
  // Sends the network key again to joined devices still in the link-key
  // phase (the first Transport-Key was lost), and through their router to
  // a router's children that have not sent a frame yet; called periodically.
  void ResendPendingKeys(nwk::NldeDataSink& aNwk);
  // Step 6: children of routers still waiting for their first frame.
  size_t PendingRemoteJoiners() const;

  // nwk::NldeObserver.
  void HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) override;

  // Step 5. aSource null: removals revoke only (no rotation).
  void SetKeySource(NetworkKeySource* aSource) { mKeySource = aSource; }
  // Draws the next key (a rotation already under way starts again with a
  // fresh one). kInvalidState: no key source or not initialised.
  [[nodiscard]] Error BeginKeyRotation();
  bool IsRotating() const { return mRotating; }
  // The next key to aIeee (at aShortAddress), APS-secured under the
  // key-transport key of its install code. kNotFound: not commissioned
  // here (an allow-listed device has no link key: it cannot follow a
  // rotation and must be re-admitted); kInvalidState: not rotating;
  // kBusy: no room in the NWK/MAC queue now, call again for this device
  // later (nextKeySendsDeferred); kNoBufs: no room once this rotation's
  // kMaxNextKeyRoomWaits are spent (a failure: that copy is not sent).
  [[nodiscard]] Error SendNextKey(uint64_t aIeee, uint16_t aShortAddress, nwk::NldeDataSink& aNwk);
  // Broadcasts Switch-Key (radius 1, under the current key), then makes
  // the next key current here; key transports to joiners carry it from now.
  // With aSwitchIfQueueFull false, a broadcast the MAC refuses for want of
  // buffers (kNoBufs) switches nothing, so the caller can try again later.
  [[nodiscard]] Error SwitchKey(nwk::NldeDataSink& aNwk, bool aSwitchIfQueueFull = true);
  // The current network key's sequence number (0 at formation).
  uint8_t KeySequenceNumber() const { return mKeySequence; }

  mac::NetworkSecurityHook& Hook() { return mHook; }
  mac::MacSecurity& Security() { return mSecurity; }
  const mac::MacSecurity& Security() const { return mSecurity; }
  const CoordinatorSecurityCounters& Counters() const { return mCounters; }

 private:
  struct Commissioned {
    bool inUse = false;
    uint64_t ieee = 0;
    uint8_t linkKey[crypto::kAesKeySize] = {};
  };
  // A device whose link key is in the key table.
  struct LinkKeyUse {
    uint64_t ieee = 0;  // 0: free.
    uint16_t shortAddress = 0xffff;  // Assigned (step 2), else 0xffff.
    uint16_t panId = 0xffff;
  };
  // A child of one of our routers, until its first frame arrives.
  struct RemoteJoiner {
    uint64_t ieee = 0;  // 0: free.
    uint16_t shortAddress = 0xffff;
    uint16_t parent = 0xffff;
    uint8_t keysSent = 0;
  };
  const Commissioned* FindCommissioned(uint64_t aIeee) const;
  void SendKey(const LinkKeyUse& aUse, nwk::NldeDataSink& aNwk);
  uint32_t NextApsFrameCounter();
  // An APS-secured Transport-Key of the current (aNext: the next) key for
  // aIeee under the key-transport key of its install code, into aWriter.
  Error WriteSecuredKey(const Commissioned& aEntry, bool aNext, ByteWriter& aWriter);
  void HandleUpdateDevice(uint16_t aRouter, ByteView aNsdu);
  // aAddress joined us as a router, and the frame being handled came from it directly.
  bool IsRouterChildFrame(uint16_t aAddress) const;
  void SendTunnelledKey(RemoteJoiner& aJoiner, nwk::NldeDataSink& aNwk);
  // Remove-Device: aRouter tells its child aIeee to leave.
  void SendRemoveDevice(uint64_t aIeee, uint16_t aRouter, nwk::NldeDataSink& aNwk);
  void CompleteRemoteJoiner(uint16_t aShortAddress);

  crypto::AesEngine& mAes;
  mac::MacSecurity mSecurity;
  mac::NetworkSecurityHook mHook;
  nwk::NldeObserver* mAps = nullptr;
  nwk::NlmeObserver* mApp = nullptr;
  nwk::NldeDataSink* mNwk = nullptr;
  const nwk::Nlme* mNlme = nullptr;
  RemoteJoiner mRemoteJoiners[kMaxRemoteJoiners];
  Commissioned mCommissioned[kMaxCommissionedNodes];
  LinkKeyUse mLinkKeyInUse[mac::kMaxLinkKeyPeers];
  uint8_t mNetworkKey[crypto::kAesKeySize] = {};
  uint64_t mOwnIeee = 0;
  uint8_t mApsCounter = 0;
  uint16_t mPanId = 0xffff;  // 0xffff: not formed yet.
  NetworkKeySource* mKeySource = nullptr;
  bool mRotating = false;
  uint8_t mKeySequence = 0;
  uint8_t mNextKey[crypto::kAesKeySize] = {};
  uint16_t mNextKeyRoomWaits = 0;  // This rotation's kBusy answers so far.
  // APS security frame counter (nonces under key-transport keys): never
  // below the MAC's persisted counter, so it does not repeat after a reboot.
  uint32_t mApsFrameCounter = 0;
  CoordinatorSecurityCounters mCounters;
};

}  // namespace bsn::coordinator
