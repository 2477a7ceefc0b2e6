// Strict TOML scenario reader: every key is consumed by a typed read with
// its range; whatever is left over is an unknown key. Messages name the key
// and its line so a user can fix the file without guessing.
#include "bsn/sim/scenario.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "bsn/mac/security/security_config.hpp"
#include "bsn/phy/propagation.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/body/body_model.hpp"
#include "bsn/sim/crystal_clock.hpp"
#include "bsn/sim/plain_mac_security.hpp"

namespace bsn::sim {

namespace {

struct Context {
  std::string sourceName;
  std::map<std::string, std::string> overrides;  // key path -> "--set k=v"
};

[[noreturn]] void Fail(const Context& aContext, const std::string& aKey, const toml::node* aNode,
                       const std::string& aMessage) {
  std::ostringstream out;
  const auto it = aContext.overrides.find(aKey);
  if (it != aContext.overrides.end()) {
    out << it->second;
  } else {
    out << aContext.sourceName;
    if (aNode != nullptr && aNode->source().begin.line > 0) out << ":" << aNode->source().begin.line;
  }
  out << ": key '" << aKey << "': " << aMessage;
  throw ScenarioError(out.str());
}

// Reads the keys of one table, remembering which were consumed.
class TableReader {
 public:
  TableReader(const toml::table& aTable, std::string aPrefix, const Context& aContext)
      : mTable(aTable), mPrefix(std::move(aPrefix)), mContext(aContext) {}

  std::string Path(const std::string& aKey) const { return mPrefix.empty() ? aKey : mPrefix + "." + aKey; }

  const toml::node* Take(const std::string& aKey) {
    mUsed.insert(aKey);
    return mTable.get(aKey);
  }

  void Number(const std::string& aKey, double aMin, double aMax, double& aOut) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return;
    if (!node->is_number()) Fail(mContext, Path(aKey), node, "expected a number");
    const double value = node->value<double>().value_or(0.0);
    if (!(value >= aMin && value <= aMax) || !std::isfinite(value)) {
      std::ostringstream range;
      range << value << " is out of range [" << aMin << ", " << aMax << "]";
      Fail(mContext, Path(aKey), node, range.str());
    }
    aOut = value;
  }

  void Integer(const std::string& aKey, int64_t aMin, int64_t aMax, int64_t& aOut) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return;
    if (!node->is_integer()) Fail(mContext, Path(aKey), node, "expected an integer");
    const int64_t value = node->value<int64_t>().value_or(0);
    if (value < aMin || value > aMax) {
      std::ostringstream range;
      range << value << " is out of range [" << aMin << ", " << aMax << "]";
      Fail(mContext, Path(aKey), node, range.str());
    }
    aOut = value;
  }

  void Integer(const std::string& aKey, int aMin, int aMax, int& aOut) {
    int64_t value = aOut;
    Integer(aKey, static_cast<int64_t>(aMin), static_cast<int64_t>(aMax), value);
    aOut = static_cast<int>(value);
  }

