// A sensor node's (joiner's) half of MAC security and admission
// (docs/security.md "Admission"), for any composition that owns a Mac and a
// NwkDataService (sim::NodeDevice, test nodes, firmware):
//  * InitWithInstallCode: the node holds only its install code; its link
//    key secures its frames (NetworkSecurityHook joining mode) until the
//    coordinator's Transport-Key command, accepted only under that link key
//    and only from the coordinator it associated with, gives it the network
//    key;
//  * InitWithNetworkKey: the network key was commissioned into the node
//    (coordinator allow-list admission).
// It sits between the NWK and the APS (NldeObserver): Transport-Key and
// Switch-Key commands end here, everything else goes on to the APS.
// Through a router (docs/security.md "Children of a router"): the router
// holds neither our link key nor (before us) a key in common with us, so
// our frames to it go unsecured and we accept unsecured frames from it
// (it is exempt from the data minimum while we join), but the only such
// frame acted on is the trust centre's Transport-Key, APS-secured under
// the key-transport key of our install code, which the router relays.
// Key rotation (docs/security.md "Key rotation"): a Transport-Key of the
// next key, APS-secured under the key-transport key of our install code,
// from our parent, is held until the parent's Switch-Key of that sequence
// number (MAC-secured under the current key) makes it current.
// Key wait (05-3474 4.6.3.2.3, apsSecurityTimeOutPeriod): a joiner that is
// joined but holds no network key kKeyWaitTimeoutUs later gives up the
// join (the observer leaves and joins again): a lost Update-Device or
// Transport-Key is then retried from the start instead of never.
#pragma once

#include <cstdint>

#include "bsn/coordinator/key_transport.hpp"
#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/mac/security/network_security_hook.hpp"
#include "bsn/nwk/nlde.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::coordinator {

class JoinerObserver {
 protected:
  ~JoinerObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // The node holds the network key now: the application may send.
  virtual void HandleNetworkKeyInstalled() = 0;
  // A rotation's next key is held (not current yet). A node that may miss
  // the Switch-Key broadcast (rx off when idle) calls SwitchToNextKey
  // after kNextKeySelfSwitchDelay.
  virtual void HandleNextKeyHeld() {}
  // Joined, but no network key came within kKeyWaitTimeoutUs: the join
  // failed; leave and join again (a composition that does nothing stays
  // joined without a key).
  virtual void HandleKeyWaitExpired() {}
};

// Longer than a whole rotation at the coordinator (2 rounds of one
// Transport-Key per 10 ms for at most 24 nodes, then the switch).
constexpr uint32_t kNextKeySelfSwitchDelayUs = 1000000;

// apsSecurityTimeOutPeriod for the network key. The trust centre sends it
// again every status interval (1 s): 3 s lets two resends of a lost key
// arrive before the joiner gives up, which it must do when no resend can
// come (its router's Update-Device was lost: the trust centre never heard
// of it).
constexpr uint32_t kKeyWaitTimeoutUs = 3000000;

struct JoinerCounters {
  uint32_t keysInstalled = 0;        // Transport-Key commands accepted.
  uint32_t keysRefused = 0;          // Transport-Key commands not under the link key, not for us, or malformed.
  uint32_t nextKeysHeld = 0;         // APS-secured Transport-Keys of a next key accepted.
  uint32_t nextKeysRefused = 0;      // APS-secured Transport-Keys that failed the MIC, were not from our parent, or stale.
  uint32_t keySwitches = 0;          // Switch-Key commands that made the held key current.
  uint32_t switchesRefused = 0;      // Switch-Key commands without a held key of that sequence, or not from our parent.
  uint32_t unsecuredDropped = 0;     // Unsecured frames from an exempt parent that were not our APS-secured Transport-Key.
  uint32_t keyWaitsExpired = 0;      // Joins given up: no network key kKeyWaitTimeoutUs after joining.
};

