// Body scenarios: the presets describe the networks they are named after,
// [[nodes]] / [[motion.steps]] mistakes name the key and line, --set reaches
// into the tables, and the scenario becomes the config RunBodyNetwork runs.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/scenario.hpp"

namespace bsn::sim {
namespace {

std::string ErrorOf(const std::string& aText, const std::vector<std::string>& aOverrides = {}) {
  try {
    BodyNetworkConfigFromScenario(ParseScenario(aText, "body.toml", aOverrides));
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "";
}

// A valid two-node body scenario; line numbers below refer to it.
const char kTwoNodes[] = R"toml(scenario = "body"
duration = 10.0
rate = 50

[[nodes]]
label = "thigh"
segment = "left_thigh"
offset = [0.05, 0.0, -0.2]

[[nodes]]
label = "shank"
segment = "left_shank"

[[motion.steps]]
kind = "stand"
duration = 2.0

[[motion.steps]]
kind = "walk"
cadence = 100.0
)toml";

TEST(BodyScenarioTest, PresetsHaveTheirSegments) {
  const struct {
    const char* name;
    size_t nodes;
  } kPresets[] = {{"lower-body-7", 7}, {"upper-body", 9}, {"full-body-15", 15}, {"goniometer", 1}};
  for (const auto& preset : kPresets) {
    const Scenario scenario = LoadScenario(preset.name);
    EXPECT_EQ(scenario.kind, "body") << preset.name;
    const BodyNetworkConfig config = BodyNetworkConfigFromScenario(scenario);
    ASSERT_EQ(config.nodes.size(), preset.nodes) << preset.name;
    EXPECT_FALSE(config.motion.Empty()) << preset.name;
    EXPECT_EQ(config.standSeconds, 0.0) << preset.name;
    std::set<Segment> segments;
    for (const BodyNodeSpec& node : config.nodes) segments.insert(node.placement.segment);
    EXPECT_EQ(segments.size(), preset.nodes) << preset.name << ": one node per segment";
  }
  // full-body-15 covers every segment of the model.
  EXPECT_EQ(BodyNetworkConfigFromScenario(LoadScenario("full-body-15")).nodes.size(),
            static_cast<size_t>(kSegmentCount));
}

TEST(BodyScenarioTest, LowerBody7PresetMatchesTheBuiltInNetwork) {
  const BodyNetworkConfig config = BodyNetworkConfigFromScenario(LoadScenario("lower-body-7"));
  EXPECT_EQ(config.rateHz, 50);
  EXPECT_EQ(config.channel, 15);
  EXPECT_EQ(config.seconds, 30.0);
  const char* const labels[] = {"pelvis", "thigh_l", "thigh_r", "shank_l", "shank_r", "foot_l", "foot_r"};
  for (size_t i = 0; i < 7; ++i) EXPECT_EQ(config.nodes[i].label, labels[i]);
  EXPECT_EQ(config.nodes[1].placement.segment, Segment::kLeftThigh);
  EXPECT_NEAR(config.nodes[1].placement.offset.z(), -0.5 * BodyDimensions{}.ThighM(), 0.001);
  ASSERT_EQ(config.motion.steps.size(), 2u);
  EXPECT_EQ(config.motion.steps[0].kind, MotionKind::kStand);
  EXPECT_EQ(config.motion.steps[1].kind, MotionKind::kWalk);
  EXPECT_DOUBLE_EQ(config.motion.steps[1].cadenceStepsPerMin, 110.0);
}

TEST(BodyScenarioTest, NodeKeysReachTheConfig) {
  const BodyNetworkConfig config = BodyNetworkConfigFromScenario(
      ParseScenario(kTwoNodes, "body.toml",
                    {"nodes.2.rate=100", "nodes.2.tx_power_dbm=-10", "nodes.1.fusion=madgwick", "nodes.1.stream=both",
                     "nodes.2.rx_off_when_idle=true", "motion.steps.2.speed=1.1", "seed=9", "duration=4"}));
  ASSERT_EQ(config.nodes.size(), 2u);
  EXPECT_EQ(config.nodes[0].rateHz, 0);  // the scenario's rate
  EXPECT_EQ(config.rateHz, 50);
  EXPECT_EQ(config.nodes[1].rateHz, 100);
  EXPECT_FALSE(config.nodes[0].txPowerDbm.has_value());
  EXPECT_EQ(config.nodes[1].txPowerDbm.value_or(0), -10);
  EXPECT_EQ(config.nodes[0].algorithm, node::FusionAlgorithm::kMadgwick);
  EXPECT_EQ(config.nodes[0].streamMode, BodyStreamMode::kBoth);
  EXPECT_TRUE(config.nodes[1].rxOffWhenIdle);
  EXPECT_DOUBLE_EQ(config.nodes[0].placement.offset.z(), -0.2);
  EXPECT_DOUBLE_EQ(config.motion.steps[1].speedMps, 1.1);
  EXPECT_DOUBLE_EQ(config.motion.steps[1].cadenceStepsPerMin, 100.0);
  EXPECT_EQ(config.seed, 9u);
  EXPECT_EQ(config.motion.seed, 9u);
  EXPECT_DOUBLE_EQ(config.seconds, 4.0);
}

TEST(BodyScenarioTest, NodeMistakesNameKeyAndLine) {
  std::string error = ErrorOf(std::string(kTwoNodes) + "\n", {});
  EXPECT_EQ(error, "");
  // Unknown segment, on line 7.
  std::string text = kTwoNodes;
  text.replace(text.find("left_thigh"), 10, "left_wing");
  error = ErrorOf(text);
  EXPECT_NE(error.find("body.toml:7"), std::string::npos) << error;
  EXPECT_NE(error.find("nodes.1.segment"), std::string::npos) << error;
  EXPECT_NE(error.find("left_wing"), std::string::npos) << error;
  // Unknown key inside the second node (line 12).
  text = kTwoNodes;
  text.insert(text.find("segment = \"left_shank\""), "colour = \"red\"\n");
  error = ErrorOf(text);
  EXPECT_NE(error.find("body.toml:12"), std::string::npos) << error;
  EXPECT_NE(error.find("nodes.2.colour"), std::string::npos) << error;
  EXPECT_NE(error.find("unknown key"), std::string::npos) << error;
  // Rate out of the node's 10..200 Hz, from an override.
  error = ErrorOf(kTwoNodes, {"nodes.2.rate=500"});
  EXPECT_NE(error.find("--set nodes.2.rate=500"), std::string::npos) << error;
  EXPECT_NE(error.find("[10, 200]"), std::string::npos) << error;
  // No such node.
  error = ErrorOf(kTwoNodes, {"nodes.3.rate=100"});
  EXPECT_NE(error.find("1..2"), std::string::npos) << error;
  // Duplicate labels; no nodes at all; a star key in a body scenario.
  text = kTwoNodes;
  text.replace(text.find("\"shank\""), 7, "\"thigh\"");
  EXPECT_NE(ErrorOf(text).find("used twice"), std::string::npos);
  EXPECT_NE(ErrorOf("scenario = \"body\"\n").find("[[nodes]]"), std::string::npos);
  error = ErrorOf(std::string("distance = 3.0\n") + kTwoNodes);
  EXPECT_NE(error.find("body.toml:1"), std::string::npos) << error;
  EXPECT_NE(error.find("'distance': unknown key"), std::string::npos) << error;
  // A crystal beyond +-200 ppm, from an override and from the file (line 8).
  error = ErrorOf(kTwoNodes, {"nodes.1.crystal_ppm=250"});
  EXPECT_NE(error.find("--set nodes.1.crystal_ppm=250"), std::string::npos) << error;
  EXPECT_NE(error.find("[-200, 200]"), std::string::npos) << error;
  text = kTwoNodes;
  text.insert(text.find("offset = [0.05"), "crystal_ppm = -300.0\n");
  error = ErrorOf(text);
  EXPECT_NE(error.find("body.toml:8"), std::string::npos) << error;
  EXPECT_NE(error.find("'nodes.1.crystal_ppm'"), std::string::npos) << error;
}

TEST(BodyScenarioTest, CrystalChannelModelAndChannelMaskReachTheConfig) {
  // crystal_ppm per node, also from --set as the issue writes it.
  BodyNetworkConfig config =
      BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", {"nodes.2.crystal_ppm=40", "nodes.3.crystal_ppm=-40"}));
  EXPECT_EQ(config.nodes[0].crystalPpm, 0.0);
  EXPECT_EQ(config.nodes[1].crystalPpm, 40.0);
  EXPECT_EQ(config.nodes[2].crystalPpm, -40.0);
  // No [channel_model]: the on-body model as before; one channel.
  EXPECT_FALSE(config.channelModel.has_value());
  EXPECT_EQ(config.channelMask, 0u);
  // [channel_model] in a body scenario starts from the body defaults.
  config = BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", {"channel_model.shadowing_sigma_db=0"}));
  ASSERT_TRUE(config.channelModel.has_value());
  EXPECT_EQ(config.channelModel->model, "on-body-cm3");
  EXPECT_EQ(config.channelModel->shadowingSigmaDb, 0.0);
  EXPECT_NEAR(config.channelModel->noiseFloorDbm, -101.0, 0.05);  // kTB over 2 MHz + 10 dB noise figure
  config = BodyNetworkConfigFromScenario(
      LoadScenario("lower-body-7", {"channel_model.model=log-distance-fixed", "channel_model.reference_loss_db=60"}));
  EXPECT_EQ(config.channelModel->model, "log-distance-fixed");
  EXPECT_EQ(config.channelModel->referenceLossDb, 60.0);
  EXPECT_NE(ErrorOf(kTwoNodes, {"channel_model.model=two-ray"}).find("'channel_model.model'"), std::string::npos);
  EXPECT_NE(ErrorOf(kTwoNodes, {"channel_model.colour=1"}).find("'channel_model.colour': unknown key"),
            std::string::npos);
  // A channel mask: a list (replacing the preset's single channel), or "auto".
  config = BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", {"coordinator.channels=[25, 15, 20]"}));
  EXPECT_EQ(config.channelMask, (1u << 15) | (1u << 20) | (1u << 25));
  EXPECT_EQ(config.channel, 15);  // the lowest of the mask
  config = BodyNetworkConfigFromScenario(LoadScenario("lower-body-7", {"coordinator.channel=auto"}));
  EXPECT_EQ(config.channelMask, 0x07fff800u);
  std::string error = ErrorOf(kTwoNodes, {"coordinator.channels=[15, 27]"});
  EXPECT_NE(error.find("'coordinator.channels'"), std::string::npos) << error;
  EXPECT_NE(error.find("11..26"), std::string::npos) << error;
  EXPECT_NE(ErrorOf(kTwoNodes, {"coordinator.channels=[15, 15]"}).find("twice"), std::string::npos);
  EXPECT_NE(ErrorOf(kTwoNodes, {"coordinator.channels=[]"}).find("list of channels"), std::string::npos);
  EXPECT_NE(ErrorOf(kTwoNodes, {"coordinator.channel=any"}).find("\"auto\""), std::string::npos);
}

TEST(BodyScenarioTest, MotionMistakesNameKeyAndLine) {
  // A walk key on a stand step (line 16) is unknown there.
  std::string text = kTwoNodes;
  text.insert(text.find("duration = 2.0"), "speed = 1.0\n");
  std::string error = ErrorOf(text);
  EXPECT_NE(error.find("body.toml:16"), std::string::npos) << error;
  EXPECT_NE(error.find("motion.steps.1.speed"), std::string::npos) << error;
  // Unknown kind (line 19).
  text = kTwoNodes;
  text.replace(text.find("\"walk\""), 6, "\"jog\"");
  error = ErrorOf(text);
  EXPECT_NE(error.find("body.toml:19"), std::string::npos) << error;
  EXPECT_NE(error.find("motion.steps.2.kind"), std::string::npos) << error;
  EXPECT_NE(error.find("sit_to_stand"), std::string::npos) << error;  // lists the kinds
  // Out of range, through --set.
  error = ErrorOf(kTwoNodes, {"motion.steps.2.cadence=500"});
  EXPECT_NE(error.find("motion.steps.2.cadence"), std::string::npos) << error;
  EXPECT_NE(error.find("out of range"), std::string::npos) << error;
  // A stand step before the last needs its duration.
  text = kTwoNodes;
  text.erase(text.find("duration = 2.0"), 15);
  EXPECT_NE(ErrorOf(text).find("needs a duration"), std::string::npos);
  // Goniometer: transition must fit in the hold.
  error = ErrorOf(std::string(kTwoNodes) + "duration = 3.0\n" +
                  "\n[[motion.steps]]\nkind = \"goniometer\"\naxis = \"pitch\"\nhold = 1.0\ntransition = 2.0\n");
  EXPECT_NE(error.find("transition"), std::string::npos) << error;
  error = ErrorOf(std::string(kTwoNodes) + "duration = 3.0\n\n[[motion.steps]]\nkind = \"goniometer\"\naxis = \"tilt\"\n");
  EXPECT_NE(error.find("'tilt' is not one of: roll, pitch, yaw"), std::string::npos) << error;
}

TEST(BodyScenarioTest, StarScenarioIsNotABodyScenario) {
  EXPECT_THROW(BodyNetworkConfigFromScenario(LoadScenario("star")), ScenarioError);
}

}  // namespace
}  // namespace bsn::sim
