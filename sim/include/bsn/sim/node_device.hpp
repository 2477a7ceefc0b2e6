// One simulated MARG sensor node as the firmware assembles it: SimRadio,
// MAC, MAC/NWK adapter, NWK, APS, NLME, ApsUplink, MacPollHook,
// MacLinkStatus, the simulated sensors over a TruthProvider and NodeApp.
// The application starts when the node joins (and, with security, holds
// the network key) and stops when it leaves. Security (docs/security.md):
// by default the node holds an install code, joins under the link key
// derived from it and is given the network key by the coordinator it was
// commissioned with (Coordinator::CommissionNode(ieee, InstallCode())).
// BSN schedule (bsnSlots, docs/streaming.md "Wiring into the body
// network"): the node tracks the coordinator's beacons from its
// association on, its application samples on the beacon-disciplined
// network clock (sample k when network time reaches first + k * period,
// whatever its crystal's error), and once admitted its orientation samples
// go in its BSN slots.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "bsn/coordinator/joiner_security.hpp"
#include "bsn/coordinator/mac_nwk_adapter.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/node/app/aps_uplink.hpp"
#include "bsn/node/app/local_network_clock.hpp"
#include "bsn/node/app/mac_link_status.hpp"
#include "bsn/node/app/mac_poll_hook.hpp"
#include "bsn/node/app/node_app.hpp"
#include "bsn/node/app/simulated_sensor_source.hpp"
#include "bsn/node/app/slot_stream_client.hpp"
#include "bsn/node/app/slot_stream_link.hpp"
#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/crystal_clock.hpp"
#include "bsn/sim/join_retry.hpp"
#include "bsn/sim/sample_instants.hpp"
#include "bsn/sim/sim_board.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {

// A simulated node's flash for its frame counter: give the same one to the
// NodeDevice that replaces a rebooted node (NodeDeviceConfig::
// frameCounterStore), so the new one resumes above every counter sent.
class SimFlash final : public mac::NonVolatileStore {
 public:
  Error Read(uint16_t aKey, MutableByteView aOut, size_t& aLength) override {
    const auto it = mRecords.find(aKey);
    if (it == mRecords.end()) return Error::kNotFound;
    if (it->second.size() > aOut.size) return Error::kNoBufs;
    for (size_t i = 0; i < it->second.size(); ++i) aOut.data[i] = it->second[i];
    aLength = it->second.size();
    return Error::kNone;
  }
  Error Write(uint16_t aKey, ByteView aData) override {
    mRecords[aKey].assign(aData.data, aData.data + aData.size);
    ++writes;
    return Error::kNone;
  }
  uint32_t writes = 0;

 private:
  std::map<uint16_t, std::vector<uint8_t>> mRecords;
};

enum class NodeSecurityMode : uint8_t {
  kNone,         // Frames in clear (only a coordinator built without security admits it).
  kInstallCode,  // Admission by install code, network key delivered under the link key.
  kNetworkKey,   // The network key commissioned into the node (allow-list admission).
};

// A simulated node's install code: 16 octets drawn from its EUI-64 on a
// stream of their own, then the CRC (a real node has it printed on it).
inline void MakeSimulatedInstallCode(uint64_t aIeee, uint8_t aCode[coordinator::kInstallCodeLength]) {
  Rng rng(aIeee ^ 0x5eedc0de1c0de5ULL, 0x696e7374616c6cULL);  // "install"
  for (size_t i = 0; i < coordinator::kInstallCodeKeyLength; ++i) aCode[i] = static_cast<uint8_t>(rng.NextUint32());
  const uint16_t crc = coordinator::CalculateInstallCodeCrc(ByteView(aCode, coordinator::kInstallCodeKeyLength));
  aCode[coordinator::kInstallCodeKeyLength] = static_cast<uint8_t>(crc);
  aCode[coordinator::kInstallCodeKeyLength + 1] = static_cast<uint8_t>(crc >> 8);
}

