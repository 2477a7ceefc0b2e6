// The BSN schedule's beacon payload (layout, group-ACK bitmap, malformed
// input) and its admission arithmetic (slot lengths from 802.15.4-2006
// airtime, refusal with the reason and the shortfall).
#include <gtest/gtest.h>

#include <vector>

#include "bsn/mac/beacon/bsn_admission.hpp"
#include "bsn/mac/beacon/bsn_schedule_payload.hpp"

namespace bsn::mac {
namespace {

std::vector<uint8_t> Encode(const BsnSchedule& aSchedule) {
  uint8_t buffer[64];
  uint8_t length = 0;
  EXPECT_EQ(WriteBsnSchedule(aSchedule, MutableByteView(buffer, sizeof(buffer)), length), Error::kNone);
  return std::vector<uint8_t>(buffer, buffer + length);
}

TEST(BsnSchedulePayload, DenseLayoutOctetsAsDocumented) {
  BsnSchedule s;
  s.slotLengthUnits = 75;       // 2400 us
  s.slotAreaStartUnits = 240;   // 7680 us: end of CAP slot 7 at SO 0
  s.retxSlots = 2;
  s.dataSlots = 3;
  s.retxOwner[0] = 1;
  s.retxOwner[1] = kBsnNoOwner;
  s.ackBits = 5;
  s.SetAck(0);
  s.SetAck(2);
  s.SetAck(4);
  const std::vector<uint8_t> expected{0x01, 0x4b, 0xf0, 0x00, 0x02, 0x03, 0x01, 0xff, 0x05, 0x15};
  EXPECT_EQ(Encode(s), expected);
  EXPECT_EQ(s.EncodedLength(), expected.size());

  BsnSchedule parsed;
  ASSERT_EQ(ParseBsnSchedule(ByteView(expected.data(), expected.size()), parsed), Error::kNone);
  EXPECT_FALSE(parsed.ownerTable);
  EXPECT_EQ(parsed.SlotCount(), 5);
  EXPECT_EQ(parsed.OwnerOf(0), 1);
  EXPECT_EQ(parsed.OwnerOf(1), kBsnNoOwner);
  EXPECT_EQ(parsed.OwnerOf(2), 0);  // dense: data slot i is stream i
  EXPECT_EQ(parsed.OwnerOf(4), 2);
  EXPECT_EQ(parsed.DataSlotOf(1), 3);
  EXPECT_EQ(parsed.SlotOffsetUs(0), 7680);
  EXPECT_EQ(parsed.SlotOffsetUs(3), 7680 + 3 * 2400);
  const bool acks[5] = {true, false, true, false, true};
  for (uint8_t i = 0; i < 5; ++i) EXPECT_EQ(parsed.Acked(i), acks[i]) << int(i);
  EXPECT_FALSE(parsed.Acked(5));  // beyond the ACK bits
}

TEST(BsnSchedulePayload, OwnerTableAndWideBitmapRoundTrip) {
  BsnSchedule s;
  s.ownerTable = true;
  s.secured = true;
  s.slotLengthUnits = 90;
  s.slotAreaStartUnits = 480;
  s.retxSlots = 3;
  s.dataSlots = 20;
  for (uint8_t i = 0; i < 3; ++i) s.retxOwner[i] = static_cast<uint8_t>(40 + i);
  for (uint8_t i = 0; i < 20; ++i) s.dataOwner[i] = static_cast<uint8_t>(63 - 2 * i);
  s.ackBits = 23;
  for (uint8_t i = 0; i < 23; i += 3) s.SetAck(i);
  const std::vector<uint8_t> bytes = Encode(s);
  ASSERT_EQ(bytes.size(), 7u + 3 + 20 + 3);
  EXPECT_EQ(bytes[0], 0x31);  // version 1, owner table, secured
  BsnSchedule parsed;
  ASSERT_EQ(ParseBsnSchedule(ByteView(bytes.data(), bytes.size()), parsed), Error::kNone);
  EXPECT_TRUE(parsed.secured);
  for (uint8_t i = 0; i < 20; ++i) EXPECT_EQ(parsed.OwnerOf(static_cast<uint8_t>(3 + i)), 63 - 2 * i);
  EXPECT_EQ(parsed.DataSlotOf(61), 4);
  for (uint8_t i = 0; i < 23; ++i) EXPECT_EQ(parsed.Acked(i), i % 3 == 0) << int(i);
}

TEST(BsnSchedulePayload, WriterClearsBitsPastTheCount) {
  BsnSchedule s;
  s.slotLengthUnits = 10;
  s.dataSlots = 2;
  s.ackBits = 2;
  s.ack[0] = 0xff;
  const std::vector<uint8_t> bytes = Encode(s);
  EXPECT_EQ(bytes.back(), 0x03);
}

TEST(BsnSchedulePayload, MalformedInputIsRefused) {
  const std::vector<uint8_t> good{0x01, 0x4b, 0xf0, 0x00, 0x02, 0x03, 0x01, 0xff, 0x05, 0x15};
  BsnSchedule parsed;
  for (size_t cut = 0; cut < good.size(); ++cut) {
    EXPECT_EQ(ParseBsnSchedule(ByteView(good.data(), cut), parsed), Error::kTruncated) << cut;
  }
  auto with = [&](size_t aIndex, uint8_t aValue) {
    std::vector<uint8_t> bytes = good;
    bytes[aIndex] = aValue;
    return ParseBsnSchedule(ByteView(bytes.data(), bytes.size()), parsed);
  };
  EXPECT_EQ(with(0, 0x02), Error::kParse);  // version 2
  EXPECT_EQ(with(0, 0x41), Error::kParse);  // reserved bit
  EXPECT_EQ(with(1, 0x00), Error::kParse);  // slots of no length
  EXPECT_EQ(with(4, 17), Error::kParse);    // more retransmission slots than kBsnMaxRetxSlots
  EXPECT_EQ(with(5, 65), Error::kParse);    // more data slots than kBsnMaxStreams
  EXPECT_EQ(with(6, 64), Error::kParse);    // owner index out of range
  EXPECT_EQ(with(8, 81), Error::kParse);    // ACK bits beyond every slot
  // An owner table naming a stream twice.
  const std::vector<uint8_t> twice{0x11, 0x4b, 0xf0, 0x00, 0x00, 0x02, 0x07, 0x07, 0x00};
  EXPECT_EQ(ParseBsnSchedule(ByteView(twice.data(), twice.size()), parsed), Error::kParse);
  // Nothing is left half-written on failure.
  BsnSchedule untouched;
  untouched.slotLengthUnits = 99;
  EXPECT_NE(ParseBsnSchedule(ByteView(twice.data(), twice.size()), untouched), Error::kNone);
  EXPECT_EQ(untouched.slotLengthUnits, 99);
}

TEST(BsnSchedulePayload, WriterRefusesCountsOverCapacityAndShortBuffers) {
  BsnSchedule s;
  s.slotLengthUnits = 10;
  s.retxSlots = kBsnMaxRetxSlots + 1;
  uint8_t buffer[64];
  uint8_t length = 0;
  EXPECT_EQ(WriteBsnSchedule(s, MutableByteView(buffer, sizeof(buffer)), length), Error::kInvalidArgs);
  s.retxSlots = 2;
  s.dataSlots = 4;
  s.ackBits = 6;
  EXPECT_EQ(WriteBsnSchedule(s, MutableByteView(buffer, 8), length), Error::kNoBufs);
}

// 100 Hz orientation stream at BO 2 (BI = 960 * 4 symbols = 61 440 us):
// ceil(100 * 0.06144) = 7 samples per batch, MSDU 6 + 8 + 6 * 4 = 38 octets,
// MPDU 38 + 9 = 47, airtime (6 + 47) * 32 = 1696 us, + LIFS 40 symbols
// (640 us, MPDU > aMaxSIFSFrameSize 18) + guard 32 us = 2368 us (74 units).
// The slot area starts at the end of CAP slot 7 at SO 0 (8 * 960 us =
// 7680 us) and must end one aTurnaroundTime (192 us) before the next beacon.
TEST(BsnAdmission, SlotArithmeticAndRefusalWithShortfall) {
  BsnScheduleConfig config;
  config.standardIfs = true;
  ASSERT_EQ(BsnSchedulePlan::Validate(config), Error::kNone);
  BsnSchedulePlan plan(config);
  const BsnStreamRequest request{100, 6, 8, 4};
  const BsnAdmission first = plan.Admit(0x0100, request);
  ASSERT_EQ(first.status, BsnAdmissionStatus::kAdmitted);
  EXPECT_EQ(first.stream, 0);
  EXPECT_EQ(first.samplesPerBatch, 7);
  EXPECT_EQ(first.msduOctets, 38);
  EXPECT_EQ(first.slotUs, 2368);
  EXPECT_EQ(first.availableUs, 61440 - 192);
  EXPECT_EQ(BsnFrameSlotUs(38, false, 32, true), 2368);
  // (61248 - 7680) / 2368 = 22.6: 22 slots, 2 of them for retransmissions.
  for (uint16_t i = 1; i < 20; ++i) {
    const BsnAdmission more = plan.Admit(static_cast<ShortAddress>(0x0100 + i), request);
    ASSERT_EQ(more.status, BsnAdmissionStatus::kAdmitted) << i;
    EXPECT_EQ(more.stream, i);
  }
  const BsnAdmission refused = plan.Admit(0x0200, request);
  EXPECT_EQ(refused.status, BsnAdmissionStatus::kSuperframeFull);
  EXPECT_STREQ(BsnAdmissionStatusToString(refused.status), "superframe_full");
  EXPECT_EQ(refused.neededUs, 7680 + 23 * 2368);
  EXPECT_EQ(refused.shortfallUs, 7680 + 23 * 2368 - 61248);  // 896 us
  EXPECT_EQ(refused.stream, kBsnNoOwner);
  EXPECT_EQ(plan.StreamCount(), 20);
  EXPECT_EQ(plan.StreamOf(0x0200), kBsnNoOwner);
  EXPECT_EQ(plan.Admit(0x0105, request).status, BsnAdmissionStatus::kAlreadyAdmitted);
}

// The default gap: aTurnaroundTime 12 symbols (192 us) instead of LIFS:
// 1696 + 192 + 32 = 1920 us (60 units); (61248 - 7680) / 1920 = 27.9 ->
// 27 slots, 25 nodes with R = 2, the 26th short by 7680 + 28 * 1920 - 61248.
TEST(BsnAdmission, TurnaroundGapIsTheDefault) {
  BsnScheduleConfig config;
  EXPECT_FALSE(config.standardIfs);
  BsnSchedulePlan plan(config);
  const BsnStreamRequest request{100, 6, 8, 4};
  EXPECT_EQ(BsnFrameSlotUs(38, false, 32), 1920);
  for (uint16_t i = 0; i < 25; ++i) {
    const BsnAdmission more = plan.Admit(static_cast<ShortAddress>(0x0100 + i), request);
    ASSERT_EQ(more.status, BsnAdmissionStatus::kAdmitted) << i;
    EXPECT_EQ(more.slotUs, 1920);
  }
  const BsnAdmission refused = plan.Admit(0x0200, request);
  EXPECT_EQ(refused.status, BsnAdmissionStatus::kSuperframeFull);
  EXPECT_EQ(refused.shortfallUs, 192);
  // The room a node's batch has in that slot: exactly the admitted 38
  // octets (39 would need 32 us more), LIFS leaves 14 fewer.
  EXPECT_EQ(BsnSlotMsduCapacity(1920, false, 32, false), 38);
  EXPECT_EQ(BsnSlotMsduCapacity(1920, false, 32, true), 24);
  EXPECT_EQ(BsnSlotMsduCapacity(10000, true, 32, false), kBsnMaxMsdu - kBsnSecurityOverhead);
  EXPECT_EQ(BsnOwnIfsUs(18), 192);  // SIFS 12 symbols up to aMaxSIFSFrameSize
  EXPECT_EQ(BsnOwnIfsUs(19), 640);  // LIFS 40 symbols above
}

TEST(BsnAdmission, SecurityOverheadCostsSlots) {
  BsnScheduleConfig config;
  config.standardIfs = true;
  config.secured = true;
  BsnSchedulePlan plan(config);
  const BsnStreamRequest request{100, 6, 8, 4};
  // MPDU 47 + 9 (aux header 5 with key id mode 0, MIC-32 4) = 56:
  // 62 * 32 + 640 + 32 = 2656 us; (61248 - 7680) / 2656 = 20.2 -> 20 slots,
  // 2 for retransmissions -> 18 nodes.
  uint16_t admitted = 0;
  BsnAdmission last;
  while ((last = plan.Admit(static_cast<ShortAddress>(0x0100 + admitted), request)).status ==
         BsnAdmissionStatus::kAdmitted) {
    EXPECT_EQ(last.slotUs, 2656);
    ++admitted;
  }
  EXPECT_EQ(admitted, 18);
  EXPECT_EQ(last.status, BsnAdmissionStatus::kSuperframeFull);
  EXPECT_EQ(last.shortfallUs, 7680 + 21 * 2656 - 61248);
}

TEST(BsnAdmission, RefusesBadRequestsAndOversizeBatches) {
  BsnSchedulePlan plan(BsnScheduleConfig{});
  EXPECT_EQ(plan.Admit(1, BsnStreamRequest{0, 6, 8, 4}).status, BsnAdmissionStatus::kInvalidRequest);
  EXPECT_EQ(plan.Admit(1, BsnStreamRequest{100, 6, 0, 4}).status, BsnAdmissionStatus::kInvalidRequest);
  // 200 Hz raw 9-axis (12 octets a sample): 13 samples, 6 + 8 + 12 * 12 = 158 > 118.
  const BsnAdmission tooLong = plan.Admit(1, BsnStreamRequest{200, 6, 8, 12});
  EXPECT_EQ(tooLong.status, BsnAdmissionStatus::kFrameTooLong);
  EXPECT_STREQ(BsnAdmissionStatusToString(tooLong.status), "frame_too_long");
  EXPECT_EQ(tooLong.msduOctets, 158);
  EXPECT_EQ(plan.StreamCount(), 0);  // nothing admitted on refusal
}

TEST(BsnAdmission, ConfigValidation) {
  BsnScheduleConfig config;
  config.finalCapSlot = 6;  // 7 * 960 us = 6720 us < aMinCAPLength 7040 us
  EXPECT_EQ(BsnSchedulePlan::Validate(config), Error::kInvalidArgs);
  config = BsnScheduleConfig{};
  config.superframeOrder = 3;
  config.beaconOrder = 2;
  EXPECT_EQ(BsnSchedulePlan::Validate(config), Error::kInvalidArgs);
  config = BsnScheduleConfig{};
  config.retxSlots = kBsnMaxRetxSlots + 1;
  EXPECT_EQ(BsnSchedulePlan::Validate(config), Error::kInvalidArgs);
}

TEST(BsnAdmission, ReleaseLeavesAHoleThatTheOwnerTableRemoves) {
  BsnSchedulePlan plan(BsnScheduleConfig{});
  const BsnStreamRequest request{60, 6, 8, 4};
  for (uint16_t i = 0; i < 5; ++i) ASSERT_EQ(plan.Admit(static_cast<ShortAddress>(0x10 + i), request).status, BsnAdmissionStatus::kAdmitted);
  BsnSchedule layout;
  plan.FillLayout(layout);
  EXPECT_FALSE(layout.ownerTable);
  EXPECT_EQ(layout.dataSlots, 5);
  ASSERT_EQ(plan.Release(0x12), Error::kNone);
  EXPECT_EQ(plan.Release(0x12), Error::kNotFound);
  plan.FillLayout(layout);
  EXPECT_TRUE(layout.ownerTable);
  ASSERT_EQ(layout.dataSlots, 4);
  EXPECT_EQ(layout.DataSlotOf(2), kBsnNoOwner);
  EXPECT_EQ(layout.DataSlotOf(3), layout.retxSlots + 2);
  // The next stream takes the free index back.
  EXPECT_EQ(plan.Admit(0x99, request).stream, 2);
  plan.FillLayout(layout);
  EXPECT_FALSE(layout.ownerTable);
}

}  // namespace
}  // namespace bsn::mac
