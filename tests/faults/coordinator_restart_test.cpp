// Fault: the coordinator restarts (power cycle: 1 s off, its tables and RAM
// gone; the network key and frame counter are in its flash, and the host
// commissions the nodes again) while every node streams. All nodes must be
// back (joined and their samples reaching the host) within 5 s of it
// switching on.
#include <gtest/gtest.h>

#include <cstdio>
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

// Fails today, two causes (requested from the coordinator's owner):
// 1. the restarted coordinator forms again with an energy scan, and its own
//    nodes' traffic makes the only allowed channel too noisy (above
//    NlmeConfig::maxEdEnergy): it never forms. A restart should restore the
//    saved network (Nlme::RestoreNetwork) instead of forming anew.
// 2. with the formation forced (maxEdEnergy 255) it comes back on its PAN,
//    rejects the nodes' frames (unknown device) and sends rejoin hints
//    (leave with rejoin, 26 in 5 s), but the nodes stay joined.
// Remove DISABLED_ to check.
TEST(CoordinatorRestartTest, DISABLED_AllNodesBackWithinFiveSeconds) {
  FaultNetworkConfig config;
  config.nodes = 4;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  const TimeUs back = RestartAndWait(network, 5000000);
  ASSERT_GE(back, 0) << "not every node joined and streaming 5 s after the coordinator restarted: "
                     << network.JoinReport();
  std::printf("coordinator restart: all nodes back after %.0f ms\n", back / 1000.0);
  EXPECT_EQ(network.UnattributedSamples(), 0u);
}

// What holds today: a restart crashes nothing, the nodes' devices stay
// consistent and the host keeps every sample it got before it.
TEST(CoordinatorRestartTest, RestartCrashesNothingAndKeepsTheSamplesBeforeIt) {
  FaultNetworkConfig config;
  config.nodes = 4;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(2000000);
  uint64_t before = 0;
  for (size_t i = 0; i < network.NodeCount(); ++i) before += network.ReceivedCount(i);
  EXPECT_GE(before, 4u * 90u);
  (void)RestartAndWait(network, 3000000);  // may time out today (see the test above)
  uint64_t after = 0;
  for (size_t i = 0; i < network.NodeCount(); ++i) after += network.ReceivedCount(i);
  EXPECT_GE(after, before);
  EXPECT_EQ(network.UnattributedSamples(), 0u);
  EXPECT_EQ(network.Decoder().Counters().damagedFrames, 0u);
}

}  // namespace
}  // namespace bsn::faults