struct NodeDeviceConfig {
  uint64_t ieeeAddress = 0;
  uint32_t streamId = 0;  // base of the node's random streams (MAC, NWK, sensors)
  uint32_t channelMask = 0;
  bool rxOnWhenIdle = true;
  node::NodeAppSettings app;
  phy::SimRadioConfig radio;
  NodeSecurityMode security = NodeSecurityMode::kInstallCode;
  // kInstallCode: the code (hasInstallCode false: MakeSimulatedInstallCode).
  bool hasInstallCode = false;
  uint8_t installCode[coordinator::kInstallCodeLength] = {};
  // kNetworkKey: the commissioned network key.
  uint8_t networkKey[crypto::kAesKeySize] = {};
  // Where the outgoing frame counter persists (the node's flash). A node
  // that reboots (a new NodeDevice) must get the same store, or it restarts
  // below counters the coordinator has seen and is refused as a replay
  // (COUNTER_ERROR) until it passes them. nullptr: in memory.
  mac::NonVolatileStore* frameCounterStore = nullptr;
  // --- crystal (scen, issue 8) ---
  // The node's clock error: the application's time (sample timer, sample
  // stamps, status and poll timers) runs at (1 + crystalPpm 1e-6) of true
  // time from power-on (crystal_clock.hpp). The radio, MAC and NWK keep
  // true time. 0: the application runs on the true scheduler itself.
  double crystalPpm = 0.0;
  // --- BSN schedule (issue 9) ---
  bool bsnSlots = false;
  // The batch size model the node states when it asks for its stream:
  // header + first sample + (n - 1) * sample octets for n samples (the
  // typical slot form, docs/streaming.md "Airtime per sample").
  uint8_t bsnHeaderOctets = 6;
  uint8_t bsnFirstSampleOctets = 6;
  uint8_t bsnSampleOctets = 4;
};

// The node's local clock as the MAC-side schedule link reads it: the
// application's crystal time at a scheduler time.
class CrystalTimeSource final : public mac::NetworkTimeSource {
 public:
  explicit CrystalTimeSource(const CrystalClock& aClock) : mClock(aClock) {}
  TimeUs LocalTimeAt(TimeUs aSchedulerTime) const override { return mClock.ToLocal(aSchedulerTime); }

 private:
  const CrystalClock& mClock;
};