  void Bool(const std::string& aKey, bool& aOut) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return;
    if (!node->is_boolean()) Fail(mContext, Path(aKey), node, "expected true or false");
    aOut = node->value<bool>().value_or(false);
  }

  void String(const std::string& aKey, std::string& aOut) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return;
    if (!node->is_string()) Fail(mContext, Path(aKey), node, "expected a string");
    aOut = node->value<std::string>().value_or("");
  }

  void Choice(const std::string& aKey, const std::vector<std::string>& aChoices, std::string& aOut) {
    std::string value = aOut;
    String(aKey, value);
    for (const std::string& choice : aChoices) {
      if (choice == value) {
        aOut = value;
        return;
      }
    }
    std::string list;
    for (const std::string& choice : aChoices) list += (list.empty() ? "" : ", ") + choice;
    Fail(mContext, Path(aKey), mTable.get(aKey), "'" + value + "' is not one of: " + list);
  }

  void Position(const std::string& aKey, Vec3& aOut) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return;
    const toml::array* array = node->as_array();
    if (array == nullptr || array->size() != 3) Fail(mContext, Path(aKey), node, "expected [x, y, z] in metres");
    double xyz[3];
    for (size_t i = 0; i < 3; ++i) {
      const toml::node& element = *array->get(i);
      if (!element.is_number()) Fail(mContext, Path(aKey), node, "expected [x, y, z] in metres");
      xyz[i] = element.value<double>().value_or(0.0);
      if (!(std::fabs(xyz[i]) <= 1e4)) Fail(mContext, Path(aKey), node, "coordinate out of range [-10000, 10000] m");
    }
    aOut = Vec3{xyz[0], xyz[1], xyz[2]};
  }

  const toml::table* Table(const std::string& aKey) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return nullptr;
    if (!node->is_table()) Fail(mContext, Path(aKey), node, "expected a table [" + Path(aKey) + "]");
    return node->as_table();
  }

  const toml::array* TableArray(const std::string& aKey) {
    const toml::node* node = Take(aKey);
    if (node == nullptr) return nullptr;
    if (!node->is_array_of_tables()) Fail(mContext, Path(aKey), node, "expected tables [[" + Path(aKey) + "]]");
    return node->as_array();
  }

  // Every key not read is unknown.
  void Finish() const {
    for (auto&& [key, value] : mTable) {
      const std::string name(key.str());
      if (mUsed.count(name) == 0) Fail(mContext, Path(name), &value, "unknown key");
    }
  }

 private:
  const toml::table& mTable;
  std::string mPrefix;
  const Context& mContext;
  std::set<std::string> mUsed;
};

void ApplyOverride(toml::table& aRoot, const std::string& aOverride, Context& aContext) {
  const size_t equals = aOverride.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError("--set " + aOverride + ": expected KEY=VALUE");
  }
  const std::string key = aOverride.substr(0, equals);
  const std::string value = aOverride.substr(equals + 1);
  aContext.overrides[key] = "--set " + aOverride;

  toml::table* table = &aRoot;
  size_t start = 0;
  for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    const std::string part = key.substr(start, dot - start);
    toml::node* node = table->get(part);
    if (node == nullptr) {
      table->insert_or_assign(part, toml::table{});
      node = table->get(part);
    }
    // nodes.3.rate: the 3rd [[nodes]] table (1-based, as fault.node).
    if (node->is_array_of_tables()) {
      toml::array& array = *node->as_array();
      const size_t next = key.find('.', dot + 1);
      const std::string index = key.substr(dot + 1, next == std::string::npos ? std::string::npos : next - dot - 1);
      char* end = nullptr;
      const long number = std::strtol(index.c_str(), &end, 10);
      if (next == std::string::npos || index.empty() || *end != '\0' || number < 1 ||
          static_cast<size_t>(number) > array.size()) {
        throw ScenarioError("--set " + aOverride + ": '" + key.substr(0, dot) + "' has " +
                            std::to_string(array.size()) + " tables; expected " + key.substr(0, dot) +
                            ".N.KEY=VALUE with N in 1.." + std::to_string(array.size()));
      }
      table = array.get(static_cast<size_t>(number - 1))->as_table();
      dot = next;
      start = dot + 1;
      continue;
    }
    if (!node->is_table()) {
      throw ScenarioError("--set " + aOverride + ": key '" + key.substr(0, dot) + "' is not a table");
    }
    table = node->as_table();
    start = dot + 1;
  }
  const std::string last = key.substr(start);
  // The value in TOML syntax (number, bool, quoted string, array); anything
  // else is taken as a bare string (--set channel_model.model=free-space).
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    table->insert_or_assign(last, value);
    return;
  }
  const toml::node& node = *parsed.get("v");
  if (node.is_integer()) {
    table->insert_or_assign(last, node.value<int64_t>().value_or(0));
  } else if (node.is_floating_point()) {
    table->insert_or_assign(last, node.value<double>().value_or(0.0));
  } else if (node.is_boolean()) {
    table->insert_or_assign(last, node.value<bool>().value_or(false));
  } else if (node.is_string()) {
    table->insert_or_assign(last, node.value<std::string>().value_or(""));
  } else if (node.is_array()) {
    table->insert_or_assign(last, *node.as_array());
  } else {
    table->insert_or_assign(last, value);
  }
}

