// Slot-frame batches: the node leaves out of its OrientationDeltaBatch what
// the schedule implies (period, first-sample time, and the index except at
// resynchronisation points); the coordinator rebuilds the standard message
// byte for byte, checked through nanopb against the node's full encoding.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"

namespace bsn::mac::test {
namespace {

constexpr uint32_t kPeriodUs = 10000;     // 100 Hz
constexpr uint32_t kSample0Us = 4000123;  // the node's sampling phase in network time

app::Quaternion Attitude(uint32_t aIndex) {
  const float angle = 0.02f * static_cast<float>(aIndex);  // a slow turn about a tilted axis
  const float s = std::sin(angle / 2);
  return app::Quaternion{std::cos(angle / 2), 0.6f * s, 0.0f, 0.8f * s};
}

// The batch the node would send outside the schedule (every field), and the
// slot frame it sends instead.
struct NodeBatch {
  std::vector<uint8_t> full;
  std::vector<uint8_t> slot;
};

NodeBatch Encode(uint32_t aFirst, uint32_t aCount, bool aCarryIndex) {
  NodeBatch out;
  for (int pass = 0; pass < 2; ++pass) {
    app::DeltaBatchEncoder encoder;
    const bool full = pass == 0;
    encoder.Start(full || aCarryIndex ? aFirst : 0, full ? kPeriodUs : 0, full ? kSample0Us + aFirst * kPeriodUs : 0);
    for (uint32_t k = 0; k < aCount; ++k) EXPECT_EQ(encoder.Append(Attitude(aFirst + k)), Error::kNone);
    uint8_t buffer[app::kMaxAppPayload];
    size_t length = 0;
    // The slot form has no period, so it is no valid standalone message
    // (WriteMessage would refuse it): the node encodes it unvalidated.
    if (full) {
      EXPECT_EQ(app::WriteMessage(encoder.GetBatch(), MutableByteView(buffer, sizeof(buffer)), length), Error::kNone);
    } else {
      EXPECT_EQ(app::EncodeFields(bsn_OrientationDeltaBatch_fields, &encoder.GetBatch(),
                                  MutableByteView(buffer, sizeof(buffer)), length),
                Error::kNone);
    }
    (full ? out.full : out.slot).assign(buffer, buffer + length);
  }
  return out;
}

TEST(BsnSlotBatch, CoordinatorRebuildsIndexPeriodAndTimeExactly) {
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  // Batches of one interval (7 samples at 100 Hz, BO 2), one cut short by
  // the slot's room (overflow: 3) and its remainder (4).
  const uint32_t counts[] = {7, 7, 3, 4, 7, 7};
  uint32_t first = 0;
  for (size_t b = 0; b < sizeof(counts) / sizeof(counts[0]); ++b) {
    const NodeBatch batch = Encode(first, counts[b], b == 0);
    // Period (tag + 2 octets) and time (tag + 4) are gone, the index
    // (tag + 1-2 octets) too after the first batch.
    EXPECT_LE(batch.slot.size() + 8, batch.full.size()) << b;
    uint8_t restored[app::kMaxAppPayload + kBsnSlotBatchRestoredOctets];
    uint16_t length = 0;
    BsnSlotBatchHeader header;
    ASSERT_EQ(restorer.Restore(ByteView(batch.slot.data(), batch.slot.size()),
                               MutableByteView(restored, sizeof(restored)), length, header),
              Error::kNone)
        << b;
    EXPECT_EQ(header.firstSampleIndex, first);
    EXPECT_EQ(header.samplePeriodUs, kPeriodUs);
    EXPECT_EQ(header.firstSampleTimeUs, kSample0Us + first * kPeriodUs);
    EXPECT_EQ(header.samples, counts[b]);
    EXPECT_EQ(header.indexCarried, b == 0 && first != 0);  // index 0 is not written (proto3)
    // Byte for byte what the node encodes with every field (nanopb writes
    // fields in number order, the prefix puts 1-3 first).
    EXPECT_EQ(std::vector<uint8_t>(restored, restored + length), batch.full) << b;
    bsn_OrientationDeltaBatch parsed = bsn_OrientationDeltaBatch_init_zero;
    ASSERT_EQ(app::ParseMessage(ByteView(restored, length), parsed), Error::kNone);
    EXPECT_EQ(parsed.first_sample_index, first);
    EXPECT_EQ(parsed.first_sample_time_us, kSample0Us + first * kPeriodUs);
    EXPECT_EQ(parsed.values_count, 3 * counts[b]);
    first += counts[b];
  }
  EXPECT_EQ(restorer.NextIndex(), first);
}

TEST(BsnSlotBatch, AfterALossOnlyABatchCarryingItsIndexResynchronises) {
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  uint8_t restored[160];
  uint16_t length = 0;
  BsnSlotBatchHeader header;
  const NodeBatch first = Encode(0, 7, true);
  ASSERT_EQ(restorer.Restore(ByteView(first.slot.data(), first.slot.size()), MutableByteView(restored, sizeof(restored)),
                             length, header),
            Error::kNone);
  restorer.MarkLost();  // the coordinator reported batches lost: the count is unknown
  const NodeBatch blind = Encode(21, 7, false);
  EXPECT_EQ(restorer.Restore(ByteView(blind.slot.data(), blind.slot.size()), MutableByteView(restored, sizeof(restored)),
                             length, header),
            Error::kNotFound);
  const NodeBatch resync = Encode(28, 7, true);  // the node dropped a batch: it carries the index
  ASSERT_EQ(restorer.Restore(ByteView(resync.slot.data(), resync.slot.size()),
                             MutableByteView(restored, sizeof(restored)), length, header),
            Error::kNone);
  EXPECT_TRUE(header.indexCarried);
  EXPECT_EQ(header.firstSampleTimeUs, kSample0Us + 28 * kPeriodUs);
  EXPECT_EQ(std::vector<uint8_t>(restored, restored + length), resync.full);
  EXPECT_EQ(restorer.NextIndex(), 35u);
}

TEST(BsnSlotBatch, MalformedSlotBatchesAreRefusedAndChangeNothing) {
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  uint8_t out[160];
  uint16_t length = 0;
  BsnSlotBatchHeader header;
  const auto restore = [&](std::vector<uint8_t> aMsdu, size_t aRoom = sizeof(out)) {
    return restorer.Restore(ByteView(aMsdu.data(), aMsdu.size()), MutableByteView(out, aRoom), length, header);
  };
  EXPECT_EQ(restore({0x10, 0x90, 0x4e}), Error::kParse);        // a period: not a slot batch
  EXPECT_EQ(restore({0x18, 0x01}), Error::kParse);              // a time
  EXPECT_EQ(restore({0x32, 0x02, 0x02, 0x04}), Error::kParse);  // 2 values: not whole samples
  EXPECT_EQ(restore({0x32, 0x05, 0x02, 0x04}), Error::kParse);  // packed field cut short
  EXPECT_EQ(restore({0x28, 0x80}), Error::kParse);              // varint cut short
  EXPECT_EQ(restore({0x2d, 0, 0, 0, 0}), Error::kParse);        // fixed32: not in the message
  const NodeBatch good = Encode(0, 7, true);
  EXPECT_EQ(restore(good.slot, 10), Error::kNoBufs);
  EXPECT_EQ(restorer.NextIndex(), 0u);
  EXPECT_EQ(restore(good.slot), Error::kNone);
  EXPECT_EQ(restorer.NextIndex(), 7u);
}

}  // namespace
}  // namespace bsn::mac::test
