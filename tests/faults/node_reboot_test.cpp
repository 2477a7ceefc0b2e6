// Fault: a node reboots mid-stream (power cycle: the device and its RAM are
// gone for 300 ms; only its flash, the persisted frame counter, survives).
// It must be joined again within 2 s of switching on, the other nodes must
// not notice, and the host must mark exactly the missing samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <set>

#include "fault_network.hpp"

namespace bsn::faults {
namespace {

constexpr TimeUs kOffUs = 300000;

struct Rebooted {
  TimeUs rejoinUs = -1;
  TimeUs offAt = 0;
  TimeUs onAt = 0;
  uint64_t othersDuring = 0;  // samples of the other nodes while it was off and rejoining
};

Rebooted RebootNode2(FaultNetwork& aNetwork) {
  Rebooted out;
  aNetwork.RunFor(2000000);
  const uint64_t others = aNetwork.ReceivedCount(0) + aNetwork.ReceivedCount(2);
  out.offAt = aNetwork.Now();
  aNetwork.NodeOff(1);
  aNetwork.RunFor(kOffUs);
  out.onAt = aNetwork.Now();
  aNetwork.NodeOn(1);
  out.rejoinUs = aNetwork.RunUntil([&] { return aNetwork.Node(1)->IsJoined(); }, 2000000);
  out.othersDuring = aNetwork.ReceivedCount(0) + aNetwork.ReceivedCount(2) - others;
  return out;
}

TEST(NodeRebootTest, RejoinsWithinTwoSecondsWhileTheOthersKeepStreaming) {
  FaultNetworkConfig config;
  config.nodes = 3;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  const Rebooted r = RebootNode2(network);
  ASSERT_GE(r.rejoinUs, 0) << "node 2 not joined 2 s after switching on: " << network.JoinReport();
  std::printf("node reboot: rejoined %.0f ms after power-on\n", r.rejoinUs / 1000.0);
  // The other two nodes streamed on at 50 Hz through the outage (at least
  // 90 % of their slots).
  const double outageS = static_cast<double>(kOffUs + r.rejoinUs) * 1e-6;
  EXPECT_GE(static_cast<double>(r.othersDuring), 0.9 * 2 * 50 * outageS - 20);
  // And the rebooted node streams again: its batches (5 a second at 50 Hz)
  // reach the coordinator. (What the host makes of them is the next test.)
  const uint32_t before = network.CoordinatorFramesFrom(1);
  network.RunFor(1000000);
  EXPECT_GE(network.CoordinatorFramesFrom(1) - before, 4u);
  EXPECT_EQ(network.UnattributedSamples(), 0u);
}

// The node's sample index restarts at 0 after the reboot: the host must
// start a new sequence for it (counter back, sample time forward) rather
// than drop the second life's samples as duplicates of the first life's.
TEST(NodeRebootTest, HostMarksExactlyTheMissingSamplesAcrossTheReboot) {
  FaultNetworkConfig config;
  config.nodes = 3;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  const Rebooted r = RebootNode2(network);
  ASSERT_GE(r.rejoinUs, 0) << network.JoinReport();
  network.RunFor(2000000);
  const uint32_t secondLife = network.Node(1)->App().GetNextSampleIndex();
  // Every sample of the second life up to the last batch in flight arrived
  // (each once), at a time after the power-on.
  std::set<int64_t> times;
  uint64_t afterOn = 0;
  for (const HostSample& s : network.Samples(1)) {
    if (s.lost || s.networkTimeUs < r.onAt) continue;
    EXPECT_TRUE(times.insert(s.networkTimeUs).second) << "time " << s.networkTimeUs << " twice";
    ++afterOn;
  }
  EXPECT_GE(afterOn + 12, secondLife);
  // Lost slots only for what the first life took but never sent (its last
  // partial batch), and none after the power-on.
  uint64_t lost = 0;
  for (const HostSample& s : network.Samples(1)) {
    if (!s.lost) continue;
    ++lost;
    EXPECT_LT(s.networkTimeUs, r.onAt);
  }
  EXPECT_LE(lost, 12u);
}

}  // namespace
}  // namespace bsn::faults
