// Worst-case instances of every message (see bsn/app/worst_case.hpp).
#include "bsn/app/worst_case.hpp"

#include <cstring>

namespace bsn {
namespace app {

namespace {

constexpr uint32_t kMaxU32 = 0xFFFFFFFFu;
constexpr uint64_t kMaxU64 = 0xFFFFFFFFFFFFFFFFull;
// A float field that is not 0 (proto3 omits zeros); every float is 4 octets.
constexpr float kSomeFloat = -1.0e-3f;

// Fills a nanopb char array with its maximum number of characters.
template <size_t N>
void FillString(char (&aString)[N]) {
  std::memset(aString, 'x', N - 1);
  aString[N - 1] = '\0';
}

}  // namespace

bsn_OrientationBatch MakeWorstCaseOrientationBatch(bsn_Representation aRepresentation) {
  bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
  batch.first_sample_index = kMaxU32;
  batch.sample_period_us = kMaxSamplePeriodUs;
  batch.first_sample_time_us = kMaxU32;
  batch.representation = aRepresentation;
  const size_t components = ComponentsPerSample(aRepresentation);
  batch.samples_count = static_cast<pb_size_t>(kMaxOrientationValues / components * components);
  for (pb_size_t i = 0; i < batch.samples_count; ++i) {
    batch.samples[i] = static_cast<int16_t>(-kUnitScale);
  }
  batch.flags = bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED |
                bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE |
                bsn_OrientationFlag_ORIENTATION_FLAG_ACCELEROMETER_SATURATED;
  if (aRepresentation == bsn_Representation_REPRESENTATION_QUATERNION) {
    // Every sample drops z (index 3): all bits set.
    batch.dropped_components =
        static_cast<uint32_t>((uint64_t{1} << (batch.samples_count / 3 * kDroppedComponentBits)) - 1);
  }
  return batch;
}

bsn_RawBatch MakeWorstCaseRawBatch() {
  bsn_RawBatch batch = bsn_RawBatch_init_zero;
  batch.first_sample_index = kMaxU32;
  batch.sample_period_us = kMaxSamplePeriodUs;
  batch.first_sample_time_us = kMaxU32;
  batch.has_config = true;
  batch.config.accel_range_g = 0xFF;
  batch.config.gyro_range_dps = 0xFFFF;
  batch.config.mag_range_mgauss = 0xFFFF;
  batch.config.accel_scale_mps2 = kSomeFloat;
  batch.config.gyro_scale_radps = kSomeFloat;
  batch.config.mag_scale_ut = kSomeFloat;
  batch.counts_count = static_cast<pb_size_t>(kMaxRawSamples * kRawAxes);
  for (pb_size_t i = 0; i < batch.counts_count; ++i) {
    const size_t axis = i % kRawAxes;
    const bool isGyro = axis >= 3 && axis < 6;
    batch.counts[i] = isGyro ? static_cast<int16_t>(-32768) : static_cast<int16_t>(-kMaxNarrowCount);
  }
  return batch;
}

bsn_CalibrationState MakeWorstCaseCalibrationState() {
  bsn_CalibrationState state = bsn_CalibrationState_init_zero;
  state.phase = bsn_CalibrationPhase_CALIBRATION_PHASE_REJECTED;
  state.bins_filled = kMaxCalibrationBins;
  state.sample_count = kMaxU32;
  state.hard_iron_ut_count = 3;
  state.soft_iron_inverse_count = 6;
  for (float& value : state.hard_iron_ut) value = kSomeFloat;
  for (float& value : state.soft_iron_inverse) value = kSomeFloat;
  state.field_strength_ut = kSomeFloat;
  state.fit_error_percent = kSomeFloat;
  state.solver = bsn_CalibrationSolver_CALIBRATION_SOLVER_10;
  state.fit_age_s = kMaxU32;
  return state;
}

bsn_NodeStatus MakeWorstCaseNodeStatus() {
  bsn_NodeStatus status = bsn_NodeStatus_init_zero;
  status.battery_mv = 0xFFFF;
  status.uptime_s = kMaxU32;
  status.has_mac = true;
  status.mac.frames_sent = kMaxU32;
  status.mac.retries = kMaxU32;
  status.mac.cca_failures = kMaxU32;
  status.mac.no_ack_drops = kMaxU32;
  status.mac.queue_drops = kMaxU32;
  status.stream_mode = bsn_StreamMode_STREAM_MODE_BOTH;
  status.stream_rate_hz = 0xFFFF;
  status.streaming = true;
  status.parent_short_address = 0xFFFF;
  status.parent_lqi = 0xFF;
  status.slot_stream = _bsn_StreamStatus_MAX;
  return status;
}

bsn_NodeInfo MakeWorstCaseNodeInfo() {
  bsn_NodeInfo info = bsn_NodeInfo_init_zero;
  info.ieee_address = kMaxU64;
  FillString(info.firmware_version);
  FillString(info.accel_model);
  FillString(info.gyro_model);
  FillString(info.mag_model);
  FillString(info.label);
  return info;
}

bsn_Command MakeWorstCaseCommand() {
  bsn_Command command = bsn_Command_init_zero;
  command.sequence = 0xFFFF;
  command.which_action = bsn_Command_set_label_tag;  // The longest action.
  FillString(command.action.set_label.label);
  return command;
}

bsn_CommandResponse MakeWorstCaseCommandResponse() {
  bsn_CommandResponse response = bsn_CommandResponse_init_zero;
  response.sequence = 0xFFFF;
  response.type = bsn_CommandType_COMMAND_TYPE_REBOOT;
  response.status = bsn_CommandStatus_COMMAND_STATUS_FAILED;
  return response;
}

bsn_TimeSync MakeWorstCaseTimeSync() {
  bsn_TimeSync sync = bsn_TimeSync_init_zero;
  sync.network_time_us = kMaxU64;
  sync.sequence = 0xFFFF;
  return sync;
}

bsn_NodeFrame MakeWorstCaseNodeFrame() {
  bsn_NodeFrame frame = bsn_NodeFrame_init_zero;
  frame.rx_time_us = kMaxU64;
  frame.short_address = 0xFFFF;
  frame.ieee_address = kMaxU64;
  frame.rssi_dbm = -128;
  frame.lqi = 0xFF;
  frame.cluster_id = 0xFFFF;
  frame.aps_counter = 0xFF;
  frame.payload.size = kMaxAppPayload;
  std::memset(frame.payload.bytes, 0xA5, kMaxAppPayload);
  return frame;
}

bsn_CoordinatorEvent MakeWorstCaseCoordinatorEvent() {
  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_zero;
  event.time_us = kMaxU64;
  event.which_event = bsn_CoordinatorEvent_node_rejoined_tag;
  event.event.node_rejoined.short_address = 0xFFFF;
  event.event.node_rejoined.ieee_address = kMaxU64;
  event.event.node_rejoined.previous_short_address = 0xFFFF;
  return event;
}

bsn_CoordinatorStatus MakeWorstCaseCoordinatorStatus() {
  bsn_CoordinatorStatus status = bsn_CoordinatorStatus_init_zero;
  status.channel = 0xFF;
  status.pan_id = 0xFFFF;
  status.network_time_us = kMaxU64;
  status.permit_join = true;
  status.has_counters = true;
  status.counters.frames_received = kMaxU32;
  status.counters.records_sent = kMaxU32;
  status.counters.records_dropped = kMaxU32;
  status.counters.malformed_dropped = kMaxU32;
  status.counters.host_commands = kMaxU32;
  status.counters.host_frames_damaged = kMaxU32;
  status.counters.security_rejected = kMaxU32;
  status.counters.mic_failures = kMaxU32;
  status.counters.replays = kMaxU32;
  status.counters.unknown_key = kMaxU32;
  status.counters.joins_refused = kMaxU32;
  status.nodes_count = sizeof(status.nodes) / sizeof(status.nodes[0]);
  for (pb_size_t i = 0; i < status.nodes_count; ++i) {
    bsn_NodeEntry& entry = status.nodes[i];
    entry.short_address = 0xFFFF;
    entry.ieee_address = kMaxU64;
    FillString(entry.label);
    entry.last_seen_us = kMaxU64;
    entry.lqi = 0xFF;
    entry.rssi_dbm = -128;
    entry.frames_received = kMaxU32;
    entry.frames_lost = kMaxU32;
  }
  return status;
}

bsn_CommandAck MakeWorstCaseCommandAck() {
  bsn_CommandAck ack = bsn_CommandAck_init_zero;
  ack.sequence = 0xFFFF;
  ack.status = bsn_AckStatus_ACK_STATUS_UNSUPPORTED;
  return ack;
}

bsn_HostCommand MakeWorstCaseHostCommand() {
  bsn_HostCommand command = bsn_HostCommand_init_zero;
  command.sequence = 0xFFFF;
  command.which_action = bsn_HostCommand_forward_command_tag;
  command.action.forward_command.short_address = 0xFFFF;
  command.action.forward_command.has_command = true;
  command.action.forward_command.command = MakeWorstCaseCommand();
  return command;
}

}  // namespace app
}  // namespace bsn
