#include "bsn/sim/body/body_scenario.hpp"

#include <cmath>

namespace bsn::sim {

namespace {

Segment SegmentOf(const std::string& aName) {
  Segment segment = Segment::kPelvis;
  if (!ParseSegment(aName.c_str(), segment)) throw ScenarioError("unknown body segment '" + aName + "'");
  return segment;
}

Eigen::Vector3d ToEigen(const Vec3& aV) { return Eigen::Vector3d(aV.x, aV.y, aV.z); }

}  // namespace

BodyModel MakeBodyModel(const BodyNetworkConfig& aConfig) {
  if (aConfig.motion.Empty()) return BodyModel(aConfig.body, aConfig.walk);
  return BodyModel(aConfig.body, aConfig.motion);
}

BodyNetworkConfig BodyNetworkConfigFromScenario(const Scenario& aScenario) {
  if (aScenario.kind != "body") {
    throw ScenarioError("scenario '" + aScenario.name + "' is a " + aScenario.kind + " scenario, not a body scenario");
  }
  const BodyScenarioConfig& body = aScenario.body;
  BodyNetworkConfig config;
  config.seed = aScenario.seed;
  config.seconds = aScenario.duration;
  config.standSeconds = 0.0;  // the script's own stand steps
  config.motion = body.motion;
  config.motion.seed = aScenario.seed;
  if (config.motion.Empty()) config.motion.steps.push_back(MotionStep{});  // stand still
  config.rateHz = static_cast<uint16_t>(body.rate);
  config.channel = static_cast<uint8_t>(aScenario.coordinator.channel);
  config.channelMask = body.channelMask;
  if (body.hasChannelModel) config.channelModel = aScenario.channel;
  config.txPowerDbm = static_cast<int8_t>(body.txPowerDbm);
  config.body.heightM = body.heightM;
  config.coordinator = Placement{SegmentOf(body.coordinatorSegment), ToEigen(body.coordinatorOffset)};
  config.kneeFromSeconds = body.measureFrom;
  config.macMode = body.macMode == "bsn" ? BodyMacMode::kBsn : BodyMacMode::kNonbeacon;
  for (size_t i = 0; i < body.nodes.size(); ++i) {
    const BodyNodeConfig& node = body.nodes[i];
    BodyNodeSpec spec;
    spec.label = node.label;
    spec.placement = Placement{SegmentOf(node.segment), ToEigen(node.offset)};
    spec.rateHz = static_cast<uint16_t>(node.rate);
    if (node.txPowerDbm) spec.txPowerDbm = static_cast<int8_t>(*node.txPowerDbm);
    spec.streamMode = node.stream == "raw"    ? BodyStreamMode::kRaw
                      : node.stream == "both" ? BodyStreamMode::kBoth
                                              : BodyStreamMode::kOrientation;
    spec.algorithm = node.fusion == "dcm"        ? node::FusionAlgorithm::kDcm
                     : node.fusion == "madgwick" ? node::FusionAlgorithm::kMadgwick
                                                 : node::FusionAlgorithm::kRobust;
    spec.rxOffWhenIdle = node.rxOffWhenIdle;
    spec.crystalPpm = node.crystalPpm;
    config.nodes.push_back(spec);
  }
  return config;
}

}  // namespace bsn::sim
