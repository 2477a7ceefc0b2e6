// One coordinator device: the MAC over a radio, the MAC/NWK adapter, the NWK
// data service, the APS data service, the NLME and the Coordinator
// application, wired to each other by reference (no heap). Firmware makes
// one of these with its radio driver and UART sink; the simulator one per
// simulated coordinator. Secure by default (docs/security.md): the MAC runs
// the 802.15.4 security procedures with the network key (ENC-MIC-32) and
// the coordinator admits only commissioned nodes. With a BSN schedule
// configured the PAN is beacon-enabled and streams in BSN slots
// (coordinator_bsn_streams.hpp); without, a nonbeacon PAN.
#pragma once

#include <optional>

#include "bsn/coordinator/coordinator.hpp"
#include "bsn/coordinator/coordinator_bsn_streams.hpp"
#include "bsn/coordinator/coordinator_security.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/coordinator/mac_nwk_adapter.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::coordinator {

struct CoordinatorDeviceSecurity {
  bool enabled = true;  // false: frames in clear, everyone admitted (tests of the layers below only)
  // The network key. Firmware passes one from its true random generator;
  // without one (simulation) it is drawn from the device's seeded random
  // streams on a stream of its own, never sent in clear either way.
  bool hasNetworkKey = false;
  uint8_t networkKey[crypto::kAesKeySize] = {};
  mac::NonVolatileStore* frameCounterStore = nullptr;  // nullptr: in memory (simulation).
  // Keys of the rotations after a removal (firmware: its true random
  // generator); nullptr: the seeded stream the first key came from.
  NetworkKeySource* keySource = nullptr;
};

// Network keys from copies of the device's two seeded streams mixed onto a
// stream of its own: the MAC and NWK sequences are not advanced (runs stay
// as they were) and the keys do not repeat values those streams produce.
class SeededNetworkKeySource final : public NetworkKeySource {
 public:
  SeededNetworkKeySource(Rng aMacRng, Rng aNwkRng) : mRng(Seed(aMacRng, aNwkRng), kKeyStream) {}
  void GenerateNetworkKey(uint8_t aKey[crypto::kAesKeySize]) override {
    for (size_t i = 0; i < crypto::kAesKeySize; i += 4) {
      const uint32_t word = mRng.NextUint32();
      for (size_t j = 0; j < 4; ++j) aKey[i + j] = static_cast<uint8_t>(word >> (8 * j));
    }
  }

 private:
  static constexpr uint64_t kKeyStream = 0x6e65746b6579ULL;  // "netkey"
  static uint64_t Seed(Rng aMacRng, Rng aNwkRng) {
    const uint64_t seed = (static_cast<uint64_t>(aMacRng.NextUint32()) << 32) ^ aNwkRng.NextUint32();
    return seed ^ 0x9e3779b97f4a7c15ULL;
  }
  Rng mRng;
};

class CoordinatorDevice {
 public:
  // aMacRng drives CSMA-CA backoffs, aNwkRng broadcast jitter and PAN ID
  // choice (two seeded streams in simulation).
  CoordinatorDevice(Scheduler& aScheduler, phy::Radio& aRadio, Rng aMacRng, Rng aNwkRng,
                    mac::ExtendedAddress aExtendedAddress, HostLinkSink& aSink,
                    const CoordinatorDeviceSecurity& aSecurity = CoordinatorDeviceSecurity{},
                    const CoordinatorBsnConfig* aBsn = nullptr)
      : mKeySource(aMacRng, aNwkRng),
        mSecurity(mAes, aSecurity.frameCounterStore),
        mMac(aScheduler, aRadio, aMacRng, aExtendedAddress, mAdapter),
        mNwkRng(aNwkRng),
        mNwk(aScheduler, mAdapter, mNwkRng),
        mAps(aScheduler, mNwk, mApp),
        mNlme(aScheduler, mAdapter, mNwk, mNwkRng, mApp),
        mApp(aScheduler, mNlme, mAps, mNwk, mAdapter, aSink) {
    mNwk.SetDataObserver(&mAps);
    mAdapter.Bind(mMac, mNlme, mNwk, &mApp);
    if (aSecurity.enabled) {
      uint8_t key[crypto::kAesKeySize] = {};
      if (aSecurity.hasNetworkKey) {
        for (size_t i = 0; i < sizeof(key); ++i) key[i] = aSecurity.networkKey[i];
      } else {
        mKeySource.GenerateNetworkKey(key);
      }
      mSecurity.SetKeySource(aSecurity.keySource != nullptr ? aSecurity.keySource : &mKeySource);
      mSecurityStatus = mSecurity.Init(key, aExtendedAddress);
      for (uint8_t& octet : key) octet = 0;
      mMac.SetFrameSecurity(&mSecurity.Hook());
      mSecurity.Hook().SetRejectionObserver(&mApp);
      mApp.SetSecurity(&mSecurity);
      // NWK -> security (routers' Update-Device) -> APS.
      mSecurity.Bind(mAps, mApp, mNwk, mNlme);
      mNwk.SetDataObserver(&mSecurity);
    }
    if (aBsn != nullptr) {
      mAdapter.SetBeaconOrders(aBsn->schedule.beaconOrder, aBsn->schedule.superframeOrder);
      mBsn.emplace(aScheduler, mMac, mApp, *aBsn);
      if (aSecurity.enabled) mBsn->SetSecurity(mAes, mSecurity.Security());
      mApp.SetBsnStreams(&*mBsn);
    }
  }
  CoordinatorDevice(const CoordinatorDevice&) = delete;
  CoordinatorDevice& operator=(const CoordinatorDevice&) = delete;

  Coordinator& App() { return mApp; }
  mac::Mac& Mac() { return mMac; }
  MacNwkAdapter& Adapter() { return mAdapter; }
  nwk::Nlme& Nlme() { return mNlme; }
  nwk::NwkDataService& Nwk() { return mNwk; }
  nwk::ApsDataService& Aps() { return mAps; }
  // Null in a nonbeacon network.
  CoordinatorBsnStreams* BsnStreams() { return mBsn ? &*mBsn : nullptr; }
  // Null when built with security disabled.
  CoordinatorSecurity* Security() { return mApp.Security(); }
  // kNone unless the security tables or frame counter could not be set up
  // (then secured frames are refused: nothing is sent in clear instead).
  Error SecurityStatus() const { return mSecurityStatus; }

 private:
  // Declaration order is construction order: each layer is built after
  // what it calls (the APS and the NLME only store a reference to the
  // application; the adapter is bound to everything in the body; the MAC
  // is given the security hook after it is built).
  crypto::SoftwareAesEngine mAes;
  SeededNetworkKeySource mKeySource;
  CoordinatorSecurity mSecurity;
  Error mSecurityStatus = Error::kNone;
  MacNwkAdapter mAdapter;
  mac::Mac mMac;
  Rng mNwkRng;
  nwk::NwkDataService mNwk;
  nwk::ApsDataService mAps;
  nwk::Nlme mNlme;
  Coordinator mApp;
  std::optional<CoordinatorBsnStreams> mBsn;
};

}  // namespace bsn::coordinator
