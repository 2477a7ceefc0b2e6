// What a body-network run is made of: the body, its motion, the nodes on it
// and the network settings. Filled by LowerBody7Preset() or from a body
// scenario and run by RunBodyNetwork (body_network.hpp; faults, pcap and
// progress travel in its BodyRunOptions). Host only.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bsn/mac/beacon/bsn_admission.hpp"
#include "bsn/node/fusion/fusion_types.hpp"
#include "bsn/sim/body/body_model.hpp"
#include "bsn/sim/body/motion_script.hpp"
#include "bsn/sim/scenario.hpp"

namespace bsn::sim {

// What a node streams (bsn.StreamMode of the application profile).
enum class BodyStreamMode : uint8_t { kOrientation, kRaw, kBoth };

// How the network shares the channel: a nonbeacon PAN (unslotted CSMA-CA,
// every frame by APS) or a beacon-enabled PAN with the BSN streaming
// schedule (docs/streaming.md, "Wiring into the body network"): nodes join
// and talk in the CAP, orientation samples go in their BSN slots.
enum class BodyMacMode : uint8_t { kNonbeacon, kBsn };

inline mac::BsnScheduleConfig MakeBodyBsnSchedule() {
  mac::BsnScheduleConfig schedule;
  schedule.superframeOrder = 1;
  schedule.secured = true;  // CCM* ENC-MIC-32 under the network key (docs/streaming.md)
  return schedule;
}

struct BodyNodeSpec {
  std::string label;
  Placement placement;
  uint16_t rateHz = 0;                // 0: BodyNetworkConfig::rateHz
  std::optional<int8_t> txPowerDbm;   // unset: BodyNetworkConfig::txPowerDbm
  BodyStreamMode streamMode = BodyStreamMode::kOrientation;
  node::FusionAlgorithm algorithm = node::FusionAlgorithm::kRobust;
  bool rxOffWhenIdle = false;
  // The node's crystal error (NodeDeviceConfig::crystalPpm): its sample
  // period and sample stamps run on a clock (1 + ppm 1e-6) fast.
  double crystalPpm = 0.0;
};

struct BodyNetworkConfig {
  uint64_t seed = 1;
  double seconds = 30.0;
  // Without a motion script: standing still (the pose at walking time 0)
  // for standSeconds, then walking with `walk`.
  double standSeconds = 3.0;
  WalkParams walk;
  // The motion script; when not empty it drives the body from time 0 and
  // standSeconds must be 0 (the script has its own stand steps). See
  // MakeBodyModel().
  MotionScript motion;
  uint16_t rateHz = 50;
  uint8_t channel = 15;
  // The channels the coordinator may form on (bit k = channel k; it picks
  // the quietest by ED scan) and the nodes scan for it. 0: only `channel`.
  uint32_t channelMask = 0;
  // The propagation model and receiver parameters; unset: the on-body CM3
  // model with SimRadioConfig's receiver defaults.
  std::optional<ChannelModelConfig> channelModel;
  int8_t txPowerDbm = 0;
  BodyDimensions body;
  std::vector<BodyNodeSpec> nodes;
  // Where the coordinator is worn: on the pelvis' back, 10 cm behind the
  // mid-hip point.
  Placement coordinator{Segment::kPelvis, Eigen::Vector3d(-0.10, 0, 0.05)};
  // Knee error is measured after this time (fusion settled, walking).
  double kneeFromSeconds = 5.0;
  BodyMacMode macMode = BodyMacMode::kNonbeacon;
  // The schedule of mac_mode bsn: BO 2 (61.44 ms), 2 retransmission slots,
  // secured slot frames, and SO 1, a 15.36 ms CAP (final CAP slot 7):
  // joins, network keys and the nodes' reports share it (with SO 0's
  // 7.68 ms CAP a coordinator's queue of key frames outlasted the nodes'
  // association waits); the slot area still holds 24 slots at 50 Hz.
  mac::BsnScheduleConfig bsnSchedule = MakeBodyBsnSchedule();
  // When set, the host link is written there as a .bsnrec (host time =
  // virtual time), as `bsn record` would write it.
  std::string recordPath;
};

// The body model of a run: BodyModel(body, motion) with a motion script,
// else the walking BodyModel(body, walk) (the caller shifts time by
// standSeconds).
BodyModel MakeBodyModel(const BodyNetworkConfig& aConfig);

}  // namespace bsn::sim
