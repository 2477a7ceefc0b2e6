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
// It sits between the NWK and the APS (NldeObserver): Transport-Key
// commands end here, everything else goes on to the APS.
#pragma once

#include <cstdint>

#include "bsn/coordinator/key_transport.hpp"
#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/mac/security/network_security_hook.hpp"
#include "bsn/nwk/nlde.hpp"

namespace bsn::coordinator {

class JoinerObserver {
 protected:
  ~JoinerObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // The node holds the network key now: the application may send.
  virtual void HandleNetworkKeyInstalled() = 0;
};

struct JoinerCounters {
  uint32_t keysInstalled = 0;        // Transport-Key commands accepted.
  uint32_t keysRefused = 0;          // Transport-Key commands not under the link key, not for us, or malformed.
};

class JoinerSecurity final : public nwk::NldeObserver {
 public:
  // aStore persists the outgoing frame counter (nullptr: in memory only).
  JoinerSecurity(crypto::AesEngine& aAes, mac::NonVolatileStore* aStore) : mAes(aAes), mSecurity(aAes, aStore), mHook(mSecurity) {}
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
  void HandleJoined(const mac::Mac& aMac, uint16_t aParentShort);

  bool HasNetworkKey() { return mac::HasNetworkKey(mSecurity); }
  mac::NetworkSecurityHook& Hook() { return mHook; }
  mac::MacSecurity& Security() { return mSecurity; }
  const JoinerCounters& Counters() const { return mCounters; }

  // nwk::NldeObserver.
  void HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) override;

 private:
  crypto::AesEngine& mAes;
  mac::MacSecurity mSecurity;
  mac::NetworkSecurityHook mHook;
  nwk::NldeObserver* mAps = nullptr;
  JoinerObserver* mObserver = nullptr;
  uint64_t mOwnIeee = 0;
  uint64_t mParentIeee = 0;
  uint16_t mParentShort = 0xffff;
  uint16_t mPanId = 0xffff;
  JoinerCounters mCounters;
};

}  // namespace bsn::coordinator
