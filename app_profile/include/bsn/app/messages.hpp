// Encode and decode every BSN message into and out of a caller's buffer:
// thin wrappers over nanopb's pb_encode/pb_decode, plus the semantic
// checks (Validate*) that keep what we send inside the ranges the frame
// budget assumes. Generated structs: bsn_profile.pb.h, bsn_host_link.pb.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "bsn/app/frame_budget.hpp"
#include "bsn/app/host_link_frame.hpp"
#include "bsn/app/profile_ids.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"
#include "bsn_host_link.pb.h"
#include "bsn_profile.pb.h"

namespace bsn {
namespace app {

// Scaled-integer range of OrientationBatch samples and of the accelerometer
// and magnetometer counts of RawBatch: |v| <= 8191 keeps a zigzag varint
// within 2 octets (zigzag(v) <= 16383 < 2^14).
constexpr int32_t kUnitScale = 8191;
// Smallest-three quaternion components lie in [-1/sqrt(2), 1/sqrt(2)].
constexpr double kQuaternionScale = 8191.0 * 1.4142135623730951;
constexpr uint32_t kDroppedComponentBits = 2;  // Per quaternion sample.
constexpr int32_t kMaxNarrowCount = 8191;
constexpr uint32_t kMinSamplePeriodUs = 5000;    // 200 Hz
constexpr uint32_t kMaxSamplePeriodUs = 100000;  // 10 Hz
constexpr uint32_t kMinRateHz = 10;
constexpr uint32_t kMaxRateHz = 200;
constexpr size_t kRawAxes = 9;  // ax ay az gx gy gz mx my mz
constexpr uint32_t kMaxCalibrationBins = 125;  // 5 x 5 x 5 grid (seed 3.3.1)

// The integer stored in a nanopb enum field. nanopb (C) stores whatever
// integer the wire carried; in C++ loading an enum object whose value lies
// outside the enumerators' range is undefined, so code that may see an
// unvalidated message reads enum fields through this.
template <typename Enum>
int32_t EnumValue(const Enum& aField) {
  static_assert(std::is_enum<Enum>::value, "EnumValue reads enum fields");
  typename std::underlying_type<Enum>::type raw;
  std::memcpy(&raw, &aField, sizeof(raw));
  return static_cast<int32_t>(raw);
}

// Values per sample of each Representation (0 for an unknown one). Pass a
// message field as EnumValue(batch.representation).
constexpr size_t ComponentsPerSample(int32_t aRepresentation) {
  return aRepresentation == bsn_Representation_REPRESENTATION_QUATERNION ? 3
         : aRepresentation == bsn_Representation_REPRESENTATION_DCM      ? 9
         : aRepresentation == bsn_Representation_REPRESENTATION_EULER    ? 3
                                                                        : 0;
}

// The largest batch the frame budget allows (and the .options arrays hold).
constexpr size_t kMaxOrientationValues = sizeof(bsn_OrientationBatch{}.samples) / sizeof(int16_t);
constexpr size_t kMaxRawSamples = sizeof(bsn_RawBatch{}.counts) / sizeof(int16_t) / kRawAxes;
constexpr size_t kMaxQuaternionSamples = kMaxOrientationValues / 3;
static_assert(kMaxQuaternionSamples * kDroppedComponentBits <= 32, "dropped_components is a uint32");

// Per message type: its nanopb descriptor, its APS cluster (node
// messages) or host-link record type (host-link records).
template <typename T>
struct MessageTraits;

#define BSN_APP_CLUSTER_MESSAGE(Type, Cluster)                          \
  template <>                                                           \
  struct MessageTraits<Type> {                                          \
    static const pb_msgdesc_t* Fields() { return Type##_fields; }       \
    static constexpr ClusterId kCluster = ClusterId::Cluster;           \
    static constexpr size_t kMaxEncodedSize = Type##_size;              \
  }
#define BSN_APP_RECORD_MESSAGE(Type, Record)                            \
  template <>                                                           \
  struct MessageTraits<Type> {                                          \
    static const pb_msgdesc_t* Fields() { return Type##_fields; }       \
    static constexpr RecordType kRecordType = RecordType::Record;       \
    static constexpr size_t kMaxEncodedSize = Type##_size;              \
  }

BSN_APP_CLUSTER_MESSAGE(bsn_OrientationBatch, kOrientationBatch);
BSN_APP_CLUSTER_MESSAGE(bsn_OrientationDeltaBatch, kOrientationDeltaBatch);
BSN_APP_CLUSTER_MESSAGE(bsn_RawBatch, kRawBatch);
BSN_APP_CLUSTER_MESSAGE(bsn_CalibrationState, kCalibrationState);
BSN_APP_CLUSTER_MESSAGE(bsn_NodeStatus, kNodeStatus);
BSN_APP_CLUSTER_MESSAGE(bsn_NodeInfo, kNodeInfo);
BSN_APP_CLUSTER_MESSAGE(bsn_Command, kCommand);
BSN_APP_CLUSTER_MESSAGE(bsn_CommandResponse, kCommandResponse);
BSN_APP_CLUSTER_MESSAGE(bsn_TimeSync, kTimeSync);
BSN_APP_CLUSTER_MESSAGE(bsn_StreamRequest, kStreamRequest);
BSN_APP_CLUSTER_MESSAGE(bsn_StreamResponse, kStreamResponse);
BSN_APP_RECORD_MESSAGE(bsn_NodeFrame, kNodeFrame);
BSN_APP_RECORD_MESSAGE(bsn_CoordinatorEvent, kCoordinatorEvent);
BSN_APP_RECORD_MESSAGE(bsn_CoordinatorStatus, kCoordinatorStatus);
BSN_APP_RECORD_MESSAGE(bsn_CommandAck, kCommandAck);
BSN_APP_RECORD_MESSAGE(bsn_HostCommand, kHostCommand);

#undef BSN_APP_CLUSTER_MESSAGE
#undef BSN_APP_RECORD_MESSAGE

// Semantic rules beyond what the wire format enforces; each returns
// kInvalidArgs; see the .proto comments for the ranges. Every enum field
// must hold one of its enumerators: a value from a newer profile version is
// rejected rather than carried (see EnumValue), so adding an enumerator is
// a profile version change.
[[nodiscard]] Error ValidateOrientationBatch(const bsn_OrientationBatch& aBatch);
[[nodiscard]] Error ValidateRawBatch(const bsn_RawBatch& aBatch);
// Also rebuilds the samples (delta_batch.hpp): every integer in range.
[[nodiscard]] Error ValidateOrientationDeltaBatch(const bsn_OrientationDeltaBatch& aBatch);
[[nodiscard]] Error ValidateCalibrationState(const bsn_CalibrationState& aState);
[[nodiscard]] Error ValidateNodeStatus(const bsn_NodeStatus& aStatus);
[[nodiscard]] Error ValidateCommand(const bsn_Command& aCommand);
[[nodiscard]] Error ValidateCommandResponse(const bsn_CommandResponse& aResponse);
[[nodiscard]] Error ValidateCoordinatorEvent(const bsn_CoordinatorEvent& aEvent);
[[nodiscard]] Error ValidateCommandAck(const bsn_CommandAck& aAck);
[[nodiscard]] Error ValidateHostCommand(const bsn_HostCommand& aCommand);
// Messages without extra rules validate trivially.
template <typename T>
Error ValidateMessage(const T&) {
  return Error::kNone;
}
template <>
inline Error ValidateMessage(const bsn_NodeStatus& aStatus) {
  return ValidateNodeStatus(aStatus);
}
template <>
inline Error ValidateMessage(const bsn_CommandResponse& aResponse) {
  return ValidateCommandResponse(aResponse);
}
template <>
inline Error ValidateMessage(const bsn_CoordinatorEvent& aEvent) {
  return ValidateCoordinatorEvent(aEvent);
}
template <>
inline Error ValidateMessage(const bsn_CommandAck& aAck) {
  return ValidateCommandAck(aAck);
}
template <>
inline Error ValidateMessage(const bsn_HostCommand& aCommand) {
  return ValidateHostCommand(aCommand);
}
template <>
inline Error ValidateMessage(const bsn_OrientationBatch& aBatch) {
  return ValidateOrientationBatch(aBatch);
}
template <>
inline Error ValidateMessage(const bsn_OrientationDeltaBatch& aBatch) {
  return ValidateOrientationDeltaBatch(aBatch);
}
template <>
inline Error ValidateMessage(const bsn_RawBatch& aBatch) {
  return ValidateRawBatch(aBatch);
}
template <>
inline Error ValidateMessage(const bsn_CalibrationState& aState) {
  return ValidateCalibrationState(aState);
}
template <>
inline Error ValidateMessage(const bsn_Command& aCommand) {
  return ValidateCommand(aCommand);
}

// Untyped cores of WriteMessage/ParseMessage.
[[nodiscard]] Error EncodeFields(const pb_msgdesc_t* aFields, const void* aMessage, MutableByteView aOut,
                                 size_t& aLength);
[[nodiscard]] Error DecodeFields(const pb_msgdesc_t* aFields, ByteView aBytes, void* aMessage);

// Validates and encodes aMessage into aOut; aLength is the encoded length.
// kInvalidArgs if a Validate rule fails, kNoBufs if aOut is too short
// (aLength is 0 on any failure).
template <typename T>
[[nodiscard]] Error WriteMessage(const T& aMessage, MutableByteView aOut, size_t& aLength) {
  aLength = 0;
  BSN_RETURN_IF_ERROR(ValidateMessage(aMessage));
  return EncodeFields(MessageTraits<T>::Fields(), &aMessage, aOut, aLength);
}

// Decodes aBytes into aMessage (reset first) and validates it. kParse for
// malformed bytes or a count/length above its bound, kInvalidArgs if a
// Validate rule fails.
template <typename T>
[[nodiscard]] Error ParseMessage(ByteView aBytes, T& aMessage) {
  BSN_RETURN_IF_ERROR(DecodeFields(MessageTraits<T>::Fields(), aBytes, &aMessage));
  return ValidateMessage(aMessage);
}

// Encodes a host-link record (NodeFrame, CoordinatorEvent, ...) into
// aScratch and frames it into aOut with the framer's next sequence number
// and the record's type. aScratch needs the encoded body
// (MessageTraits<T>::kMaxEncodedSize always suffices), aOut
// CalculateHostLinkFrameMaxLength of it. Errors as WriteMessage and
// HostLinkFramer::WriteFrame; nothing is numbered on failure.
template <typename T>
[[nodiscard]] Error WriteHostLinkRecord(HostLinkFramer& aFramer, const T& aRecord, MutableByteView aScratch,
                                        MutableByteView aOut, size_t& aLength) {
  aLength = 0;
  size_t bodyLength = 0;
  BSN_RETURN_IF_ERROR(WriteMessage(aRecord, aScratch, bodyLength));
  return aFramer.WriteFrame(MessageTraits<T>::kRecordType, ByteView(aScratch.data, bodyLength), aOut, aLength);
}

// Worst-case encoded size of the two batch messages, from the value
// ranges the Validate rules enforce (nanopb's *_size macros assume every
// sint32 of int16 storage takes 3 octets and that the arrays may come
// unpacked, so they overestimate the batches; see docs/app-profile.md).
size_t CalculateOrientationBatchMaxSize(bsn_Representation aRepresentation);
size_t CalculateOrientationBatchMaxSize();  // Over every representation.
size_t CalculateRawBatchMaxSize();

}  // namespace app
}  // namespace bsn