class NodeDevice final : public nwk::NlmeObserver, public coordinator::JoinerObserver, public Joinable {
 public:
  NodeDevice(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition,
             const node::TruthProvider& aTruth, const NodeDeviceConfig& aConfig)
      : mConfig(aConfig),
        mRadio(aMedium, aPosition, aConfig.radio),
        mJoiner(aScheduler, mAes, aConfig.frameCounterStore),
        mMac(aScheduler, mRadio, aScheduler.CreateRng(aConfig.streamId), aConfig.ieeeAddress, mAdapter),
        mNwkRng(aScheduler.CreateRng(aConfig.streamId + 1)),
        mNwk(aScheduler, mAdapter, mNwkRng),
        mAps(aScheduler, mNwk, mUplink),
        mNlme(aScheduler, mAdapter, mNwk, mNwkRng, *this),
        mLocalClock(aScheduler, aConfig.crystalPpm),
        mLocalTruth(aTruth, mLocalClock),
        mSensors(mLocalTruth, aConfig.streamId + 2),
        mLocalTime(mLocalClock),
        mSlotLink(aScheduler, mRadio, mLocalTime),
        mSampleInstants(aScheduler, mSlotLink.Source()),
        mPoll(mMac),
        mLink(mMac.Counters()),
        mApp(aConfig.crystalPpm != 0.0 ? static_cast<Scheduler&>(mLocalClock) : aScheduler, mSensors, mUplink,
             aConfig.bsnSlots ? static_cast<const node::NetworkClock&>(mSlotLink) : mClock, mBoard, &mLink, &mPoll),
        mStreamClient(aScheduler, mUplink, mSlotLink, mApp),
        mRetry(aScheduler, aScheduler.CreateRng(aConfig.streamId + 3), *this),
        mKeySwitchTimer(aScheduler, &Timer::Member<NodeDevice, &NodeDevice::HandleKeySwitchTimer>, this) {
    mNwk.SetDataObserver(&mAps);
    mAdapter.Bind(mMac, mNlme, mNwk, nullptr);
    mUplink.Attach(mAps);
    mUplink.SetApplication(mApp);
    mPoll.SetRxOnWhenIdle(aConfig.rxOnWhenIdle);
    node::NodeAppSettings settings = aConfig.app;
    settings.rxOffWhenIdle = !aConfig.rxOnWhenIdle;
    settings.ieeeAddress = aConfig.ieeeAddress;
    mSettingsStatus = mApp.SetSettings(settings);
    // CSMA-CA at the most persistent values 802.15.4-2006 allows
    // (macMaxCSMABackoffs 0-5, macMaxBE 3-8, Table 86): a sample batch is
    // sent once, so giving up on a busy channel (another network, a flood
    // of frames from a rogue) loses it.
    (void)mMac.MlmeSet(mac::PibAttribute::kMaxCsmaBackoffs, 5);
    (void)mMac.MlmeSet(mac::PibAttribute::kMaxBe, 5);
    if (aConfig.bsnSlots) {
      // macMaxFrameTotalWaitTime (7.4.2) counts CAP symbols in a
      // beacon-enabled PAN; this Mac counts plain time, from the CSMA
      // parameters. With macMaxBE 8 it is 83.6 ms, more than one beacon
      // interval (61.44 ms at BO 2): an association response that must
      // wait for the next CAP still arrives in time (with 5 it is 34 ms
      // and every association ended NO_DATA).
      (void)mMac.MlmeSet(mac::PibAttribute::kMaxBe, 8);
      mAdapter.SetTrackBeacons(true);
      mMac.SetScheduleClient(&mSlotLink);
      mApp.SetOrientationSink(&mSampleInstants);
      mUplink.SetStreamResponseObserver(&mStreamClient);
      if (aConfig.security != NodeSecurityMode::kNone) {
        mSlotLink.SetMacSecurity(mAes, mJoiner.Security(), aConfig.ieeeAddress);
      }
      mStreamClient.SetModel(node::SlotStreamModel{aConfig.bsnHeaderOctets, aConfig.bsnFirstSampleOctets,
                                                   aConfig.bsnSampleOctets});
    }
    if (!aConfig.hasInstallCode) MakeSimulatedInstallCode(aConfig.ieeeAddress, mConfig.installCode);
    if (aConfig.security != NodeSecurityMode::kNone) {
      mSecurityStatus = aConfig.security == NodeSecurityMode::kInstallCode
                            ? mJoiner.InitWithInstallCode(aConfig.ieeeAddress, InstallCode())
                            : mJoiner.InitWithNetworkKey(aConfig.ieeeAddress, aConfig.networkKey);
      mMac.SetFrameSecurity(&mJoiner.Hook());
      mJoiner.Bind(mAps, this);
      mNwk.SetDataObserver(&mJoiner);
    }
  }
  NodeDevice(const NodeDevice&) = delete;
  NodeDevice& operator=(const NodeDevice&) = delete;

  // The result of applying the configured NodeAppSettings (kNone if valid).
  Error SettingsStatus() const { return mSettingsStatus; }
  // kNone unless the install code or the key tables were refused.
  Error SecurityStatus() const { return mSecurityStatus; }
  // What a commissioner gives the coordinator (18 octets, CRC included).
  ByteView InstallCode() const { return ByteView(mConfig.installCode, sizeof(mConfig.installCode)); }
  coordinator::JoinerSecurity& Security() { return mJoiner; }

  // Joins; a failed attempt (e.g. association frames of several nodes
  // colliding) is retried after a random 0.2-0.6 s until joined (JoinRetry).
  Error Join() override {
    mRetry.Want();
    nwk::NlmeConfig config;
    config.role = nwk::DeviceType::kEndDevice;
    config.channelMask = mConfig.channelMask;
    config.rxOnWhenIdle = mConfig.rxOnWhenIdle;
    return mNlme.Join(config);
  }

  bool IsJoined() const override { return mJoined; }
  uint16_t ShortAddress() const { return mShortAddress; }
  phy::SimRadio& Radio() { return mRadio; }
  mac::Mac& Mac() { return mMac; }
  node::NodeApp& App() { return mApp; }
  const nwk::Nlme& Nlme() const { return mNlme; }
  const nwk::NwkDataService& Nwk() const { return mNwk; }
  // The application's clock (crystal_clock.hpp).
  const CrystalClock& LocalClock() const { return mLocalClock; }