constexpr uint32_t kAllChannelsMask = 0x07fff800;  // channels 11..26

const std::vector<std::string> kModels{"log-distance-fixed", "log-distance", "free-space", "on-body-cm3"};

void ReadChannelModel(TableReader& aReader, ChannelModelConfig& aOut) {
  aReader.Choice("model", kModels, aOut.model);
  aReader.Number("exponent", 1.0, 6.0, aOut.exponent);
  aReader.Number("reference_loss_db", 0.0, 120.0, aOut.referenceLossDb);
  aReader.Number("reference_distance_m", 0.01, 100.0, aOut.referenceDistanceM);
  aReader.Number("shadowing_sigma_db", 0.0, 20.0, aOut.shadowingSigmaDb);
  aReader.Number("noise_floor_dbm", -130.0, -60.0, aOut.noiseFloorDbm);
  aReader.Number("sensitivity_dbm", -130.0, -60.0, aOut.sensitivityDbm);
  // 802.15.4-2006 6.9.9: at most 10 dB above the -85 dBm reference sensitivity.
  aReader.Integer("cca_threshold_dbm", -100, -75, aOut.ccaThresholdDbm);
  aReader.Finish();
}

void ReadCoordinator(TableReader& aReader, CoordinatorConfig& aOut) {
  aReader.Position("position", aOut.position);
  // 2.4 GHz O-QPSK channel page 0: channels 11-26 (802.15.4-2006 6.1.2).
  aReader.Integer("channel", 11, 26, aOut.channel);
  aReader.Integer("tx_power_dbm", -30, 10, aOut.txPowerDbm);
  aReader.Finish();
}

InterferenceConfig ReadInterference(TableReader& aReader) {
  InterferenceConfig out;
  aReader.Choice("kind", {"wifi"}, out.kind);
  aReader.Position("position", out.position);
  aReader.Number("centre_mhz", 2400.0, 2500.0, out.centreMhz);
  aReader.Number("bandwidth_mhz", 1.0, 40.0, out.bandwidthMhz);
  aReader.Number("power_dbm", -30.0, 30.0, out.powerDbm);
  aReader.Number("duty_cycle", 0.001, 1.0, out.dutyCycle);
  aReader.Integer("burst_us", 10, 100000, out.burstUs);
  aReader.Number("start", 0.0, 1e6, out.start);
  aReader.Finish();
  return out;
}

FaultConfig ReadFault(TableReader& aReader, const Context& aContext, int aNodes) {
  FaultConfig out;
  std::string kind = "blackout";
  aReader.Choice("kind", {"blackout", "node_reboot", "coordinator_restart"}, kind);
  out.kind = kind == "blackout" ? FaultKind::kBlackout
             : kind == "node_reboot" ? FaultKind::kNodeReboot
                                     : FaultKind::kCoordinatorRestart;
  aReader.Number("at", 0.0, 1e6, out.at);
  aReader.Number("duration", 0.0, 1e6, out.duration);
  aReader.Integer("node", 0, 1000, out.node);
  if (out.kind != FaultKind::kCoordinatorRestart && (out.node < 1 || out.node > aNodes)) {
    Fail(aContext, aReader.Path("node"), aReader.Take("node"),
         "a " + kind + " fault needs node = 1.." + std::to_string(aNodes));
  }
  aReader.Finish();
  return out;
}


// An offset on a segment: [x, y, z] within 2 m of its joint.
void ReadOffset(TableReader& aReader, const Context& aContext, const std::string& aKey, Vec3& aOut) {
  aReader.Position(aKey, aOut);
  if (std::fabs(aOut.x) > 2.0 || std::fabs(aOut.y) > 2.0 || std::fabs(aOut.z) > 2.0) {
    Fail(aContext, aReader.Path(aKey), aReader.Take(aKey), "offset out of range [-2, 2] m on each axis");
  }
}

void ReadSegment(TableReader& aReader, const Context& aContext, std::string& aOut) {
  aReader.String("segment", aOut);
  Segment segment;
  if (!ParseSegment(aOut.c_str(), segment)) {
    std::string names;
    for (int i = 0; i < kSegmentCount; ++i) names += (i ? ", " : "") + std::string(SegmentName(static_cast<Segment>(i)));
    Fail(aContext, aReader.Path("segment"), aReader.Take("segment"),
         "'" + aOut + "' is not a body segment (" + names + ")");
  }
}

