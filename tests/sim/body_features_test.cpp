// Body-scenario features of issue 8: nodes with crystal errors stream as
// before (the host sees their own clocks' stamps), a body scenario's
// [channel_model] changes the links as the model says, and a coordinator
// with a channel mask forms away from a Wi-Fi interferer.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/body_network.hpp"

namespace bsn::sim {
namespace {

constexpr double kKneeRmsLimitDeg = 3.0;

// lower-body-7 walking with +-40 ppm crystals (802.15.4's tolerance), the
// two knees' thigh and shank on opposite clocks (the worst case for the
// knee angle, which pairs their samples by time).
BodyNetworkConfig DriftingWalk(double aSeconds) {
  BodyNetworkConfig config = LowerBody7Preset();
  config.seed = 11;
  config.seconds = aSeconds;
  const double ppm[] = {0.0, 40.0, -40.0, -40.0, 40.0, 40.0, -40.0};  // pelvis, thighs, shanks, feet
  for (size_t i = 0; i < config.nodes.size(); ++i) config.nodes[i].crystalPpm = ppm[i];
  return config;
}

TEST(BodyCrystalTest, DriftingNodesStreamAndTheKneeStaysWithinBounds) {
  constexpr double kSeconds = 30.0;
  const BodyNetworkResult result = RunBodyNetwork(DriftingWalk(kSeconds));
  ASSERT_EQ(result.nodes.size(), 7u);
  for (const BodyNodeResult& node : result.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_GE(node.deliveredPercent, 99.0) << node.label;
    EXPECT_EQ(node.samplesLost, 0u) << node.label;  // a drifting clock is no gap in the host's counts
    // The decoded stamps are the node's clock: off from true time by ppm x
    // time since power-on (0 s) - at most 1.2 ms after 30 s, a sixteenth
    // of the 20 ms sample period; at least what 28.5 s of drift gives.
    const double bound = std::fabs(node.crystalPpm) * 1e-6 * kSeconds * 1e3;
    EXPECT_LE(node.maxClockErrorMs, bound + 0.002) << node.label;
    EXPECT_GE(node.maxClockErrorMs, std::fabs(node.crystalPpm) * 1e-6 * (kSeconds - 1.5) * 1e3) << node.label;
  }
  EXPECT_EQ(result.nodes[0].maxClockErrorMs, 0.0);  // the 0 ppm pelvis
  EXPECT_GE(result.deliveryRatio, 0.99);
  EXPECT_GT(result.kneePairsLeft, 300u);
  EXPECT_GT(result.kneePairsRight, 300u);
  EXPECT_LE(result.kneeRmsErrorLeftDeg, kKneeRmsLimitDeg);
  EXPECT_LE(result.kneeRmsErrorRightDeg, kKneeRmsLimitDeg);
  // Delivery and the knee as with exact clocks on the same seed.
  BodyNetworkConfig exact = DriftingWalk(kSeconds);
  for (BodyNodeSpec& node : exact.nodes) node.crystalPpm = 0.0;
  const BodyNetworkResult reference = RunBodyNetwork(exact);
  EXPECT_NEAR(result.deliveryRatio, reference.deliveryRatio, 0.005);
  EXPECT_NEAR(result.kneeRmsErrorLeftDeg, reference.kneeRmsErrorLeftDeg, 0.5);
  EXPECT_NEAR(result.kneeRmsErrorRightDeg, reference.kneeRmsErrorRightDeg, 0.5);
}

TEST(BodyCrystalTest, SameSeedSameRecording) {
  const BodyNetworkResult a = RunBodyNetwork(DriftingWalk(4.0));
  const BodyNetworkResult b = RunBodyNetwork(DriftingWalk(4.0));
  BodyNetworkConfig plain = DriftingWalk(4.0);
  for (BodyNodeSpec& node : plain.nodes) node.crystalPpm = 0.0;
  const BodyNetworkResult c = RunBodyNetwork(plain);
  ASSERT_GT(a.hostLinkBytes.size(), 5000u);
  EXPECT_EQ(a.hostLinkBytes, b.hostLinkBytes);
  EXPECT_NE(a.hostLinkBytes, c.hostLinkBytes);  // the crystals change the run
}

BodyNetworkConfig FromPreset(const std::vector<std::string>& aOverrides) {
  return BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", aOverrides));
}

// Every body link is shorter than 1 m, where the fixed log-distance model
// is clamped to its reference loss: without shadowing every node's RSSI at
// the coordinator is then 0 dBm - 60 dB. The on-body model gives each link its own loss.
TEST(BodyChannelModelTest, ChannelModelSetsTheLinkLoss) {
  const BodyNetworkResult fixed = RunBodyNetwork(FromPreset(
      {"duration=3", "channel_model.model=log-distance-fixed", "channel_model.reference_loss_db=60",
       "channel_model.shadowing_sigma_db=0"}));
  const BodyNetworkResult onBody = RunBodyNetwork(FromPreset({"duration=3"}));
  std::set<int> onBodyRssi;
  for (size_t i = 0; i < fixed.nodes.size(); ++i) {
    ASSERT_TRUE(fixed.nodes[i].hasLink) << fixed.nodes[i].label;
    EXPECT_NEAR(fixed.nodes[i].rssiDbm, -60, 1) << fixed.nodes[i].label;
    ASSERT_TRUE(onBody.nodes[i].hasLink) << onBody.nodes[i].label;
    onBodyRssi.insert(onBody.nodes[i].rssiDbm);
  }
  EXPECT_GE(onBodyRssi.size(), 3u);  // distances and body shadowing differ per node
  EXPECT_EQ(onBodyRssi.count(-60), 0u);
}

// A Wi-Fi access point about 1 m from the waist on channel 15's band
// (2425 MHz), on from t = 0.
BodyRunOptions WifiOnChannel15() {
  InterferenceConfig wifi;
  wifi.centreMhz = 2425.0;
  wifi.bandwidthMhz = 20.0;
  wifi.powerDbm = 15.0;
  wifi.dutyCycle = 0.3;
  wifi.position = Vec3{-1.1, 0.0, 1.0};
  wifi.start = 0.0;
  BodyRunOptions options;
  options.interference.push_back(wifi);
  return options;
}

TEST(BodyFormationTest, CoordinatorFormsOnAQuietChannelOfItsMask) {
  // Only channel 15: the ED scan finds it above the limit and formation fails.
  const BodyNetworkResult failed = RunBodyNetwork(FromPreset({"duration=4"}), WifiOnChannel15());
  EXPECT_FALSE(failed.formed);
  for (const BodyNodeResult& node : failed.nodes) EXPECT_FALSE(node.joined) << node.label;

  // Mask [15, 20, 25]: it forms on 20 or 25, the nodes find it by active scan.
  const BodyNetworkResult result =
      RunBodyNetwork(FromPreset({"duration=25", "coordinator.channels=[15, 20, 25]"}), WifiOnChannel15());
  ASSERT_TRUE(result.formed);
  EXPECT_TRUE(result.channel == 20 || result.channel == 25) << int{result.channel};
  for (const BodyNodeResult& node : result.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_GE(node.deliveredPercent, 99.0) << node.label;
  }
  EXPECT_GE(result.deliveryRatio, 0.99);
}

// channel = "auto": the coordinator scans all 16 channels (2 x 16 x 138 ms)
// and, with none busy, takes the lowest; the nodes find it within a few of
// their 2.2 s scans of the same mask (the last about 14 s into the run: many nodes scanning 16 channels at once).
TEST(BodyFormationTest, AutoChannelScansEveryChannel) {
  const BodyNetworkResult result = RunBodyNetwork(FromPreset({"duration=20", "coordinator.channel=auto"}));
  ASSERT_TRUE(result.formed);
  EXPECT_EQ(result.channel, 11);
  for (const BodyNodeResult& node : result.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_GT(node.samplesReceived, 100u) << node.label;
  }
}

}  // namespace
}  // namespace bsn::sim
