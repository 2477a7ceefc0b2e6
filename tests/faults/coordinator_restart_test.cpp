// Fault: the coordinator restarts (power cycle: 1 s off, its tables and RAM
// gone; the network key and frame counter are in its flash, and the host
// commissions the nodes again) while every node streams. All nodes must be
// back (joined and their samples reaching the host) within 5 s of it
// switching on.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <vector>

#include "fault_network.hpp"

namespace bsn::faults {
namespace {

TimeUs RestartAndWait(FaultNetwork& aNetwork, TimeUs aTimeoutUs) {
  aNetwork.RunFor(2000000);
  aNetwork.CoordinatorOff();
  aNetwork.RunFor(1000000);
  aNetwork.CoordinatorOn();
  std::vector<uint64_t> before;
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) before.push_back(aNetwork.ReceivedCount(i));
  return aNetwork.RunUntil(
      [&] {
        for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
          if (!aNetwork.Node(i)->IsJoined() || aNetwork.ReceivedCount(i) <= before[i]) return false;
        }
        return true;
      },
      aTimeoutUs);
}

// The restarted coordinator restores its saved network (Coordinator::
// Restore: same PAN and channel, no energy scan, which its own nodes'
// traffic would fail); the nodes, rejoining since they lost it, are refused
// (their addresses are unknown to it) and told to leave with rejoin, and
// join afresh by association and install code.
TEST(CoordinatorRestartTest, AllNodesBackWithinFiveSeconds) {
  FaultNetworkConfig config;
  config.nodes = 4;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  const TimeUs back = RestartAndWait(network, 5000000);
  ASSERT_GE(back, 0) << "not every node joined and streaming 5 s after the coordinator restarted: "
                     << network.JoinReport();
  std::printf("coordinator restart: all nodes back after %.0f ms\n", back / 1000.0);
  network.RunFor(1000000);
  // The host's counts are exact across the restart although the fresh
  // joins reassign the short addresses (node 3 gets node 4's old one): the
  // host binds streams to IEEE addresses (docs/host-sdk.md), so every index
  // a node took in the window is received or marked lost, exactly once.
  for (size_t i = 0; i < network.NodeCount(); ++i) {
    std::set<uint64_t> received, lost;
    for (const HostSample& s : network.Samples(i)) {
      if (s.lost) {
        EXPECT_TRUE(lost.insert(s.index).second) << "node " << i + 1 << " slot " << s.index << " lost twice";
      } else {
        EXPECT_TRUE(received.insert(s.index).second) << "node " << i + 1 << " sample " << s.index << " twice";
      }
    }
    ASSERT_FALSE(received.empty());
    const uint64_t first = *received.begin(), last = *received.rbegin();
    uint64_t late = 0, unmarked = 0;
    for (uint64_t k = first; k <= last; ++k) {
      const size_t seen = received.count(k) + lost.count(k);
      late += seen == 2 ? 1 : 0;
      unmarked += seen == 0 ? 1 : 0;
    }
    std::printf("node %zu: %zu received, %zu marked lost, %llu late, %llu unmarked\n", i + 1, received.size(),
                lost.size(), static_cast<unsigned long long>(late), static_cast<unsigned long long>(unmarked));
    EXPECT_EQ(late, 0u) << "node " << i + 1 << ": samples marked lost that it delivered";
    EXPECT_EQ(unmarked, 0u) << "node " << i + 1 << ": samples neither received nor marked lost";
    EXPECT_EQ(received.size() + lost.size(), last - first + 1) << "node " << i + 1;
    ASSERT_FALSE(lost.empty()) << "node " << i + 1 << ": the restart's gap is not marked";
    EXPECT_GE(*lost.begin(), first) << "node " << i + 1 << ": a lost slot outside its window";
    EXPECT_LE(*lost.rbegin(), last) << "node " << i + 1 << ": a lost slot outside its window";
    ASSERT_NE(network.Node(i), nullptr);
    EXPECT_GE(network.Node(i)->App().GetCounters().samplesTaken, last) << "node " << i + 1;
  }
  EXPECT_EQ(network.UnattributedSamples(), 0u);
}

// A restart crashes nothing, the nodes' devices stay consistent and the
// host keeps every sample it got before it.
TEST(CoordinatorRestartTest, RestartCrashesNothingAndKeepsTheSamplesBeforeIt) {
  FaultNetworkConfig config;
  config.nodes = 4;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(2000000);
  uint64_t before = 0;
  for (size_t i = 0; i < network.NodeCount(); ++i) before += network.ReceivedCount(i);
  EXPECT_GE(before, 4u * 90u);
  ASSERT_GE(RestartAndWait(network, 5000000), 0) << network.JoinReport();
  uint64_t after = 0;
  for (size_t i = 0; i < network.NodeCount(); ++i) after += network.ReceivedCount(i);
  EXPECT_GE(after, before);
  EXPECT_EQ(network.UnattributedSamples(), 0u);
  EXPECT_EQ(network.Decoder().Counters().damagedFrames, 0u);
}

}  // namespace
}  // namespace bsn::faults