BodyNodeConfig ReadBodyNode(TableReader& aReader, const Context& aContext, const toml::node& aTable) {
  BodyNodeConfig out;
  out.line = static_cast<int>(aTable.source().begin.line);
  aReader.String("label", out.label);
  // NodeAppSettings keeps 15 characters of a label (bsn.NodeInfo.label).
  if (out.label.empty() || out.label.size() > 15) {
    Fail(aContext, aReader.Path("label"), aReader.Take("label") ? aReader.Take("label") : &aTable,
         "every node needs a label of 1..15 characters");
  }
  if (aReader.Take("segment") == nullptr) Fail(aContext, aReader.Path("segment"), &aTable, "every node needs a segment");
  ReadSegment(aReader, aContext, out.segment);
  ReadOffset(aReader, aContext, "offset", out.offset);
  if (aReader.Take("tx_power_dbm") != nullptr) {
    int power = 0;
    aReader.Integer("tx_power_dbm", -30, 10, power);
    out.txPowerDbm = power;
  }
  // bsn.SetRate accepts 10..200 Hz (node_app.hpp).
  aReader.Integer("rate", 10, 200, out.rate);
  aReader.Choice("stream", {"orientation", "raw", "both"}, out.stream);
  aReader.Choice("fusion", {"dcm", "madgwick", "robust"}, out.fusion);
  aReader.Number("crystal_ppm", -kMaxCrystalPpm, kMaxCrystalPpm, out.crystalPpm);
  aReader.Bool("rx_off_when_idle", out.rxOffWhenIdle);
  aReader.Finish();
  return out;
}

// One [[motion.steps]] table; only the keys of its kind are read, so a key
// of another kind is reported as unknown.
MotionStep ReadMotionStep(TableReader& aReader, const Context& aContext, const toml::node& aTable, bool aLast) {
  MotionStep out;
  std::string kind;
  aReader.String("kind", kind);
  if (!ParseMotionKind(kind, out.kind)) {
    Fail(aContext, aReader.Path("kind"), aReader.Take("kind") ? aReader.Take("kind") : &aTable,
         "'" + kind + "' is not one of: stand, walk, stairs, sit_to_stand, goniometer, calibration");
  }
  switch (out.kind) {
    case MotionKind::kStand:
    case MotionKind::kWalk:
      aReader.Number("duration", 0.1, 1e6, out.durationS);
      if (out.durationS <= 0.0 && !aLast) {
        Fail(aContext, aReader.Path("duration"), &aTable, "a " + kind + " step before the last needs a duration");
      }
      if (out.kind == MotionKind::kWalk) {
        // Adult walking cadences ~40-200 steps/min, speeds up to ~2.5 m/s.
        aReader.Number("cadence", 40.0, 200.0, out.cadenceStepsPerMin);
        aReader.Number("speed", 0.0, 3.0, out.speedMps);
      }
      break;
    case MotionKind::kStairs:
      aReader.Integer("stairs", 1, 500, out.stairs);
      out.cadenceStepsPerMin = 90.0;  // stair ascent is slower than level walking
      aReader.Number("cadence", 40.0, 200.0, out.cadenceStepsPerMin);
      aReader.Number("step_height", 0.05, 0.30, out.stepHeightM);
      aReader.Number("step_depth", 0.15, 0.60, out.stepDepthM);
      break;
    case MotionKind::kSitToStand:
      aReader.Number("sit_seconds", 0.5, 600.0, out.sitSeconds);
      aReader.Number("rise_seconds", 0.5, 10.0, out.riseSeconds);
      break;
    case MotionKind::kGoniometer: {
      std::string axis = "roll";
      aReader.Choice("axis", {"roll", "pitch", "yaw"}, axis);
      out.axis = axis == "roll" ? RotationAxis::kRoll : axis == "pitch" ? RotationAxis::kPitch : RotationAxis::kYaw;
      aReader.Number("step_deg", 1.0, 180.0, out.stepDeg);
      aReader.Number("max_deg", 0.0, 360.0, out.maxDeg);
      aReader.Number("hold", 0.5, 600.0, out.holdSeconds);
      aReader.Number("transition", 0.05, 60.0, out.transitionSeconds);
      aReader.Integer("repetitions", 1, 100, out.repetitions);
      if (out.maxDeg < out.stepDeg) Fail(aContext, aReader.Path("max_deg"), aReader.Take("max_deg"), "must be >= step_deg");
      if (out.transitionSeconds >= out.holdSeconds) {
        Fail(aContext, aReader.Path("transition"), aReader.Take("transition"), "must be shorter than hold");
      }
      break;
    }
    case MotionKind::kCalibration:
      aReader.Integer("rotations", 1, 1000, out.rotations);
      out.holdSeconds = 2.0;
      aReader.Number("hold", 0.5, 600.0, out.holdSeconds);
      aReader.Number("transition", 0.05, 60.0, out.transitionSeconds);
      break;
  }
  aReader.Finish();
  return out;
}

