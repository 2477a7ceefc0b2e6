// The presets embedded in the binary, listed by `bsn sim --list`. Each is a
// complete scenario file in the syntax of docs/scenarios.md.
#include "bsn/sim/scenario.hpp"

#include <string>

namespace bsn::sim {

namespace {

// The plain-MAC comparison scenario of issue 8 (the configuration ns-3's
// lr-wpan examples use): log-distance loss with exponent 3 and 46.68 dB at
// 1 m (ns-3 LogDistancePropagationLossModel's reference loss), noise floor
// -107 dBm, detection at ns-3's default -106.58 dBm rx sensitivity.
constexpr const char kStar[] = R"toml(
name = "star"
description = "N end devices on a circle around the coordinator, plain MAC data frames with ACK"
scenario = "star"
duration = 10.0
seed = 1
nodes = 8
distance = 5.0
payload = 20
rate = 10.0
tx_power_dbm = 0

[channel_model]
model = "log-distance-fixed"
exponent = 3.0
reference_loss_db = 46.68
reference_distance_m = 1.0
shadowing_sigma_db = 0.0
noise_floor_dbm = -107.0
sensitivity_dbm = -106.58

[coordinator]
position = [0.0, 0.0, 0.0]
channel = 11
tx_power_dbm = 0
)toml";

// One device at the edge of range of the star channel: at 97 m the SNR is
// 0 - (46.68 + 59.6) + 107 = 0.7 dB, 0.3 dB above the detection threshold
// (-106.58 dBm), where the Annex E PER of the 31-octet PSDU is about 1 %.
constexpr const char kRange[] = R"toml(
name = "range"
description = "one end device 97 m from the coordinator, at the edge of the star channel's range"
scenario = "star"
duration = 20.0
seed = 1
nodes = 1
distance = 97.0
payload = 20
rate = 20.0
tx_power_dbm = 0

[channel_model]
model = "log-distance-fixed"
exponent = 3.0
reference_loss_db = 46.68
noise_floor_dbm = -107.0
sensitivity_dbm = -106.58

[coordinator]
channel = 11
)toml";


// The body scenarios, assembled from pieces below: the coordinator on the
// pelvis' back (10 cm behind the mid-hip point), nodes 5 cm in front of
// their segment (mid-thigh and mid-shank for the legs), lateral on the
// arms, on the sternum and the forehead. Offsets are for the default
// 1.75 m body.
constexpr const char kBodyNetwork[] = R"toml(scenario = "body"
seed = 1
rate = 50
tx_power_dbm = 0
measure_from = 5.0

[body]
height_m = 1.75

[coordinator]
channel = 15
segment = "pelvis"
offset = [-0.10, 0.0, 0.05]

[[nodes]]
label = "pelvis"
segment = "pelvis"
offset = [0.050, 0.000, 0.000]
)toml";

constexpr const char kLegNodes[] = R"toml(
[[nodes]]
label = "thigh_l"
segment = "left_thigh"
offset = [0.050, 0.000, -0.214]

[[nodes]]
label = "thigh_r"
segment = "right_thigh"
offset = [0.050, 0.000, -0.214]

[[nodes]]
label = "shank_l"
segment = "left_shank"
offset = [0.050, 0.000, -0.215]

[[nodes]]
label = "shank_r"
segment = "right_shank"
offset = [0.050, 0.000, -0.215]

[[nodes]]
label = "foot_l"
segment = "left_foot"
offset = [0.050, 0.000, 0.000]

[[nodes]]
label = "foot_r"
segment = "right_foot"
offset = [0.050, 0.000, 0.000]
)toml";

constexpr const char kUpperNodes[] = R"toml(
[[nodes]]
label = "trunk"
segment = "trunk"
offset = [0.100, 0.000, 0.300]

[[nodes]]
label = "head"
segment = "head"
offset = [0.090, 0.000, 0.100]

[[nodes]]
label = "upper_arm_l"
segment = "left_upper_arm"
offset = [0.000, 0.050, -0.160]

[[nodes]]
label = "upper_arm_r"
segment = "right_upper_arm"
offset = [0.000, -0.050, -0.160]

[[nodes]]
label = "forearm_l"
segment = "left_forearm"
offset = [0.000, 0.040, -0.180]

[[nodes]]
label = "forearm_r"
segment = "right_forearm"
offset = [0.000, -0.040, -0.180]