  // --- BSN schedule ---
  const node::SlotStreamLink& SlotLink() const { return mSlotLink; }
  // When each slot-stream sample was truly taken (the simulator's truth).
  const SampleInstants& SlotSampleInstants() const { return mSampleInstants; }
  // The stream request and the coordinator's answer (Status(): admitted,
  // a refusal, or none yet).
  const node::SlotStreamClient& StreamClient() const { return mStreamClient; }

  // nwk::NlmeObserver: the application runs while joined.
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error aStatus, uint16_t aShortAddress, bool) override {
    if (aStatus != Error::kNone) {
      mRetry.HandleJoinFailed();
      return;
    }
    mJoined = true;
    mShortAddress = aShortAddress;
    mPoll.SetParent(mNlme.ParentAddress());
    mLink.SetParent(mNlme.ParentAddress());
    if (mConfig.security == NodeSecurityMode::kNone) {
      StartApp();
      return;
    }
    mJoiner.HandleJoined(mMac, mNlme.ParentAddress());
    if (mJoiner.HasNetworkKey()) StartApp();  // Otherwise when the key arrives.
  }
  // coordinator::JoinerObserver.
  void HandleNetworkKeyInstalled() override {
    if (mJoined) StartApp();
  }
  // A sleepy node may miss the Switch-Key broadcast, and so may a node of
  // a beacon-enabled PAN (a broadcast in a 15 ms CAP, not acknowledged):
  // it switches by itself.
  void HandleNextKeyHeld() override {
    if (!mConfig.rxOnWhenIdle || mConfig.bsnSlots) mKeySwitchTimer.StartIn(coordinator::kNextKeySelfSwitchDelayUs);
  }
  // Joined without the network key for the key wait (its Update-Device or key lost): leave, join again.
  void HandleKeyWaitExpired() override { mJoinAgain = mJoined && mNlme.Leave(false) == Error::kNone; }
  void HandleLeft(bool aRejoin) override {
    mJoined = false;
    mJoiner.HandleLeft();
    mApp.Stop();
    mStreamClient.Stop();
    // Told to leave and rejoin (e.g. by a coordinator that restarted): join again.
    if (aRejoin || mJoinAgain) mRetry.HandleLeftToRejoin();
    mJoinAgain = false;
  }
  void HandleChildJoined(uint16_t, uint64_t) override {}
  void HandleChildLeft(uint16_t) override {}

  uint32_t JoinFailures() const { return mRetry.FailedJoins(); }

 private:
  void HandleKeySwitchTimer() { (void)mJoiner.SwitchToNextKey(); }
  // The application runs; in a BSN network the node asks for its stream
  // (again after a rejoin: the coordinator released the old one).
  void StartApp() {
    mApp.Start();
    if (mConfig.bsnSlots) mStreamClient.Start(mMac.Pib().panId, mShortAddress);
  }

  // Declaration order is construction order (each layer after what it calls).
  NodeDeviceConfig mConfig;
  phy::SimRadio mRadio;
  crypto::SoftwareAesEngine mAes;
  coordinator::JoinerSecurity mJoiner;
  coordinator::MacNwkAdapter mAdapter;
  mac::Mac mMac;
  Rng mNwkRng;
  nwk::NwkDataService mNwk;
  node::ApsUplink mUplink;
  nwk::ApsDataService mAps;
  nwk::Nlme mNlme;
  CrystalClock mLocalClock;
  LocalTimeTruth mLocalTruth;
  node::SimulatedSensorSource mSensors;
  CrystalTimeSource mLocalTime;
  node::SlotStreamLink mSlotLink;  // BSN schedule: attached to the Mac only with bsnSlots
  SampleInstants mSampleInstants;  // BSN schedule: the app's samples on their way to mSlotLink
  node::LocalNetworkClock mClock;
  SimBoard mBoard;
  node::MacPollHook mPoll;
  node::MacLinkStatus mLink;
  node::NodeApp mApp;
  node::SlotStreamClient mStreamClient;
  JoinRetry mRetry;
  Timer mKeySwitchTimer;  // Sleepy node: the held next key becomes current (HandleNextKeyHeld).
  Error mSettingsStatus = Error::kNone;
  Error mSecurityStatus = Error::kNone;
  bool mJoined = false;
  bool mJoinAgain = false;  // Leaving after a key wait expired.
  uint16_t mShortAddress = 0xffff;
};

}  // namespace bsn::sim