void ReadFaultsAndInterference(TableReader& aTop, const Context& aContext, int aNodes, Scenario& aScenario) {
  if (const toml::array* array = aTop.TableArray("interference")) {
    for (size_t i = 0; i < array->size(); ++i) {
      TableReader reader(*array->get(i)->as_table(), "interference[" + std::to_string(i) + "]", aContext);
      aScenario.interference.push_back(ReadInterference(reader));
    }
  }
  if (const toml::array* array = aTop.TableArray("fault")) {
    for (size_t i = 0; i < array->size(); ++i) {
      TableReader reader(*array->get(i)->as_table(), "fault[" + std::to_string(i) + "]", aContext);
      aScenario.faults.push_back(ReadFault(reader, aContext, aNodes));
    }
  }
}

// What a body scenario's [channel_model] starts from: the on-body model
// and receiver the body network uses without one.
ChannelModelConfig BodyChannelDefaults() {
  const phy::SimRadioConfig radio;
  ChannelModelConfig out;
  out.model = "on-body-cm3";
  out.shadowingSigmaDb = phy::OnBodyCm3Params{}.sigmaDb;
  // -174 dBm/Hz + 10 log10(2 MHz) + noise figure (sim_radio.hpp).
  out.noiseFloorDbm = -174.0 + 10.0 * std::log10(2e6) + radio.noiseFigureDb;
  out.sensitivityDbm = radio.sensitivityDbm;
  out.ccaThresholdDbm = radio.ccaThresholdDbm;
  return out;
}

// coordinator.channels = [N, ...]: each a channel 11..26, once.
void ReadChannelList(TableReader& aReader, const Context& aContext, const toml::node* aChannels, uint32_t& aMask) {
  const toml::node* channels = aChannels;
  const toml::array* array = channels->as_array();
  if (array == nullptr || array->empty()) {
    Fail(aContext, aReader.Path("channels"), channels, "expected a list of channels 11..26, e.g. [15, 20, 25]");
  }
  aMask = 0;
  for (const toml::node& element : *array) {
    const int64_t value = element.value<int64_t>().value_or(0);
    // 2.4 GHz O-QPSK channel page 0: channels 11-26 (802.15.4-2006 6.1.2).
    if (!element.is_integer() || value < 11 || value > 26) {
      Fail(aContext, aReader.Path("channels"), channels, "every entry must be a channel 11..26");
    }
    const uint32_t bit = 1u << static_cast<unsigned>(value);
    if (aMask & bit) {
      Fail(aContext, aReader.Path("channels"), channels, "channel " + std::to_string(value) + " is listed twice");
    }
    aMask |= bit;
  }
}

