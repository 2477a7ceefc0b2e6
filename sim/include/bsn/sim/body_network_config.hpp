// What a body-network run is made of: the body, its motion, the nodes on it
// and the network settings. Filled by LowerBody7Preset() or from a body
// scenario and run by RunBodyNetwork (body_network.hpp; faults, pcap and
// progress travel in its BodyRunOptions). Host only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bsn/node/fusion/fusion_types.hpp"
#include "bsn/sim/body/body_model.hpp"

namespace bsn::sim {

// What a node streams (bsn.StreamMode of the application profile).
enum class BodyStreamMode : uint8_t { kOrientation, kRaw, kBoth };

struct BodyNodeSpec {
  std::string label;
  Placement placement;
  uint16_t rateHz = 0;                // 0: BodyNetworkConfig::rateHz
  std::optional<int8_t> txPowerDbm;   // unset: BodyNetworkConfig::txPowerDbm
  BodyStreamMode streamMode = BodyStreamMode::kOrientation;
  node::FusionAlgorithm algorithm = node::FusionAlgorithm::kRobust;
  bool rxOffWhenIdle = false;
};

struct BodyNetworkConfig {
  uint64_t seed = 1;
  double seconds = 30.0;
  double standSeconds = 3.0;  // standing still before walking starts
  WalkParams walk;
  uint16_t rateHz = 50;
  uint8_t channel = 15;
  int8_t txPowerDbm = 0;
  BodyDimensions body;
  std::vector<BodyNodeSpec> nodes;
  // Where the coordinator is worn: on the pelvis' back, 10 cm behind the
  // mid-hip point.
  Placement coordinator{Segment::kPelvis, Eigen::Vector3d(-0.10, 0, 0.05)};
  // Knee error is measured after this time (fusion settled, walking).
  double kneeFromSeconds = 5.0;
  // When set, the host link is written there as a .bsnrec (host time =
  // virtual time), as `bsn record` would write it.
  std::string recordPath;
};

}  // namespace bsn::sim
