// One simulated ZigBee router of the body network (no sensors): SimRadio,
// MAC, MAC/NWK adapter, NWK (role router: tree relaying, children admitted
// with Cskip addresses, receiver always on), APS and NLME. Secure by
// default like the nodes (docs/security.md): it joins with its install
// code, is given the network key by the coordinator, then secures its own
// and every relayed frame with it at the MAC. Children that join through it
// are admitted by the coordinator (trust centre): the router reports them
// (APS Update-Device) and relays the network key the coordinator tunnels to
// it, APS-secured under the child's own key (coordinator::RouterSecurity).
// Until it holds the network key it admits nobody.
#pragma once

#include <cstdint>

#include "bsn/coordinator/joiner_security.hpp"
#include "bsn/coordinator/mac_nwk_adapter.hpp"
#include "bsn/coordinator/router_security.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/join_retry.hpp"
#include "bsn/sim/node_device.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {

struct RouterDeviceConfig {
  uint64_t ieeeAddress = 0;
  uint32_t streamId = 0;  // base of the router's random streams (MAC, NWK, join retries)
  uint32_t channelMask = 0;
  phy::SimRadioConfig radio;
  // kInstallCode (default) or kNone (against a coordinator in clear).
  NodeSecurityMode security = NodeSecurityMode::kInstallCode;
  bool hasInstallCode = false;  // false: MakeSimulatedInstallCode(ieeeAddress)
  uint8_t installCode[coordinator::kInstallCodeLength] = {};
  // The router's flash for its outgoing frame counter (see NodeDeviceConfig).
  mac::NonVolatileStore* frameCounterStore = nullptr;
};

struct RouterDeviceCounters {
  uint32_t apsFramesForUs = 0;  // APS data addressed to the router itself (it runs no application: dropped)
  uint32_t childrenJoined = 0;
  uint32_t childrenLeft = 0;
};

