// The fault-suite harness: a coordinator and N MARG nodes at rest around
// the waist, in virtual time, with the coordinator's host link decoded
// in-process by host_sdk's HostLinkDecoder, as the body network composes
// them (sim/src/body_network.cpp), plus what a fault needs: a node or the
// coordinator switched off and on again (the device object destroyed and
// rebuilt, as a power cycle loses RAM) and every decoded sample kept for
// the checks. Optionally a router (sim::RouterDevice) that the last nodes
// join through.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/node_device.hpp"
#include "bsn/sim/router_device.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::faults {

// One decoded sample (or lost slot) as the host saw it.
struct HostSample {
  uint64_t index = 0;
  int64_t networkTimeUs = 0;
  int64_t hostTimeUs = 0;
  bool lost = false;
};

struct FaultNetworkConfig {
  uint64_t seed = 1;
  size_t nodes = 3;
  uint16_t rateHz = 50;
  uint8_t channel = 15;
  // Keep every host sample for the checks (Samples()); off for long runs,
  // which only need the counts.
  bool keepSamples = true;
  // Secure by default (install-code admission, ENC-MIC-32); false: frames
  // in clear, everyone admitted (to tell a security fault from a NWK one).
  bool secure = true;
  // With a router: the last routerChildren nodes join through it. The
  // router joins the coordinator first, then the other nodes; then the
  // coordinator stops permitting joins (NLME-PERMIT-JOINING 0, as a host
  // would) and these nodes, which would otherwise pick the coordinator
  // (lower depth), join the router. All stay within the coordinator's
  // range, so they can rejoin it when the router is lost.
  size_t routerChildren = 0;
};

class FaultNetwork {
 public:
  explicit FaultNetwork(const FaultNetworkConfig& aConfig);
  ~FaultNetwork();

  // Forms the network and joins every node (staggered); false if a node is
  // not joined within aTimeoutUs.
  bool Start(TimeUs aTimeoutUs = 3000000);

  VirtualScheduler& Scheduler() { return mScheduler; }
  phy::Medium& Medium() { return mMedium; }
  TimeUs Now() const { return mScheduler.Now(); }
  void RunFor(TimeUs aDuration) { mScheduler.RunFor(aDuration); }
  // Runs until aDone() holds or aTimeoutUs passes (checked every 10 ms);
  // returns the time it took, or -1 on timeout.
  template <typename Done>
  TimeUs RunUntil(Done aDone, TimeUs aTimeoutUs) {
    const TimeUs start = Now();
    while (!aDone()) {
      if (Now() - start >= aTimeoutUs) return -1;
      mScheduler.RunFor(10000);
    }
    return Now() - start;
  }

  size_t NodeCount() const { return mNodes.size(); }
  sim::NodeDevice* Node(size_t aIndex) { return mNodes[aIndex].get(); }  // null while off
  uint64_t NodeIeee(size_t aIndex) const;
  // Switches node aIndex off (its device destroyed) / on (rebuilt, joining;
  // only its flash, the frame counter, survives).
  void NodeOff(size_t aIndex);
  void NodeOn(size_t aIndex);
  // The same for the coordinator; switched on it forms the network again
  // with the key and frame counter kept in its flash, and the host
  // commissions every node (install code) again.
  void CoordinatorOff();
  void CoordinatorOn();
  coordinator::CoordinatorDevice* Coordinator() { return mCoordinator.get(); }
  phy::SimRadio* CoordinatorRadio() { return mCoordinatorRadio.get(); }  // null while off
  // The network key the coordinator was given (for never-on-air checks).
  const uint8_t* NetworkKey() const { return mNetworkKey; }
  // The router (null without one, or while off); off destroys it, on
  // rebuilds it (joining; its flash, the frame counter, survives).
  sim::RouterDevice* Router() { return mRouter.get(); }
  uint64_t RouterIeee() const;
  void RouterOff();
  void RouterOn();
  // Node aIndex is one of the router's children by configuration.
  bool IsRouterChild(size_t aIndex) const { return aIndex + mConfig.routerChildren >= mNodes.size(); }
  bool AllJoined() const;
  // Frames the coordinator's node table counts for node aIndex (0 while
  // the coordinator is off).
  uint32_t CoordinatorFramesFrom(size_t aIndex);
  // "node 1: joined 0x0001, node 2: off, node 3: not joined (4 failed attempts)", for failure messages.
  std::string JoinReport() const;

  host::HostLinkDecoder& Decoder() { return *mDecoder; }
  // Host samples of a node (by IEEE address: short addresses can change on
  // a rejoin), in arrival order.
  const std::vector<HostSample>& Samples(size_t aIndex) const { return mSamples[aIndex]; }
  // Host samples of nodes the decoder could not map to a configured node.
  uint64_t UnattributedSamples() const { return mUnattributed; }
  // Host samples and lost slots per node, kept or not.
  uint64_t ReceivedCount(size_t aIndex) const { return mReceived[aIndex]; }
  uint64_t LostCount(size_t aIndex) const { return mLost[aIndex]; }

 private:
  struct ByteSink final : coordinator::HostLinkSink {
    std::vector<uint8_t> pending;
    size_t Write(ByteView aBytes) override;
  };
  struct AtRest final : node::TruthProvider {
    node::TruthState GetTruth(TimeUs) const override { return {}; }
  };

  bool JoinNodes(size_t aFirst, size_t aEnd, TimeUs aTimeoutUs);
  void HandleTick();
  void HandleEvent(const host::Event& aEvent);
  int NodeIndexOf(uint16_t aShortAddress, uint64_t aIeee) const;

  FaultNetworkConfig mConfig;
  VirtualScheduler mScheduler;
  phy::Medium mMedium;
  std::unique_ptr<phy::SimRadio> mCoordinatorRadio;  // rebuilt with the device: a restart is a power cycle
  ByteSink mSink;
  std::unique_ptr<coordinator::CoordinatorDevice> mCoordinator;
  nwk::NetworkParameters mSavedNetwork;  // the coordinator's NV: the network it formed
  sim::SimFlash mFlash;  // the coordinator's flash: its outgoing frame counter survives a power cycle
  uint8_t mNetworkKey[crypto::kAesKeySize] = {};
  AtRest mTruth;
  std::vector<phy::Position> mPositions;
  std::unique_ptr<sim::RouterDevice> mRouter;
  sim::SimFlash mRouterFlash;
  uint32_t mRouterBoots = 0;
  std::vector<std::unique_ptr<sim::NodeDevice>> mNodes;
  std::vector<uint32_t> mNodeBoots;
  std::vector<sim::SimFlash> mNodeFlash;     // each node's outgoing frame counter, kept across its reboots
  std::vector<uint16_t> mLastShort;  // the node's short address when last seen joined
  std::unique_ptr<host::HostLinkDecoder> mDecoder;
  std::vector<std::vector<HostSample>> mSamples;
  std::vector<uint64_t> mReceived;
  std::vector<uint64_t> mLost;
  uint64_t mUnattributed = 0;
  Timer mTick;
};

}  // namespace bsn::faults