[[nodes]]
label = "hand_l"
segment = "left_hand"
offset = [0.030, 0.000, -0.050]

[[nodes]]
label = "hand_r"
segment = "right_hand"
offset = [0.030, 0.000, -0.050]
)toml";

constexpr const char kStandThenWalk[] = R"toml(
[[motion.steps]]
kind = "stand"
duration = 3.0

[[motion.steps]]
kind = "walk"
)toml";

// Standing, then rising from a chair, then standing to the end.
constexpr const char kSitToStandToEnd[] = R"toml(
[[motion.steps]]
kind = "stand"
duration = 2.0

[[motion.steps]]
kind = "sit_to_stand"
sit_seconds = 3.0
rise_seconds = 2.0

[[motion.steps]]
kind = "stand"
)toml";

std::string LowerBody7() {
  return std::string("name = \"lower-body-7\"\nduration = 30.0\n") + kBodyNetwork + kLegNodes + kStandThenWalk +
         "cadence = 110.0\nspeed = 1.3\n";
}

std::string UpperBody() {
  return std::string("name = \"upper-body\"\nduration = 30.0\n") + kBodyNetwork + kUpperNodes + kStandThenWalk +
         "duration = 15.0\ncadence = 110.0\nspeed = 1.3\n" + kSitToStandToEnd;
}

std::string FullBody15() {
  return std::string("name = \"full-body-15\"\nduration = 40.0\n") + kBodyNetwork + kUpperNodes + kLegNodes +
         kStandThenWalk + "duration = 12.0\ncadence = 110.0\nspeed = 1.3\n" + R"toml(
[[motion.steps]]
kind = "stand"
duration = 2.0

[[motion.steps]]
kind = "stairs"
stairs = 10
cadence = 90.0
step_height = 0.17
step_depth = 0.28
)toml" + kSitToStandToEnd;
}

// The seed's goniometer protocol (DESIGN.md, seed 4.3): 5 s static, then a
// step every 10 s: roll and yaw in 20 deg steps to 180 deg, pitch in 10 deg
// steps to 90 deg; at 100 Hz each step holds 1000 samples. The seed
// repeated it 5 times (--set motion.steps.N.repetitions=5).
constexpr const char kGoniometer[] = R"toml(
name = "goniometer"
duration = 305.0
scenario = "body"
seed = 1
rate = 100
tx_power_dbm = 0
measure_from = 5.0

[coordinator]
channel = 15
segment = "pelvis"
offset = [-0.10, 0.0, 0.05]

[[nodes]]
label = "imu"
segment = "pelvis"
offset = [0.0, 0.0, 0.0]

[[motion.steps]]
kind = "stand"
duration = 5.0

[[motion.steps]]
kind = "goniometer"
axis = "roll"
step_deg = 20.0
max_deg = 180.0
hold = 10.0

[[motion.steps]]
kind = "goniometer"
axis = "pitch"
step_deg = 10.0
max_deg = 90.0
hold = 10.0

[[motion.steps]]
kind = "goniometer"
axis = "yaw"
step_deg = 20.0
max_deg = 180.0
hold = 10.0
)toml";

}  // namespace

const std::vector<PresetInfo>& Presets() {
  static const std::string kLowerBody7 = LowerBody7();
  static const std::string kUpperBody = UpperBody();
  static const std::string kFullBody15 = FullBody15();
  static const std::vector<PresetInfo> kPresets{
      {"star", "N end devices on a circle, plain MAC + ACK, ns-3 lr-wpan comparison channel", kStar},
      {"range", "one end device at the edge of range (97 m, PER ~1 %), plain MAC + ACK", kRange},
      {"lower-body-7", "pelvis, thighs, shanks, feet walking: coordinator + 7 MARG nodes decoded by the host SDK",
       kLowerBody7.c_str()},
      {"upper-body", "pelvis, trunk, head, arms (9 nodes): walking with arm swing, sit-to-stand", kUpperBody.c_str()},
      {"full-body-15", "every segment (15 nodes): walking, stairs, sit-to-stand", kFullBody15.c_str()},
      {"goniometer", "one node on the goniometer: the seed's roll/pitch/yaw step protocol at 100 Hz", kGoniometer},
  };
  return kPresets;
}

const char* FindPreset(const std::string& aName) {
  for (const PresetInfo& info : Presets()) {
    if (aName == info.name) return info.text;
  }
  return nullptr;
}

}  // namespace bsn::sim