class JoinerSecurity final : public nwk::NldeObserver {
 public:
  // aStore persists the outgoing frame counter (nullptr: in memory only).
  // aScheduler runs the key wait.
  JoinerSecurity(Scheduler& aScheduler, crypto::AesEngine& aAes, mac::NonVolatileStore* aStore)
      : mAes(aAes),
        mSecurity(aAes, aStore),
        mHook(mSecurity),
        mKeyWaitTimer(aScheduler, &Timer::Member<JoinerSecurity, &JoinerSecurity::HandleKeyWaitTimer>, this) {}
  JoinerSecurity(const JoinerSecurity&) = delete;
  JoinerSecurity& operator=(const JoinerSecurity&) = delete;

  // Boot, one of the two. kInvalidArgs: bad install code (length, CRC).
  [[nodiscard]] Error InitWithInstallCode(uint64_t aOwnIeee, ByteView aInstallCode);
  [[nodiscard]] Error InitWithNetworkKey(uint64_t aOwnIeee, const uint8_t aNetworkKey[crypto::kAesKeySize]);

  // Where the frames that are not key transports go (the APS), and who
  // hears of the network key.
  void Bind(nwk::NldeObserver& aAps, JoinerObserver* aObserver) {
    mAps = &aAps;
    mObserver = aObserver;
  }

  // The node associated with the coordinator whose extended address the
  // MAC learnt from the association response (aMac.Pib()), at short
  // address aParentShort: frames from it are accepted under the link key
  // and, once installed, the network key.
  // Rejoined at the trust centre (short 0x0000), the MAC's coordinator
  // address is the old parent's: the trust centre's EUI-64 from its key is used.
  // Without the network key yet, the key wait starts.
  void HandleJoined(const mac::Mac& aMac, uint16_t aParentShort);
  // The node left (told to, or after its key wait): no key wait any more.
  void HandleLeft() { mKeyWaitTimer.Stop(); }
  bool IsWaitingForKey() const { return mKeyWaitTimer.IsRunning(); }

  bool HasNetworkKey() { return mac::HasNetworkKey(mSecurity); }
  // Makes the held next key current without a Switch-Key (see
  // JoinerObserver::HandleNextKeyHeld). False: no key held.
  bool SwitchToNextKey();
  bool HasNextKey() const { return mHasNextKey; }
  // The current network key's sequence number (from its Transport-Key).
  uint8_t KeySequenceNumber() const { return mKeySequence; }
  // The trust centre (the coordinator) that gave us the key; 0 before.
  uint64_t TrustCentreIeee() const { return mTrustCentreIeee; }
  uint16_t PanId() const { return mPanId; }
  mac::NetworkSecurityHook& Hook() { return mHook; }
  mac::MacSecurity& Security() { return mSecurity; }
  const JoinerCounters& Counters() const { return mCounters; }

  // nwk::NldeObserver.
  void HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) override;

 private:
  void HandleKeyTransport(uint16_t aSrc, Error aParsed, TransportKey& aKey);
  // An unsecured frame from our (exempt) router parent while joining.
  void HandleRelayedKeyTransport(uint16_t aSrc, ByteView aNsdu);
  // The network key is ours: our parent and the trust centre are its peers.
  void CompleteKeyInstall(TransportKey& aKey);
  // True if the frame was a rotation command (consumed).
  bool HandleRotationCommand(uint16_t aSrc, ByteView aNsdu);
  void HandleKeyWaitTimer();

  crypto::AesEngine& mAes;
  mac::MacSecurity mSecurity;
  mac::NetworkSecurityHook mHook;
  nwk::NldeObserver* mAps = nullptr;
  JoinerObserver* mObserver = nullptr;
  uint64_t mOwnIeee = 0;
  uint64_t mParentIeee = 0;
  uint64_t mTrustCentreIeee = 0;
  uint16_t mParentShort = 0xffff;
  uint16_t mPanId = 0xffff;
  uint8_t mKeySequence = 0;
  bool mHasKeyTransportKey = false;  // Only an install-code node can follow a rotation.
  uint8_t mKeyTransportKey[crypto::kAesKeySize] = {};
  bool mHasNextKey = false;
  uint8_t mNextSequence = 0;
  uint8_t mNextKey[crypto::kAesKeySize] = {};
  uint32_t mParentApsFrameCounter = 0;  // Highest APS frame counter accepted from the parent (replays).
  bool mHaveParentApsFrameCounter = false;
  JoinerCounters mCounters;
  Timer mKeyWaitTimer;
};

}  // namespace bsn::coordinator
