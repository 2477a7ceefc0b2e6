// WriteMessage/ParseMessage: golden bytes from the protobuf encoding rules,
// round trips, and rejection of malformed or out-of-range input.
#include <gtest/gtest.h>

#include <cstring>
#include <type_traits>
#include <vector>

#include "bsn/app/messages.hpp"
#include "bsn/app/profile_ids.hpp"
#include "bsn/app/worst_case.hpp"

namespace bsn {
namespace app {
namespace {

template <typename T>
std::vector<uint8_t> Encode(const T& aMessage) {
  std::vector<uint8_t> out(4096);
  size_t length = 0;
  EXPECT_EQ(WriteMessage(aMessage, MutableByteView(out.data(), out.size()), length), Error::kNone);
  out.resize(length);
  return out;
}

// Stores an arbitrary integer in a nanopb enum field, as the decoder does
// (a static_cast to the enum would itself be undefined out of range).
template <typename Enum>
void SetRawEnum(Enum& aField, int32_t aValue) {
  typename std::underlying_type<Enum>::type raw = static_cast<typename std::underlying_type<Enum>::type>(aValue);
  std::memcpy(&aField, &raw, sizeof(raw));
}

template <typename T>
Error Parse(const std::vector<uint8_t>& aBytes, T& aMessage) {
  return ParseMessage(ByteView(aBytes.data(), aBytes.size()), aMessage);
}

TEST(AppProfileIds, ProfileIsManufacturerSpecificAndClustersAreKnown) {
  EXPECT_GE(kProfileId, 0xBF00);  // ZigBee manufacturer-specific profile range 0xBF00..0xFFFF
  EXPECT_TRUE(IsKnownCluster(0x0001));
  EXPECT_TRUE(IsKnownCluster(static_cast<uint16_t>(ClusterId::kTimeSync)));
  EXPECT_FALSE(IsKnownCluster(0x0000));
  EXPECT_FALSE(IsKnownCluster(0x1234));
  EXPECT_STREQ(ClusterIdToString(0x0001), "orientation_batch");
  EXPECT_STREQ(ClusterIdToString(0x0011), "command_response");
  EXPECT_STREQ(ClusterIdToString(0x7777), "unknown");
  EXPECT_EQ(MessageTraits<bsn_NodeStatus>::kCluster, ClusterId::kNodeStatus);
  EXPECT_EQ(MessageTraits<bsn_HostCommand>::kRecordType, RecordType::kHostCommand);
}

// Golden vectors from the protobuf encoding guide: 150 as a varint field 1
// is 08 96 01; sint32 -1 zigzags to 1, -2 to 3, 2 to 4 (packed: tag, length).
TEST(AppProfileMessages, GoldenBytesFollowTheProtobufEncoding) {
  bsn_TimeSync sync = bsn_TimeSync_init_zero;
  sync.network_time_us = 150;
  EXPECT_EQ(Encode(sync), (std::vector<uint8_t>{0x08, 0x96, 0x01}));

  bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
  batch.first_sample_index = 1;               // 08 01
  batch.sample_period_us = 10000;             // 10 90 4e
  batch.representation = bsn_Representation_REPRESENTATION_QUATERNION;  // default, omitted
  batch.samples_count = 3;
  batch.samples[0] = -1;                      // 01
  batch.samples[1] = -2;                      // 03
  batch.samples[2] = 2;                       // 04
  batch.flags = 1;                            // 30 01
  EXPECT_EQ(Encode(batch),
            (std::vector<uint8_t>{0x08, 0x01, 0x10, 0x90, 0x4E, 0x2A, 0x03, 0x01, 0x03, 0x04, 0x30, 0x01}));

  bsn_Command command = bsn_Command_init_zero;
  command.sequence = 5;                       // 08 05
  command.which_action = bsn_Command_reboot_tag;  // field 11, empty message: 5a 00
  EXPECT_EQ(Encode(command), (std::vector<uint8_t>{0x08, 0x05, 0x5A, 0x00}));
}

TEST(AppProfileMessages, WorstCasesRoundTrip) {
  const auto roundTrip = [](const auto& aMessage) {
    using T = std::decay_t<decltype(aMessage)>;
    const std::vector<uint8_t> bytes = Encode(aMessage);
    T decoded{};
    ASSERT_EQ(Parse(bytes, decoded), Error::kNone);
    EXPECT_EQ(Encode(decoded), bytes);
  };
  roundTrip(MakeWorstCaseOrientationBatch());
  roundTrip(MakeWorstCaseOrientationBatch(bsn_Representation_REPRESENTATION_DCM));
  roundTrip(MakeWorstCaseRawBatch());
  roundTrip(MakeWorstCaseCalibrationState());
  roundTrip(MakeWorstCaseNodeStatus());
  roundTrip(MakeWorstCaseNodeInfo());
  roundTrip(MakeWorstCaseCommand());
  roundTrip(MakeWorstCaseCommandResponse());
  roundTrip(MakeWorstCaseTimeSync());
  roundTrip(MakeWorstCaseNodeFrame());
  roundTrip(MakeWorstCaseCoordinatorEvent());
  roundTrip(MakeWorstCaseCoordinatorStatus());
  roundTrip(MakeWorstCaseCommandAck());
  roundTrip(MakeWorstCaseHostCommand());

  bsn_RawBatch raw{};
  ASSERT_EQ(Parse(Encode(MakeWorstCaseRawBatch()), raw), Error::kNone);
  EXPECT_EQ(raw.counts[3], -32768);
  EXPECT_EQ(raw.counts[0], -8191);
  EXPECT_FLOAT_EQ(raw.config.mag_scale_ut, -1.0e-3f);
}

TEST(AppProfileMessages, WriteIntoShortBufferFailsWithNoBufs) {
  const bsn_NodeInfo info = MakeWorstCaseNodeInfo();
  uint8_t buffer[20];
  size_t length = 99;
  EXPECT_EQ(WriteMessage(info, MutableByteView(buffer, sizeof(buffer)), length), Error::kNoBufs);
  EXPECT_EQ(length, 0u);
}

TEST(AppProfileMessages, ParseRejectsMalformedBytes) {
  bsn_NodeInfo info{};
  // Truncated: field 2 (string) claims 5 octets, 2 follow.
  EXPECT_EQ(Parse({0x12, 0x05, 'a', 'b'}, info), Error::kParse);
  // Label of 16 characters: max_size 16 leaves room for 15 and the NUL.
  std::vector<uint8_t> longLabel = {0x32, 16};
  longLabel.insert(longLabel.end(), 16, 'x');
  EXPECT_EQ(Parse(longLabel, info), Error::kParse);
  // Wire type 7 does not exist.
  EXPECT_EQ(Parse({0x0F, 0x00}, info), Error::kParse);

  // 70000 in a 16-bit field (NodeStatus.battery_mv, int_size IS_16).
  bsn_NodeStatus status{};
  EXPECT_EQ(Parse({0x08, 0xF0, 0xA2, 0x04}, status), Error::kParse);

  // 34 packed sample values: one more than the array holds.
  std::vector<uint8_t> tooMany = {0x10, 0x90, 0x4E, 0x2A, 34};
  tooMany.insert(tooMany.end(), 34, 0x02);
  bsn_OrientationBatch batch{};
  EXPECT_EQ(Parse(tooMany, batch), Error::kParse);
}

TEST(AppProfileMessages, ValidationRejectsValuesOutsideTheBudgetRanges) {
  bsn_OrientationBatch batch = MakeWorstCaseOrientationBatch();
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kNone);
  batch.samples[4] = 8192;
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kInvalidArgs);
  batch = MakeWorstCaseOrientationBatch();
  batch.samples_count = 31;  // Not a whole number of quaternion samples.
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kInvalidArgs);
  batch = MakeWorstCaseOrientationBatch();
  batch.sample_period_us = 100001;
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kInvalidArgs);
  batch = MakeWorstCaseOrientationBatch();
  batch.flags = 8;
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kInvalidArgs);
  batch = MakeWorstCaseOrientationBatch();
  SetRawEnum(batch.representation, 7);
  EXPECT_EQ(ValidateOrientationBatch(batch), Error::kInvalidArgs);

  bsn_RawBatch raw = MakeWorstCaseRawBatch();
  raw.counts[0] = -8192;  // Accelerometer beyond 14 bits.
  EXPECT_EQ(ValidateRawBatch(raw), Error::kInvalidArgs);
  raw = MakeWorstCaseRawBatch();
  raw.has_config = false;
  EXPECT_EQ(ValidateRawBatch(raw), Error::kInvalidArgs);

  bsn_CalibrationState state = MakeWorstCaseCalibrationState();
  state.bins_filled = 126;
  EXPECT_EQ(ValidateCalibrationState(state), Error::kInvalidArgs);
  state = MakeWorstCaseCalibrationState();
  state.soft_iron_inverse_count = 3;
  EXPECT_EQ(ValidateCalibrationState(state), Error::kInvalidArgs);

  bsn_Command command = bsn_Command_init_zero;
  EXPECT_EQ(ValidateCommand(command), Error::kInvalidArgs);  // No action.
  command.which_action = bsn_Command_set_rate_tag;
  command.action.set_rate.rate_hz = 201;
  EXPECT_EQ(ValidateCommand(command), Error::kInvalidArgs);
  command.action.set_rate.rate_hz = 9;
  EXPECT_EQ(ValidateCommand(command), Error::kInvalidArgs);
  command.action.set_rate.rate_hz = 10;
  EXPECT_EQ(ValidateCommand(command), Error::kNone);
  bsn_Command mode = bsn_Command_init_zero;
  mode.which_action = bsn_Command_set_stream_mode_tag;
  SetRawEnum(mode.action.set_stream_mode.mode, 3);
  EXPECT_EQ(ValidateCommand(mode), Error::kInvalidArgs);
  mode.which_action = bsn_Command_set_representation_tag;
  SetRawEnum(mode.action.set_representation.representation, 3);  // QUATERNION_DELTA
  EXPECT_EQ(ValidateCommand(mode), Error::kNone);
  SetRawEnum(mode.action.set_representation.representation, 4);
  EXPECT_EQ(ValidateCommand(mode), Error::kInvalidArgs);

  // Enum values outside the enumerators arrive from the wire as integers
  // and are rejected: CalibrationState.phase 9, NodeStatus.stream_mode 100,
  // CommandResponse.status 5, CommandAck.status -1 (10-octet varint).
  bsn_CalibrationState calibration{};
  EXPECT_EQ(Parse({0x08, 0x09}, calibration), Error::kInvalidArgs);
  EXPECT_EQ(Parse({0x08, 0x03, 0x40, 0x07}, calibration), Error::kNone);   // REJECTED, solver 7
  EXPECT_EQ(Parse({0x40, 0x05}, calibration), Error::kInvalidArgs);        // solver 5
  bsn_NodeStatus status{};
  EXPECT_EQ(Parse({0x20, 0x64}, status), Error::kInvalidArgs);
  bsn_CommandResponse response{};
  EXPECT_EQ(Parse({0x18, 0x05}, response), Error::kInvalidArgs);
  EXPECT_EQ(Parse({0x10, 0x01}, response), Error::kInvalidArgs);           // type 1: no such command
  EXPECT_EQ(Parse({0x10, 0x0B, 0x18, 0x04}, response), Error::kNone);
  bsn_CommandAck ack{};
  EXPECT_EQ(Parse({0x10, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x01}, ack), Error::kParse);
  EXPECT_EQ(Parse({0x10, 0x05}, ack), Error::kInvalidArgs);
  // A HostCommand forwarding an invalid Command (rate 300 Hz) is invalid.
  bsn_HostCommand host{};
  EXPECT_EQ(Parse({0x1A, 0x07, 0x12, 0x05, 0x22, 0x03, 0x08, 0xAC, 0x02}, host), Error::kInvalidArgs);
  EXPECT_EQ(Parse({0x1A, 0x07, 0x12, 0x05, 0x22, 0x03, 0x08, 0xC8, 0x01}, host), Error::kNone);  // 200 Hz

  // Write refuses, Parse reports the same rule for received bytes.
  size_t length = 0;
  uint8_t buffer[128];
  command.action.set_rate.rate_hz = 300;
  EXPECT_EQ(WriteMessage(command, MutableByteView(buffer, sizeof(buffer)), length), Error::kInvalidArgs);
  bsn_Command parsed{};
  EXPECT_EQ(Parse({0x08, 0x01, 0x22, 0x03, 0x08, 0xAC, 0x02}, parsed), Error::kInvalidArgs);  // rate 300
}

}  // namespace
}  // namespace app
}  // namespace bsn