class RouterDevice final : public nwk::NlmeObserver,
                           public nwk::ApsObserver,
                           public coordinator::JoinerObserver,
                           public coordinator::AdapterPolicy,
                           public Joinable {
 public:
  RouterDevice(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition,
               const RouterDeviceConfig& aConfig)
      : mConfig(aConfig),
        mRadio(aMedium, aPosition, aConfig.radio),
        mJoiner(aScheduler, mAes, aConfig.frameCounterStore),
        mMac(aScheduler, mRadio, aScheduler.CreateRng(aConfig.streamId), aConfig.ieeeAddress, mAdapter),
        mNwkRng(aScheduler.CreateRng(aConfig.streamId + 1)),
        mNwk(aScheduler, mAdapter, mNwkRng),
        mAps(aScheduler, mNwk, *this),
        mNlme(aScheduler, mAdapter, mNwk, mNwkRng, *this),
        mChildren(mJoiner, mNwk, mNlme),
        mRetry(aScheduler, aScheduler.CreateRng(aConfig.streamId + 3), *this) {
    mNwk.SetDataObserver(&mAps);
    mAdapter.Bind(mMac, mNlme, mNwk, this);
    // As persistent a CSMA-CA as the nodes (NodeDevice): a relayed batch is
    // sent once by its node, so the router must not give it up easily.
    (void)mMac.MlmeSet(mac::PibAttribute::kMaxCsmaBackoffs, 5);
    (void)mMac.MlmeSet(mac::PibAttribute::kMaxBe, 5);
    if (!aConfig.hasInstallCode) MakeSimulatedInstallCode(aConfig.ieeeAddress, mConfig.installCode);
    if (aConfig.security == NodeSecurityMode::kInstallCode) {
      mSecurityStatus = mJoiner.InitWithInstallCode(aConfig.ieeeAddress, InstallCode());
      if (mSecurityStatus == Error::kNone) mSecurityStatus = mChildren.Init();
      mMac.SetFrameSecurity(&mJoiner.Hook());
      // NWK -> children's admission (Tunnel, Remove-Device) -> own keys -> APS.
      mJoiner.Bind(mAps, this);
      mChildren.Bind(mJoiner);
      mNwk.SetDataObserver(&mChildren);
    }
  }
  RouterDevice(const RouterDevice&) = delete;
  RouterDevice& operator=(const RouterDevice&) = delete;

  Error SecurityStatus() const { return mSecurityStatus; }
  ByteView InstallCode() const { return ByteView(mConfig.installCode, sizeof(mConfig.installCode)); }

  // Joins as a router; a failed attempt is retried after 0.2-0.6 s (JoinRetry).
  Error Join() override {
    mRetry.Want();
    nwk::NlmeConfig config;
    config.role = nwk::DeviceType::kRouter;
    config.channelMask = mConfig.channelMask;
    config.rxOnWhenIdle = true;
    return mNlme.Join(config);
  }

  // Joined and (with security) holding the network key: relaying and admitting.
  bool IsReady() const { return mJoined && (mConfig.security == NodeSecurityMode::kNone || mHasKey); }
  bool IsJoined() const override { return mJoined; }
  uint16_t ShortAddress() const { return mNlme.ShortAddress(); }
  mac::Mac& Mac() { return mMac; }
  phy::SimRadio& Radio() { return mRadio; }
  const nwk::Nlme& Nlme() const { return mNlme; }
  const nwk::NwkDataService& Nwk() const { return mNwk; }
  coordinator::JoinerSecurity& Security() { return mJoiner; }
  const coordinator::RouterSecurity& ChildAdmission() const { return mChildren; }
  const RouterDeviceCounters& Counters() const { return mCounters; }
  uint32_t JoinFailures() const { return mRetry.FailedJoins(); }

  // nwk::NlmeObserver.
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error aStatus, uint16_t, bool) override {
    if (aStatus != Error::kNone) {
      mRetry.HandleJoinFailed();
      return;
    }
    mJoined = true;
    if (mConfig.security != NodeSecurityMode::kNone) {
      mJoiner.HandleJoined(mMac, mNlme.ParentAddress());
      mHasKey = mJoiner.HasNetworkKey();
    }
  }
  void HandleLeft(bool aRejoin) override {
    mJoined = false;
    if (aRejoin) mRetry.HandleLeftToRejoin();
  }
  void HandleChildJoined(uint16_t, uint64_t) override { ++mCounters.childrenJoined; }
  void HandleChildLeft(uint16_t aShortAddress) override {
    ++mCounters.childrenLeft;
    if (mConfig.security != NodeSecurityMode::kNone) mChildren.HandleChildLeft(aShortAddress);
  }
  // nwk::ApsObserver: the router runs no application.
  void HandleApsDataConfirm(uint8_t, Error) override {}
  void HandleApsDataIndication(const nwk::ApsDataIndication&) override { ++mCounters.apsFramesForUs; }
  // coordinator::JoinerObserver.
  void HandleNetworkKeyInstalled() override { mHasKey = true; }
  // coordinator::AdapterPolicy: children only once we can secure their
  // traffic; the coordinator decides who is admitted (Update-Device).
  bool AllowAssociation(uint64_t aDevice, uint8_t) override {
    if (!IsReady()) return false;
    return mConfig.security == NodeSecurityMode::kNone || mChildren.PrepareChild(aDevice) == Error::kNone;
  }
  // Frames for a sleepy child wait for its poll (indirect); anyone else is sent to directly.
  bool IsRxOffWhenIdle(uint16_t aShortAddress) override {
    const nwk::Neighbor* child = mNlme.Neighbors().FindByShort(aShortAddress);
    return child != nullptr && child->relationship == nwk::Relationship::kChild && !child->rxOnWhenIdle;
  }
  void HandleAssociationResponseSent(uint64_t aDevice, bool aDelivered) override {
    if (mConfig.security != NodeSecurityMode::kNone) mChildren.HandleAssociationResponseSent(aDevice, aDelivered);
  }

 private:
  // Declaration order is construction order (each layer after what it calls).
  RouterDeviceConfig mConfig;
  phy::SimRadio mRadio;
  crypto::SoftwareAesEngine mAes;
  coordinator::JoinerSecurity mJoiner;
  coordinator::MacNwkAdapter mAdapter;
  mac::Mac mMac;
  Rng mNwkRng;
  nwk::NwkDataService mNwk;
  nwk::ApsDataService mAps;
  nwk::Nlme mNlme;
  coordinator::RouterSecurity mChildren;
  JoinRetry mRetry;
  RouterDeviceCounters mCounters;
  Error mSecurityStatus = Error::kNone;
  bool mJoined = false;
  bool mHasKey = false;
};

}  // namespace bsn::sim
