// Scenario files: what `bsn sim` runs, read from TOML (docs/scenarios.md
// lists every key). Parsing is strict: an unknown key, a value of the wrong
// type or out of range is a ScenarioError naming the key and the line (or
// the --set override it came from). Presets are embedded in the library.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bsn/sim/body/motion_script.hpp"

namespace bsn::sim {

// Thrown for any problem in a scenario text or an override.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// [channel_model]
struct ChannelModelConfig {
  // "log-distance-fixed" (PL(d0) given, no Friis term), "log-distance"
  // (PL(d0) = Friis), "free-space", "on-body-cm3".
  std::string model = "log-distance-fixed";
  double exponent = 3.0;
  double referenceLossDb = 46.68;  // log-distance-fixed only
  double referenceDistanceM = 1.0;
  double shadowingSigmaDb = 0.0;
  double noiseFloorDbm = -107.0;
  double sensitivityDbm = -106.58;
  int ccaThresholdDbm = -75;
};

// [coordinator]
struct CoordinatorConfig {
  Vec3 position;
  int channel = 11;
  int txPowerDbm = 0;
};

// [[interference]]
struct InterferenceConfig {
  std::string kind = "wifi";
  Vec3 position;
  double centreMhz = 2437.0;
  double bandwidthMhz = 20.0;
  double powerDbm = 15.0;
  double dutyCycle = 0.3;
  int burstUs = 1500;
  double start = 0.0;  // s
};

enum class FaultKind : uint8_t { kBlackout, kNodeReboot, kCoordinatorRestart };

// [[fault]]
struct FaultConfig {
  FaultKind kind = FaultKind::kBlackout;
  double at = 0.0;        // s
  double duration = 0.0;  // s (blackout: link cut; restart/reboot: time off)
  int node = 0;           // 1-based end device (blackout, node_reboot)
};

// The star (plain MAC) scenario; top-level keys so that `--set nodes=24`
// works as written in the issue.
struct StarConfig {
  int nodes = 8;
  double distance = 5.0;  // m, radius of the circle
  int payload = 20;       // MAC payload octets
  double rate = 10.0;     // frames per second per node
  int txPowerDbm = 0;
  bool rxOffWhenIdle = false;
  double crystalPpm = 0.0;  // per-node clock error bound: period scaled by 1 + U(-ppm, ppm) 1e-6
  // s after the duration, with no new samples, for frames in flight and in
  // the MAC queues to finish (their delivery counts). The worst case of one
  // frame with the default PIB is well under 0.5 s.
  double drain = 0.5;
  // MAC security level of every frame (plain_mac_security.hpp names):
  // secure by default, "none" sends in clear.
  std::string security = "enc-mic-32";
};

// [[nodes]] of a body scenario: one MARG node strapped to a segment.
struct BodyNodeConfig {
  std::string label;
  std::string segment;  // a body segment name (body_model.hpp)
  Vec3 offset;          // m, in the segment frame from its proximal joint
  std::optional<int> txPowerDbm;  // unset: the scenario's tx_power_dbm
  int rate = 0;                   // Hz; 0: the scenario's rate
  std::string stream = "orientation";  // orientation | raw | both
  std::string fusion = "robust";       // dcm | madgwick | robust
  double crystalPpm = 0.0;  // node clock error, |ppm| <= kMaxCrystalPpm (crystal_clock.hpp)
  bool rxOffWhenIdle = false;
  int line = 0;  // where the table starts (error messages)
};

// The body scenario ("scenario = \"body\""): a coordinator and MARG nodes
// worn on the body model, moved by the motion script.
struct BodyScenarioConfig {
  int rate = 50;         // Hz, every node unless it sets its own
  int txPowerDbm = 0;    // coordinator and nodes
  double heightM = 1.75; // [body] height_m
  double measureFrom = 5.0;  // s: orientation and knee errors from here on
  // "nonbeacon" (unslotted CSMA-CA) or "bsn" (beacon-enabled PAN, samples
  // in BSN schedule slots: docs/streaming.md, "Wiring into the body network").
  std::string macMode = "nonbeacon";
  std::string coordinatorSegment = "pelvis";
  Vec3 coordinatorOffset{-0.10, 0.0, 0.05};
  std::vector<BodyNodeConfig> nodes;
  MotionScript motion;
  // [coordinator] channels = [...] or channel = "auto": the channels the
  // coordinator may form on (it picks the quietest, ZigBee formation) and
  // the nodes scan. 0: the one channel of coordinator.channel.
  uint32_t channelMask = 0;
  // [channel_model] given: Scenario::channel (body defaults: on-body CM3
  // with the body radios' receiver); absent: the on-body model as before.
  bool hasChannelModel = false;
};

struct Scenario {
  std::string name;
  std::string kind = "star";  // "star" (plain MAC) or "body"
  std::string description;
  double duration = 10.0;  // s
  uint64_t seed = 1;
  ChannelModelConfig channel;
  CoordinatorConfig coordinator;
  StarConfig star;   // kind "star"
  BodyScenarioConfig body;  // kind "body"
  std::vector<InterferenceConfig> interference;
  std::vector<FaultConfig> faults;
};

// Parses aText (TOML) with aOverrides ("key=value", dotted keys into
// tables, the value in TOML syntax or a bare string) applied on top.
// aSourceName names the text in error messages.
Scenario ParseScenario(const std::string& aText, const std::string& aSourceName,
                       const std::vector<std::string>& aOverrides = {});

// Embedded presets.
struct PresetInfo {
  const char* name;
  const char* description;
  const char* text;
};
const std::vector<PresetInfo>& Presets();
// The preset's text, or nullptr.
const char* FindPreset(const std::string& aName);

// A preset name or a path to a .toml file.
Scenario LoadScenario(const std::string& aNameOrPath, const std::vector<std::string>& aOverrides = {});

}  // namespace bsn::sim
