// A secured body network in virtual time for the attack scenarios: the
// shipped compositions (CoordinatorDevice, sim::NodeDevice with install
// codes commissioned at the coordinator), the coordinator's host link
// decoded by host_sdk, and a rogue radio that records everything on air
// and transmits whatever the test gives it.
#pragma once

#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/node_device.hpp"
#include "bsn/stack/crc16.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::security_test {

constexpr uint8_t kChannel = 15;
constexpr uint64_t kCoordinatorIeee = 0x00124b0000c0ffeeULL;
constexpr uint64_t kNodeIeeeBase = 0x00124b0000a10000ULL;
constexpr TimeUs kSecond = 1000000;

struct StillTruth final : node::TruthProvider {
  node::TruthState GetTruth(TimeUs) const override { return node::TruthState{}; }
};

struct CaptureSink final : coordinator::HostLinkSink {
  size_t Write(ByteView aBytes) override {
    bytes.insert(bytes.end(), aBytes.data, aBytes.data + aBytes.size);
    return aBytes.size;
  }
  std::vector<uint8_t> bytes;
};

// An attacker with a recorder and a transmitter, 1 m from the coordinator.
struct Rogue final : phy::RadioObserver {
  explicit Rogue(phy::Medium& aMedium) : radio(aMedium, phy::Position{1.0, 0.0, 0.0}) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
  }
  // False when the radio was busy (the test keeps its own pace).
  bool Send(const std::vector<uint8_t>& aPsdu) {
    if (radio.Transmit(aPsdu.data(), static_cast<uint8_t>(aPsdu.size())) != Error::kNone) return false;
    ++sent;
    return true;
  }
  void HandleTxDone(Error, TimeUs) override { IgnoreError(radio.Receive()); }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    heard.emplace_back(aFrame.psdu, aFrame.psdu + aFrame.length);
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}

  phy::SimRadio radio;
  std::vector<std::vector<uint8_t>> heard;  // Every frame on air, FCS included.
  uint32_t sent = 0;
};

inline void Refcs(std::vector<uint8_t>& aPsdu) {
  const uint16_t fcs = Crc16Itu(aPsdu.data(), aPsdu.size() - 2);
  aPsdu[aPsdu.size() - 2] = static_cast<uint8_t>(fcs);
  aPsdu[aPsdu.size() - 1] = static_cast<uint8_t>(fcs >> 8);
}

class SecureNetwork {
 public:
  explicit SecureNetwork(size_t aNodes, uint64_t aSeed = 7)
      : mScheduler(aSeed),
        mMedium(mScheduler, aSeed),
        mCoordinatorRadio(mMedium, phy::Position{0, 0, 0}),
        mCoordinator(mScheduler, mCoordinatorRadio, mScheduler.CreateRng(1), mScheduler.CreateRng(2), kCoordinatorIeee,
                     mSink),
        mRogue(mMedium) {
    for (size_t i = 0; i < aNodes; ++i) {
      sim::NodeDeviceConfig config;
      config.ieeeAddress = kNodeIeeeBase + i + 1;
      config.streamId = static_cast<uint32_t>(100 + 10 * i);
      config.channelMask = 1u << kChannel;
      config.app.rateHz = 50;
      config.app.label = "node";
      const double angle = 0.9 * static_cast<double>(i);
      mFlash.push_back(std::make_unique<sim::SimFlash>());
      config.frameCounterStore = mFlash.back().get();
      mIeee.push_back(config.ieeeAddress);
      mConfigs.push_back(config);
      mPositions.push_back(phy::Position{0.8 * std::cos(angle), 0.8 * std::sin(angle), 0.3});
      mNodes.push_back(std::make_unique<sim::NodeDevice>(mScheduler, mMedium, mPositions.back(), mTruth, config));
      EXPECT_EQ(mNodes.back()->SecurityStatus(), Error::kNone);
    }
  }

  // Commissions every node (unless told otherwise), forms, joins, runs to aUntil.
  void Start(TimeUs aUntil = 3 * kSecond, bool aCommission = true) {
    EXPECT_EQ(mCoordinator.SecurityStatus(), Error::kNone);
    if (aCommission) {
      for (size_t i = 0; i < mNodes.size(); ++i) {
        EXPECT_EQ(mCoordinator.App().CommissionNode(mIeee[i], mNodes[i]->InstallCode()), Error::kNone);
      }
    }
    coordinator::CoordinatorConfig config;
    config.nlme.channelMask = 1u << kChannel;
    ASSERT_EQ(mCoordinator.App().Start(config), Error::kNone);
    mScheduler.RunFor(kSecond / 2);
    for (auto& node : mNodes) {
      IgnoreError(node->Join());
      mScheduler.RunFor(29000);
    }
    mScheduler.RunUntil(aUntil);
  }