// coordinator.channel = N | "auto" (every channel 11..26), or
// coordinator.channels = [N, ...]: the formation channel mask. channels,
// when given, replaces channel (so --set coordinator.channels=[15,20] works
// on a preset that names one channel).
void ReadBodyChannels(TableReader& aReader, const Context& aContext, int& aChannel, uint32_t& aMask) {
  const toml::node* channel = aReader.Take("channel");
  const toml::node* channels = aReader.Take("channels");
  if (channel != nullptr && channel->is_string()) {
    if (channel->value<std::string>().value_or("") != "auto") {
      Fail(aContext, aReader.Path("channel"), channel, "expected a channel 11..26 or \"auto\"");
    }
    aMask = kAllChannelsMask;
  } else if (channel != nullptr) {
    aReader.Integer("channel", 11, 26, aChannel);
  }
  if (channels != nullptr) ReadChannelList(aReader, aContext, channels, aMask);
  if (aMask == 0) return;
  for (aChannel = 11; (aMask & (1u << aChannel)) == 0; ++aChannel) {
  }
}

void ReadBody(TableReader& aTop, const Context& aContext, Scenario& aScenario) {
  BodyScenarioConfig& body = aScenario.body;
  aScenario.coordinator.channel = 15;
  aTop.Integer("rate", 10, 200, body.rate);
  aTop.Integer("tx_power_dbm", -30, 10, body.txPowerDbm);
  aTop.Number("measure_from", 0.0, 1e6, body.measureFrom);
  aTop.Choice("mac_mode", {"nonbeacon", "bsn"}, body.macMode);
  if (const toml::table* table = aTop.Table("body")) {
    TableReader reader(*table, "body", aContext);
    // Adult statures; the segment proportions (body_model.hpp) hold for adults.
    reader.Number("height_m", 1.2, 2.2, body.heightM);
    reader.Finish();
  }
  if (const toml::table* table = aTop.Table("channel_model")) {
    aScenario.channel = BodyChannelDefaults();
    TableReader reader(*table, "channel_model", aContext);
    ReadChannelModel(reader, aScenario.channel);
    body.hasChannelModel = true;
  }
  if (const toml::table* table = aTop.Table("coordinator")) {
    TableReader reader(*table, "coordinator", aContext);
    ReadBodyChannels(reader, aContext, aScenario.coordinator.channel, body.channelMask);
    if (reader.Take("segment") != nullptr) ReadSegment(reader, aContext, body.coordinatorSegment);
    ReadOffset(reader, aContext, "offset", body.coordinatorOffset);
    reader.Finish();
  }
  const toml::array* nodes = aTop.TableArray("nodes");
  if (nodes == nullptr || nodes->empty()) {
    Fail(aContext, "nodes", nodes, "a body scenario needs [[nodes]] tables (label, segment, ...)");
  }
  std::set<std::string> labels;
  for (size_t i = 0; i < nodes->size(); ++i) {
    const toml::node& table = *nodes->get(i);
    TableReader reader(*table.as_table(), "nodes." + std::to_string(i + 1), aContext);
    body.nodes.push_back(ReadBodyNode(reader, aContext, table));
    if (!labels.insert(body.nodes.back().label).second) {
      Fail(aContext, reader.Path("label"), reader.Take("label"), "label '" + body.nodes.back().label + "' is used twice");
    }
  }
  body.motion.seed = aScenario.seed;
  if (const toml::table* motion = aTop.Table("motion")) {
    TableReader reader(*motion, "motion", aContext);
    if (const toml::array* steps = reader.TableArray("steps")) {
      for (size_t i = 0; i < steps->size(); ++i) {
        const toml::node& table = *steps->get(i);
        TableReader stepReader(*table.as_table(), "motion.steps." + std::to_string(i + 1), aContext);
        body.motion.steps.push_back(ReadMotionStep(stepReader, aContext, table, i + 1 == steps->size()));
      }
    }
    reader.Finish();
  }
}

