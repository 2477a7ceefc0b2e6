// The body presets run end to end: 30 virtual seconds of upper-body and
// full-body-15 (every node joins and the host SDK decodes at least 99 % of
// the samples; the samples of the last batch still in flight at the end
// count as not delivered, so the run is long enough to keep that < 1 %),
// the goniometer's node follows the commanded roll steps, and a
// scenario's per-node keys reach the running nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/body_network.hpp"

namespace bsn::sim {
namespace {

BodyNetworkResult RunPreset(const std::string& aName, const std::vector<std::string>& aOverrides) {
  return RunBodyNetwork(BodyNetworkConfigFromScenario(LoadScenario(aName, aOverrides)));
}

void ExpectAllJoinedAndDelivered(const BodyNetworkResult& aResult, size_t aNodes) {
  ASSERT_EQ(aResult.nodes.size(), aNodes);
  for (const BodyNodeResult& node : aResult.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_GT(node.samplesExpected, 100u) << node.label;
    EXPECT_GE(node.deliveredPercent, 99.0) << node.label;
    EXPECT_TRUE(node.hasLink) << node.label;
  }
  EXPECT_GE(aResult.deliveryRatio, 0.99);
  // Walking, stairs and rising from a chair: every fused orientation stays
  // close to the body model's truth.
  for (const BodyNodeResult& node : aResult.nodes) {
    EXPECT_LT(std::max({node.rmsRollDeg, node.rmsPitchDeg, node.rmsYawDeg}), 10.0) << node.label;
  }
}

// The README's main job (`bsn sim lower-body-7`) goes through the TOML
// preset and its motion script, not LowerBody7Preset(): the same bounds as
// sim_body_test.
TEST(BodyPresetsTest, LowerBody7PresetTracksTheKnee) {
  const BodyNetworkResult result = RunPreset("lower-body-7", {});  // 30 s, seed 1: the README job
  ExpectAllJoinedAndDelivered(result, 7);
  EXPECT_GT(result.kneePairsLeft, 500u);
  EXPECT_GT(result.kneePairsRight, 500u);
  EXPECT_LE(result.kneeRmsErrorLeftDeg, 3.0);
  EXPECT_LE(result.kneeRmsErrorRightDeg, 3.0);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
}

TEST(BodyPresetsTest, UpperBodyJoinsAndDelivers) {
  const BodyNetworkResult result = RunPreset("upper-body", {"duration=30"});
  ExpectAllJoinedAndDelivered(result, 9);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
}

TEST(BodyPresetsTest, FullBody15JoinsAndDelivers) {
  const BodyNetworkResult result = RunPreset("full-body-15", {"duration=30"});
  ExpectAllJoinedAndDelivered(result, 15);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
}

TEST(BodyPresetsTest, GoniometerNodeFollowsTheRollSteps) {
  // 5 s static and the first four roll steps (0, 20, 40, 60 deg).
  const BodyNetworkResult result = RunPreset("goniometer", {"duration=45"});
  ASSERT_EQ(result.nodes.size(), 1u);
  const BodyNodeResult& imu = result.nodes[0];
  EXPECT_TRUE(imu.joined);
  EXPECT_GE(imu.deliveredPercent, 99.0);
  EXPECT_GT(imu.samplesExpected, 40u * 100u);  // 100 Hz
  std::printf("%s", FormatBodyNetworkText(result).c_str());
  // The decoded orientation follows the rig through the steps and their
  // 1 s transitions (the seed's own sensor: 1.2 +- 1.3 deg roll).
  EXPECT_LT(imu.rmsRollDeg, 3.0);
  EXPECT_LT(imu.rmsPitchDeg, 3.0);
  EXPECT_LT(imu.rmsYawDeg, 5.0);
}

TEST(BodyPresetsTest, NodeSettingsFromTheScenarioReachTheNodes) {
  // The third node of lower-body-7 (thigh_r) at 100 Hz, the rest at 50 Hz.
  const BodyNetworkConfig config =
      BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", {"duration=30", "nodes.3.rate=100"}));
  const BodyNetworkResult result = RunBodyNetwork(config);
  ASSERT_EQ(result.nodes.size(), 7u);
  EXPECT_EQ(result.nodes[2].label, "thigh_r");
  const double ratio =
      static_cast<double>(result.nodes[2].samplesExpected) / static_cast<double>(result.nodes[1].samplesExpected);
  EXPECT_NEAR(ratio, 2.0, 0.1);
  EXPECT_GE(result.nodes[2].deliveredPercent, 99.0);
}

}  // namespace
}  // namespace bsn::sim
