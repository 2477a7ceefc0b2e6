// What the host SDK delivers: one event per decoded sample, per lost sample
// slot, and per status, info, calibration, coordinator and acknowledgment
// record. Plain structs (no nanopb or Asio types), so applications and the
// Python module depend on nothing else.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "bsn/host/orientation.hpp"

namespace bsn::host {

// Bits of a sample's flags.
inline constexpr uint32_t kSampleLost = 1u << 0;              // a gap slot: no data, values are NaN, time is the slot's
inline constexpr uint32_t kSampleOutOfOrder = 1u << 1;        // arrived after a later sample (its slot was reported lost)
inline constexpr uint32_t kSampleCalibrated = 1u << 2;        // ORIENTATION_FLAG_CALIBRATED of its batch
inline constexpr uint32_t kSampleMagDisturbance = 1u << 3;    // ORIENTATION_FLAG_MAGNETIC_DISTURBANCE
inline constexpr uint32_t kSampleAccelSaturated = 1u << 4;    // ORIENTATION_FLAG_ACCELEROMETER_SATURATED
inline constexpr uint32_t kSampleRelative = 1u << 5;          // orientation is DCM_SRL (reference-frame change applied)
inline constexpr uint32_t kSampleDefaultScales = 1u << 6;     // raw: the node sent no scale, datasheet values used

// Common to every per-sample event.
struct SampleHeader {
  uint16_t shortAddress = 0;
  uint64_t ieeeAddress = 0;  // 0 until known
  uint64_t sampleIndex = 0;  // unwrapped node sample counter (counter = index mod 2^32)
  int64_t networkTimeUs = 0; // sample time on the network clock
  int64_t hostTimeUs = 0;    // the same instant on the host clock (ClockMapper)
  uint32_t flags = 0;        // kSample* bits
};

// The orientation is delivered as its unit quaternion only (w >= 0 is not
// implied); the DCM and the seed's Euler angles are computed from it on
// request, so a consumer that does not ask pays nothing for them (three
// libm calls per sample were a quarter of the decoder's time). A lost slot
// has a NaN quaternion, so its DCM and angles are NaN too.
struct OrientationSample {
  SampleHeader header;
  Quaternion quaternion;

  Dcm ToDcm() const { return UnitQuaternionToDcm(quaternion); }
  // Seed eq. 3.5-3.7 on ToDcm(), ranges of eq. 3.32; radians.
  EulerAngles ToEuler() const { return QuaternionToEuler(quaternion); }
};

struct RawSample {
  SampleHeader header;
  std::array<double, 3> accelMps2{};   // metres per second squared, sensor frame
  std::array<double, 3> gyroRadps{};   // radians per second
  std::array<double, 3> magUt{};       // microtesla
  std::array<int16_t, 9> counts{};     // ax ay az gx gy gz mx my mz as sent
};

// Fields shared by records that come from a node frame.
struct NodeRecordHeader {
  uint16_t shortAddress = 0;
  uint64_t ieeeAddress = 0;
  int64_t networkTimeUs = 0;  // coordinator rx time
  int64_t hostTimeUs = 0;
};

struct CalibrationUpdate {
  NodeRecordHeader header;
  int phase = 0;  // CalibrationPhase: 0 collecting, 1 fitting, 2 valid, 3 rejected
  uint32_t binsFilled = 0;
  uint32_t sampleCount = 0;
  bool hasFit = false;
  std::array<double, 3> hardIronUt{};
  std::array<double, 6> softIronInverse{};  // W11 W12 W13 W22 W23 W33
  double fieldStrengthUt = 0.0;
  double fitErrorPercent = 0.0;
  int solver = 0;
  uint32_t fitAgeS = 0;
};

struct NodeStatusUpdate {
  NodeRecordHeader header;
  uint32_t batteryMv = 0;
  uint32_t uptimeS = 0;
  uint32_t macFramesSent = 0;
  uint32_t macRetries = 0;
  uint32_t macCcaFailures = 0;
  uint32_t macNoAckDrops = 0;
  uint32_t macQueueDrops = 0;
  int streamMode = 0;  // StreamMode: 0 orientation, 1 raw, 2 both
  uint32_t streamRateHz = 0;
  bool streaming = false;
  uint16_t parentShortAddress = 0;
  uint32_t parentLqi = 0;
  // bsn.StreamStatus of its stream in a BSN schedule: 0 none (nonbeacon),
  // 1 admitted, 2.. the coordinator's refusal (4 superframe_full, ...).
  int slotStream = 0;
};

struct NodeInfoUpdate {
  NodeRecordHeader header;
  std::string firmwareVersion;
  std::string accelModel;
  std::string gyroModel;
  std::string magModel;
  std::string label;
};

struct CommandResponseUpdate {
  NodeRecordHeader header;
  uint32_t sequence = 0;
  int type = 0;    // CommandType
  int status = 0;  // CommandStatus: 0 ok
};

struct CoordinatorEventUpdate {
  enum class Kind : uint8_t { kNetworkFormed, kNodeJoined, kNodeLeft, kNodeRejoined, kUnknown };
  Kind kind = Kind::kUnknown;
  int64_t networkTimeUs = 0;
  int64_t hostTimeUs = 0;
  uint32_t channel = 0;
  uint32_t panId = 0;
  uint16_t shortAddress = 0;
  uint64_t ieeeAddress = 0;
  uint16_t previousShortAddress = 0;
  int leaveReason = 0;
};

struct CoordinatorNode {
  uint16_t shortAddress = 0;
  uint64_t ieeeAddress = 0;
  std::string label;
  int64_t lastSeenUs = 0;
  uint32_t lqi = 0;
  int rssiDbm = 0;
  uint32_t framesReceived = 0;
  uint32_t framesLost = 0;
};

struct CoordinatorStatusUpdate {
  int64_t networkTimeUs = 0;
  int64_t hostTimeUs = 0;
  uint32_t channel = 0;
  uint32_t panId = 0;
  bool permitJoin = false;
  uint32_t framesReceived = 0;
  uint32_t recordsSent = 0;
  uint32_t recordsDropped = 0;
  uint32_t malformedDropped = 0;
  // MAC security and admission (CoordinatorCounters 7-11).
  uint32_t securityRejected = 0;
  uint32_t micFailures = 0;
  uint32_t replays = 0;
  uint32_t unknownKey = 0;
  uint32_t joinsRefused = 0;
  std::vector<CoordinatorNode> nodes;
};

struct CommandAckUpdate {
  int64_t hostTimeUs = 0;
  uint32_t sequence = 0;
  int status = 0;  // AckStatus: 0 ok
};

using Event = std::variant<OrientationSample, RawSample, CalibrationUpdate, NodeStatusUpdate, NodeInfoUpdate,
                           CommandResponseUpdate, CoordinatorEventUpdate, CoordinatorStatusUpdate, CommandAckUpdate>;

// "orientation", "raw", "calibration", "node_status", "node_info",
// "command_response", "coordinator_event", "coordinator_status", "command_ack".
const char* EventName(const Event& aEvent);

}  // namespace bsn::host
