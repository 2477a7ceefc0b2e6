// nanopb wrappers, semantic validation and the worst-case size model of the
// batch messages (see bsn/app/messages.hpp).
#include "bsn/app/messages.hpp"

#include <cstring>

#include <pb_decode.h>
#include <pb_encode.h>

#include "varint.hpp"

namespace bsn {
namespace app {

// The frame budget, checked against nanopb's generated worst cases. The two
// batches are checked with the range-based model below instead (their
// generated sizes assume 3-octet varints and unpacked arrays).
static_assert(bsn_CalibrationState_size <= kMaxAppPayload, "CalibrationState exceeds the frame budget");
static_assert(bsn_NodeStatus_size <= kMaxAppPayload, "NodeStatus exceeds the frame budget");
static_assert(bsn_NodeInfo_size <= kMaxAppPayload, "NodeInfo exceeds the frame budget");
static_assert(bsn_Command_size <= kMaxAppPayload, "Command exceeds the frame budget");
static_assert(bsn_CommandResponse_size <= kMaxAppPayload, "CommandResponse exceeds the frame budget");
static_assert(bsn_TimeSync_size <= kMaxAppPayload, "TimeSync exceeds the frame budget");
// Host-link records fit one frame body.
static_assert(bsn_NodeFrame_size <= kMaxRecordLength, "NodeFrame exceeds kMaxRecordLength");
static_assert(bsn_CoordinatorEvent_size <= kMaxRecordLength, "CoordinatorEvent exceeds kMaxRecordLength");
static_assert(bsn_CoordinatorStatus_size <= kMaxRecordLength, "CoordinatorStatus exceeds kMaxRecordLength");
static_assert(bsn_CommandAck_size <= kMaxRecordLength, "CommandAck exceeds kMaxRecordLength");
static_assert(bsn_HostCommand_size <= kMaxRecordLength, "HostCommand exceeds kMaxRecordLength");
// A NodeFrame carries any APS payload the budget allows, and no more.
static_assert(sizeof(bsn_NodeFrame{}.payload.bytes) == kMaxAppPayload,
              "bsn_host_link.options NodeFrame.payload max_size must equal kMaxAppPayload");

namespace {

constexpr size_t kTagLength = 1;  // Every field number here is below 16.
constexpr size_t kFloatFieldLength = kTagLength + 4;
constexpr size_t kUint32FieldMax = kTagLength + 5;
constexpr size_t kNarrowValueMax = 2;  // VarintLength(ZigZag(+/-8191)).
constexpr size_t kWideValueMax = 3;    // VarintLength(ZigZag(int16 range)).

static_assert(VarintLength(ZigZag(-kUnitScale)) == kNarrowValueMax, "");
static_assert(VarintLength(ZigZag(kUnitScale)) == kNarrowValueMax, "");
static_assert(VarintLength(ZigZag(-32768)) == kWideValueMax, "");

// Length-delimited field holding aLength octets.
constexpr size_t DelimitedFieldLength(size_t aLength) { return kTagLength + VarintLength(aLength) + aLength; }

// first_sample_index, sample_period_us, first_sample_time_us.
constexpr size_t kBatchHeaderMax =
    kUint32FieldMax + kTagLength + VarintLength(kMaxSamplePeriodUs) + kUint32FieldMax;

constexpr size_t OrientationBatchMaxSize(int32_t aRepresentation) {
  const size_t components = ComponentsPerSample(aRepresentation);
  const size_t values = kMaxOrientationValues / components * components;
  const bool quaternion = aRepresentation == bsn_Representation_REPRESENTATION_QUATERNION;
  const uint64_t droppedMax = (uint64_t{1} << (values / 3 * kDroppedComponentBits)) - 1;
  return kBatchHeaderMax                                              //
         + (aRepresentation == 0 ? 0 : kTagLength + 1)                // representation (proto3 omits 0)
         + DelimitedFieldLength(values * kNarrowValueMax)             // samples, packed
         + kTagLength + 1                                             // flags (3 bits)
         + (quaternion ? kTagLength + VarintLength(droppedMax) : 0);  // dropped_components
}

constexpr size_t OrientationBatchMaxSizeOverAll() {
  const size_t q = OrientationBatchMaxSize(bsn_Representation_REPRESENTATION_QUATERNION);
  const size_t d = OrientationBatchMaxSize(bsn_Representation_REPRESENTATION_DCM);
  const size_t e = OrientationBatchMaxSize(bsn_Representation_REPRESENTATION_EULER);
  return q > d ? (q > e ? q : e) : (d > e ? d : e);
}

constexpr size_t kSensorConfigMax = kTagLength + VarintLength(UINT8_MAX)     // accel_range_g
                                    + kTagLength + VarintLength(UINT16_MAX)  // gyro_range_dps
                                    + kTagLength + VarintLength(UINT16_MAX)  // mag_range_mgauss
                                    + 3 * kFloatFieldLength;                 // scales

constexpr size_t RawBatchMaxSize() {
  return kBatchHeaderMax + DelimitedFieldLength(kSensorConfigMax) +
         DelimitedFieldLength(kMaxRawSamples * (6 * kNarrowValueMax + 3 * kWideValueMax));
}

static_assert(OrientationBatchMaxSizeOverAll() <= kMaxAppPayload, "OrientationBatch exceeds the frame budget");
static_assert(RawBatchMaxSize() <= kMaxAppPayload, "RawBatch exceeds the frame budget");
static_assert(kMaxQuaternionSamples >= 8, "at least 8 quaternion samples per frame at 100 Hz");
static_assert(kMaxOrientationValues % 3 == 0 && kMaxOrientationValues >= 27, "whole samples; 3 DCM samples");

bool InRange(int32_t aValue, int32_t aBound) { return aValue >= -aBound && aValue <= aBound; }

// An enum field holding one of the contiguous enumerators [aMin, aMax].
template <typename Enum>
bool IsEnumerator(const Enum& aField, int32_t aMin, int32_t aMax) {
  const int32_t value = EnumValue(aField);
  return value >= aMin && value <= aMax;
}

Error ValidateBatchHeader(uint32_t aSamplePeriodUs) {
  return (aSamplePeriodUs >= kMinSamplePeriodUs && aSamplePeriodUs <= kMaxSamplePeriodUs) ? Error::kNone
                                                                                           : Error::kInvalidArgs;
}

}  // namespace

size_t CalculateOrientationBatchMaxSize(bsn_Representation aRepresentation) {
  return ComponentsPerSample(aRepresentation) == 0 ? 0 : OrientationBatchMaxSize(aRepresentation);
}
size_t CalculateOrientationBatchMaxSize() { return OrientationBatchMaxSizeOverAll(); }
size_t CalculateRawBatchMaxSize() { return RawBatchMaxSize(); }

Error ValidateOrientationBatch(const bsn_OrientationBatch& aBatch) {
  BSN_RETURN_IF_ERROR(ValidateBatchHeader(aBatch.sample_period_us));
  const int32_t representation = EnumValue(aBatch.representation);
  const size_t components = ComponentsPerSample(representation);
  if (components == 0 || aBatch.samples_count % components != 0 || aBatch.samples_count > kMaxOrientationValues) {
    return Error::kInvalidArgs;
  }
  for (pb_size_t i = 0; i < aBatch.samples_count; ++i) {
    if (!InRange(aBatch.samples[i], kUnitScale)) {
      return Error::kInvalidArgs;
    }
  }
  constexpr uint32_t kKnownFlags = bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED |
                                   bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE |
                                   bsn_OrientationFlag_ORIENTATION_FLAG_ACCELEROMETER_SATURATED;
  if ((aBatch.flags & ~kKnownFlags) != 0) {
    return Error::kInvalidArgs;
  }
  // Only quaternion samples drop a component, 2 bits per sample present.
  const bool quaternion = representation == bsn_Representation_REPRESENTATION_QUATERNION;
  const uint32_t bits = quaternion ? static_cast<uint32_t>(aBatch.samples_count / 3 * kDroppedComponentBits) : 0;
  const uint64_t limit = uint64_t{1} << bits;
  return aBatch.dropped_components < limit ? Error::kNone : Error::kInvalidArgs;
}

Error ValidateRawBatch(const bsn_RawBatch& aBatch) {
  BSN_RETURN_IF_ERROR(ValidateBatchHeader(aBatch.sample_period_us));
  if (!aBatch.has_config || aBatch.counts_count % kRawAxes != 0) {
    return Error::kInvalidArgs;
  }
  for (pb_size_t i = 0; i < aBatch.counts_count; ++i) {
    const size_t axis = i % kRawAxes;
    const bool isGyro = axis >= 3 && axis < 6;
    if (!isGyro && !InRange(aBatch.counts[i], kMaxNarrowCount)) {
      return Error::kInvalidArgs;
    }
  }
  return Error::kNone;
}

Error ValidateCalibrationState(const bsn_CalibrationState& aState) {
  if (aState.bins_filled > kMaxCalibrationBins ||
      !IsEnumerator(aState.phase, _bsn_CalibrationPhase_MIN, _bsn_CalibrationPhase_MAX)) {
    return Error::kInvalidArgs;
  }
  switch (EnumValue(aState.solver)) {
    case bsn_CalibrationSolver_CALIBRATION_SOLVER_NONE:
    case bsn_CalibrationSolver_CALIBRATION_SOLVER_4:
    case bsn_CalibrationSolver_CALIBRATION_SOLVER_7:
    case bsn_CalibrationSolver_CALIBRATION_SOLVER_10:
      break;
    default:
      return Error::kInvalidArgs;
  }
  // A fit has all three offsets and all six matrix elements, or none.
  const bool noFit = aState.hard_iron_ut_count == 0 && aState.soft_iron_inverse_count == 0;
  const bool fullFit = aState.hard_iron_ut_count == 3 && aState.soft_iron_inverse_count == 6;
  return (noFit || fullFit) ? Error::kNone : Error::kInvalidArgs;
}

Error ValidateCommand(const bsn_Command& aCommand) {
  switch (aCommand.which_action) {
    case bsn_Command_set_rate_tag: {
      const uint32_t rate = aCommand.action.set_rate.rate_hz;
      return (rate >= kMinRateHz && rate <= kMaxRateHz) ? Error::kNone : Error::kInvalidArgs;
    }
    case bsn_Command_identify_tag:
      return aCommand.action.identify.duration_s >= 1 ? Error::kNone : Error::kInvalidArgs;
    case bsn_Command_set_stream_mode_tag:
      return IsEnumerator(aCommand.action.set_stream_mode.mode, _bsn_StreamMode_MIN, _bsn_StreamMode_MAX)
                 ? Error::kNone
                 : Error::kInvalidArgs;
    case bsn_Command_set_representation_tag:
      return IsEnumerator(aCommand.action.set_representation.representation, _bsn_Representation_MIN,
                          _bsn_Representation_MAX)
                 ? Error::kNone
                 : Error::kInvalidArgs;
    case bsn_Command_start_streaming_tag:
    case bsn_Command_stop_streaming_tag:
    case bsn_Command_start_calibration_tag:
    case bsn_Command_reset_calibration_tag:
    case bsn_Command_set_label_tag:
    case bsn_Command_reboot_tag:
      return Error::kNone;
    default:
      return Error::kInvalidArgs;  // No action: nothing to do.
  }
}

Error ValidateNodeStatus(const bsn_NodeStatus& aStatus) {
  return IsEnumerator(aStatus.stream_mode, _bsn_StreamMode_MIN, _bsn_StreamMode_MAX) ? Error::kNone
                                                                                      : Error::kInvalidArgs;
}

Error ValidateCommandResponse(const bsn_CommandResponse& aResponse) {
  // COMMAND_TYPE_NONE (0) is allowed: the answer to a Command without an action.
  return IsEnumerator(aResponse.type, _bsn_CommandType_MIN, _bsn_CommandType_MAX) &&
                 EnumValue(aResponse.type) != 1 &&  // No enumerator 1 (field 1 is Command.sequence).
                 IsEnumerator(aResponse.status, _bsn_CommandStatus_MIN, _bsn_CommandStatus_MAX)
             ? Error::kNone
             : Error::kInvalidArgs;
}

Error ValidateCoordinatorEvent(const bsn_CoordinatorEvent& aEvent) {
  if (aEvent.which_event == bsn_CoordinatorEvent_node_left_tag &&
      !IsEnumerator(aEvent.event.node_left.reason, _bsn_LeaveReason_MIN, _bsn_LeaveReason_MAX)) {
    return Error::kInvalidArgs;
  }
  return Error::kNone;
}

Error ValidateCommandAck(const bsn_CommandAck& aAck) {
  return IsEnumerator(aAck.status, _bsn_AckStatus_MIN, _bsn_AckStatus_MAX) ? Error::kNone : Error::kInvalidArgs;
}

Error ValidateHostCommand(const bsn_HostCommand& aCommand) {
  if (aCommand.which_action == bsn_HostCommand_forward_command_tag) {
    if (!aCommand.action.forward_command.has_command) {
      return Error::kInvalidArgs;
    }
    return ValidateCommand(aCommand.action.forward_command.command);
  }
  if (aCommand.which_action == bsn_HostCommand_commission_node_tag) {
    // An install code is 6, 8, 12 or 16 octets plus its 2-octet CRC.
    const pb_size_t length = aCommand.action.commission_node.install_code.size;
    return (length == 8 || length == 10 || length == 14 || length == 18) ? Error::kNone : Error::kInvalidArgs;
  }
  return Error::kNone;
}

Error EncodeFields(const pb_msgdesc_t* aFields, const void* aMessage, MutableByteView aOut, size_t& aLength) {
  aLength = 0;
  pb_ostream_t stream = pb_ostream_from_buffer(aOut.data, aOut.size);
  if (!pb_encode(&stream, aFields, aMessage)) {
    // With bounded structs the encoder fails for lack of room or for a
    // struct nanopb cannot encode (a count above its bound, a bad oneof tag).
    return std::strcmp(PB_GET_ERROR(&stream), "stream full") == 0 ? Error::kNoBufs : Error::kInvalidArgs;
  }
  aLength = stream.bytes_written;
  return Error::kNone;
}

Error DecodeFields(const pb_msgdesc_t* aFields, ByteView aBytes, void* aMessage) {
  pb_istream_t stream = pb_istream_from_buffer(aBytes.data, aBytes.size);
  // pb_decode clears the struct to its defaults first.
  return pb_decode(&stream, aFields, aMessage) ? Error::kNone : Error::kParse;
}

}  // namespace app
}  // namespace bsn