// A secured frame carries 6 + MIC octets more (7.6.2), so the payload
// limit drops; the coordinator's device table (macDeviceTableEntries)
// bounds how many secured nodes it accepts frames from.
void CheckStarSecurity(const Context& aContext, const toml::table& aRoot, const StarConfig& aStar) {
  mac::SecurityLevel level = mac::SecurityLevel::kNone;
  if (!ParseSecurityLevelName(aStar.security, level) || level == mac::SecurityLevel::kNone) return;
  const int maxPayload = MaxPlainMacPayload(level);
  if (aStar.payload > maxPayload) {
    Fail(aContext, "payload", aRoot.get("payload"),
         std::to_string(aStar.payload) + " octets do not fit a secured frame: at most " + std::to_string(maxPayload) +
             " with security = \"" + aStar.security + "\" (" + std::to_string(SecurityOverheadOctets(level)) +
             " octets of auxiliary header and MIC), or set security = \"none\"");
  }
  if (aStar.nodes > mac::kMaxDeviceDescriptors) {
    Fail(aContext, "nodes", aRoot.get("nodes"),
         std::to_string(aStar.nodes) + " secured nodes exceed the coordinator's device table (" +
             std::to_string(mac::kMaxDeviceDescriptors) + " entries); at most that many, or set security = \"none\"");
  }
}

}  // namespace

Scenario ParseScenario(const std::string& aText, const std::string& aSourceName,
                       const std::vector<std::string>& aOverrides) {
  Context context;
  context.sourceName = aSourceName;
  toml::table root;
  try {
    root = toml::parse(aText, aSourceName);
  } catch (const toml::parse_error& error) {
    std::ostringstream out;
    out << aSourceName << ":" << error.source().begin.line << ": " << error.description();
    throw ScenarioError(out.str());
  }
  for (const std::string& override : aOverrides) ApplyOverride(root, override, context);

  Scenario scenario;
  TableReader top(root, "", context);
  top.String("name", scenario.name);
  top.Choice("scenario", {"star", "body"}, scenario.kind);
  top.String("description", scenario.description);
  top.Number("duration", 0.001, 1e6, scenario.duration);
  int64_t seed = 1;
  top.Integer("seed", 0, INT64_MAX, seed);
  scenario.seed = static_cast<uint64_t>(seed);
  if (scenario.kind == "body") {
    ReadBody(top, context, scenario);
    ReadFaultsAndInterference(top, context, static_cast<int>(scenario.body.nodes.size()), scenario);
    top.Finish();
    return scenario;
  }
  top.Integer("nodes", 1, 254, scenario.star.nodes);
  top.Number("distance", 0.01, 10000.0, scenario.star.distance);
  // aMaxMACPayloadSize for a short-addressed data frame with PAN ID
  // compression: 127 - 11 octets of header and FCS (802.15.4-2006 7.2.2.2).
  // The first 4 octets carry the sample counter the summary counts by.
  top.Integer("payload", 4, 116, scenario.star.payload);
  top.Number("rate", 0.01, 1000.0, scenario.star.rate);
  top.Integer("tx_power_dbm", -30, 10, scenario.star.txPowerDbm);
  top.Bool("rx_off_when_idle", scenario.star.rxOffWhenIdle);
  top.Number("crystal_ppm", 0.0, 1000.0, scenario.star.crystalPpm);
  top.Number("drain", 0.0, 10.0, scenario.star.drain);
  top.Choice("security", SecurityLevelNames(), scenario.star.security);
  CheckStarSecurity(context, root, scenario.star);
  if (const toml::table* table = top.Table("channel_model")) {
    TableReader reader(*table, "channel_model", context);
    ReadChannelModel(reader, scenario.channel);
  }
  if (const toml::table* table = top.Table("coordinator")) {
    TableReader reader(*table, "coordinator", context);
    ReadCoordinator(reader, scenario.coordinator);
  }
  ReadFaultsAndInterference(top, context, scenario.star.nodes, scenario);
  top.Finish();
  return scenario;
}

Scenario LoadScenario(const std::string& aNameOrPath, const std::vector<std::string>& aOverrides) {
  if (const char* preset = FindPreset(aNameOrPath)) {
    return ParseScenario(preset, "preset " + aNameOrPath, aOverrides);
  }
  std::ifstream file(aNameOrPath, std::ios::binary);
  if (!file) {
    std::string names;
    for (const PresetInfo& info : Presets()) names += (names.empty() ? "" : ", ") + std::string(info.name);
    throw ScenarioError("'" + aNameOrPath + "' is neither a preset (" + names + ") nor a readable file");
  }
  std::ostringstream text;
  text << file.rdbuf();
  return ParseScenario(text.str(), aNameOrPath, aOverrides);
}

}  // namespace bsn::sim