  // Power-cycles node aIndex: a new NodeDevice with the same install code
  // and, if aKeepFlash, the same frame counter store; it joins again.
  void RebootNode(size_t aIndex, bool aKeepFlash) {
    mNodes[aIndex].reset();
    sim::NodeDeviceConfig config = mConfigs[aIndex];
    if (!aKeepFlash) config.frameCounterStore = nullptr;
    mNodes[aIndex] = std::make_unique<sim::NodeDevice>(mScheduler, mMedium, mPositions[aIndex], mTruth, config);
    IgnoreError(mNodes[aIndex]->Join());
  }

  // Host side: orientation samples per short address, and every NodeFrame
  // payload byte stream (to search for injected content).
  struct HostView {
    std::map<uint16_t, uint64_t> samples;
    std::map<uint16_t, std::vector<uint64_t>> indices;  // Node sample index of each.
    std::vector<host::CoordinatorStatusUpdate> statuses;
  };
  // aFrom: decode only the host-link bytes from that offset on (after a
  // node's reboot, whose sample indices restart at 0).
  HostView DecodeHost(size_t aFrom = 0) const {
    HostView view;
    host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
      if (const auto* sample = std::get_if<host::OrientationSample>(&aEvent)) {
        if ((sample->header.flags & host::kSampleLost) == 0) {
          ++view.samples[sample->header.shortAddress];
          view.indices[sample->header.shortAddress].push_back(sample->header.sampleIndex);
        }
      } else if (const auto* status = std::get_if<host::CoordinatorStatusUpdate>(&aEvent)) {
        view.statuses.push_back(*status);
      }
    });
    decoder.Feed(0, ByteView(mSink.bytes.data() + aFrom, mSink.bytes.size() - aFrom));
    return view;
  }

  // Delivery over a window: Mark() notes the samples each node has taken;
  // Settle() lets the batches in flight arrive; then DeliveryPercent(i) is
  // the share of node i's samples taken between the previous two marks
  // (the first mark is the start) that the host decoded.
  void Mark() {
    mFrom = mTo;
    mTo.clear();
    for (auto& node : mNodes) mTo.push_back(node->App().GetCounters().samplesTaken);
    if (mFrom.empty()) mFrom.assign(mNodes.size(), 0);
  }
  void Settle() { mScheduler.RunFor(kSecond / 2); }
  double DeliveryPercent(const HostView& aView, size_t aIndex) const {
    const uint64_t from = mFrom.at(aIndex), to = mTo.at(aIndex);
    const auto it = aView.indices.find(mNodes[aIndex]->ShortAddress());
    uint64_t got = 0;
    if (it != aView.indices.end()) {
      // The host's index counts from the node's first sample (index 0).
      for (uint64_t index : it->second) got += index >= from && index < to;
    }
    return to == from ? 0.0 : 100.0 * static_cast<double>(got) / static_cast<double>(to - from);
  }

  static bool Contains(const std::vector<uint8_t>& aHaystack, const uint8_t* aNeedle, size_t aLength) {
    if (aHaystack.size() < aLength) return false;
    for (size_t i = 0; i + aLength <= aHaystack.size(); ++i) {
      if (std::memcmp(aHaystack.data() + i, aNeedle, aLength) == 0) return true;
    }
    return false;
  }

  mac::MacSecurity& CoordinatorSecurity() { return mCoordinator.Security()->Security(); }
  const mac::SecurityCounters& CoordinatorSecurityCounters() { return CoordinatorSecurity().Counters(); }
  // The network key as the coordinator's key table holds it.
  const uint8_t* NetworkKey() {
    return CoordinatorSecurity()
        .Tables()
        .LookupKey(mac::MakeIndexLookup(mac::KeyIdMode::kIndex, mac::kNetworkKeySource, mac::kNetworkKeyIndex))
        ->key;
  }

  VirtualScheduler mScheduler;
  phy::Medium mMedium;
  StillTruth mTruth;
  CaptureSink mSink;
  phy::SimRadio mCoordinatorRadio;
  coordinator::CoordinatorDevice mCoordinator;
  std::vector<std::unique_ptr<sim::NodeDevice>> mNodes;
  std::vector<uint64_t> mIeee;
  std::vector<std::unique_ptr<sim::SimFlash>> mFlash;
  std::vector<sim::NodeDeviceConfig> mConfigs;
  std::vector<phy::Position> mPositions;
  Rogue mRogue;
  std::vector<uint64_t> mFrom, mTo;
};

}  // namespace bsn::security_test
