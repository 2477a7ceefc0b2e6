// Slot-frame batches: the node's SlotBatchWriter leaves out of its
// OrientationDeltaBatch what the schedule implies (period, first-sample
// time, the index except at resynchronisation points, unchanged flags, the
// dropped component's own field); the coordinator's BsnSlotBatchRestorer
// rebuilds the standard message byte for byte, checked through nanopb
// against the node's full encoding.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/app/slot_batch_writer.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"
#include "bsn/stack/protobuf_wire.hpp"
#include "bsn/stack/random.hpp"

namespace bsn::mac::test {
namespace {

constexpr uint32_t kPeriodUs = 10000;     // 100 Hz
constexpr uint32_t kSample0Us = 4000123;  // the node's sampling phase in network time
constexpr uint32_t kCalibrated = bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED;
constexpr uint32_t kDisturbed = bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE;

// A slow turn about a tilted axis; aLargest is the component near 1 (the
// one the delta coding leaves out).
app::Quaternion Attitude(uint32_t aIndex, uint32_t aLargest = 0) {
  const float angle = 0.02f * static_cast<float>(aIndex);
  const float s = std::sin(angle / 2);
  float c[4] = {std::cos(angle / 2), 0.6f * s, 0.0f, 0.8f * s};
  std::swap(c[0], c[aLargest]);
  return app::Quaternion{c[0], c[1], c[2], c[3]};
}

// The batch the node would send outside the schedule (every field), and the
// slot frame its stream's writer makes of it instead.
struct NodeBatch {
  std::vector<uint8_t> full;
  std::vector<uint8_t> slot;
  bsn_OrientationDeltaBatch batch = bsn_OrientationDeltaBatch_init_zero;
};

NodeBatch Encode(app::SlotBatchWriter& aWriter, uint32_t aFirst, uint32_t aCount, uint32_t aFlags = kCalibrated,
                 uint32_t aLargest = 0) {
  NodeBatch out;
  app::DeltaBatchEncoder encoder;
  encoder.Start(aFirst, kPeriodUs, kSample0Us + aFirst * kPeriodUs);
  encoder.SetFlags(aFlags);
  for (uint32_t k = 0; k < aCount; ++k) EXPECT_EQ(encoder.Append(Attitude(aFirst + k, aLargest)), Error::kNone);
  out.batch = encoder.GetBatch();
  uint8_t buffer[app::kMaxAppPayload];
  size_t length = 0;
  EXPECT_EQ(app::WriteMessage(out.batch, MutableByteView(buffer, sizeof(buffer)), length), Error::kNone);
  out.full.assign(buffer, buffer + length);
  const size_t expected = aWriter.Size(out.batch);
  EXPECT_EQ(aWriter.Write(out.batch, MutableByteView(buffer, sizeof(buffer)), length), Error::kNone);
  EXPECT_EQ(length, expected);
  out.slot.assign(buffer, buffer + length);
  return out;
}

// What the restorer makes of a slot frame (kNone expected), as a vector.
std::vector<uint8_t> Restore(BsnSlotBatchRestorer& aRestorer, const std::vector<uint8_t>& aSlot,
                             BsnSlotBatchHeader& aHeader) {
  uint8_t restored[app::kMaxAppPayload + kBsnSlotBatchRestoredOctets];
  uint16_t length = 0;
  EXPECT_EQ(aRestorer.Restore(ByteView(aSlot.data(), aSlot.size()), MutableByteView(restored, sizeof(restored)), length,
                              aHeader),
            Error::kNone);
  return std::vector<uint8_t>(restored, restored + length);
}

TEST(BsnSlotBatch, CoordinatorRebuildsIndexPeriodTimeFlagsAndDroppedComponentExactly) {
  app::SlotBatchWriter writer;
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  // Batches of one interval (7 samples at 100 Hz, BO 2), one cut short by
  // the slot's room (overflow: 3) and its remainder (4); the flags change
  // twice (a magnetic disturbance comes and goes, then no calibration at
  // all: field 4 left out of the full message); every dropped component.
  struct Step {
    uint32_t count, flags, largest;
  };
  const Step steps[] = {{7, kCalibrated, 0},  {7, kCalibrated, 1}, {3, kCalibrated | kDisturbed, 1},
                        {4, kCalibrated | kDisturbed, 2}, {7, kCalibrated, 3}, {7, 0, 0}, {7, 0, 2}};
  uint32_t first = 5000;  // a stream starts at the node's running sample count
  for (size_t b = 0; b < sizeof(steps) / sizeof(steps[0]); ++b) {
    const bool carries = b == 0;
    EXPECT_EQ(writer.CarriesIndexNext(), carries) << b;
    const NodeBatch batch = Encode(writer, first, steps[b].count, steps[b].flags, steps[b].largest);
    ASSERT_EQ(batch.batch.dropped_component, steps[b].largest) << b;
    // Left out: period and time always, the index except in the first
    // batch, the flags unless they changed, the dropped component's field
    // (it rides in the values' field number).
    const bool flagsChanged = b == 0 || steps[b].flags != steps[b - 1].flags;
    const uint32_t change = steps[b].flags ^ (b == 0 ? 0 : steps[b - 1].flags);
    const size_t leftOut = (carries ? 0 : wire::Uint32FieldLength(1, first)) + wire::Uint32FieldLength(2, kPeriodUs) +
                           wire::Uint32FieldLength(3, kSample0Us + first * kPeriodUs) +
                           wire::Uint32FieldLength(4, steps[b].flags) + wire::Uint32FieldLength(5, steps[b].largest);
    const size_t added = flagsChanged ? wire::Uint32FieldLength(4, change) : 0;
    EXPECT_EQ(batch.slot.size(), batch.full.size() - leftOut + added) << b;
    BsnSlotBatchHeader header;
    const std::vector<uint8_t> restored = Restore(restorer, batch.slot, header);
    EXPECT_EQ(header.firstSampleIndex, first);
    EXPECT_EQ(header.samplePeriodUs, kPeriodUs);
    EXPECT_EQ(header.firstSampleTimeUs, kSample0Us + first * kPeriodUs);
    EXPECT_EQ(header.flags, steps[b].flags);
    EXPECT_EQ(header.droppedComponent, steps[b].largest);
    EXPECT_EQ(header.samples, steps[b].count);
    EXPECT_EQ(header.indexCarried, carries);
    // Byte for byte what the node encodes with every field (nanopb writes
    // fields in number order and leaves zero scalars out, as the restorer).
    EXPECT_EQ(restored, batch.full) << b;
    EXPECT_LE(restored.size(), batch.slot.size() + kBsnSlotBatchRestoredOctets);
    bsn_OrientationDeltaBatch parsed = bsn_OrientationDeltaBatch_init_zero;
    ASSERT_EQ(app::ParseMessage(ByteView(restored.data(), restored.size()), parsed), Error::kNone);
    EXPECT_EQ(parsed.first_sample_index, first);
    EXPECT_EQ(parsed.first_sample_time_us, kSample0Us + first * kPeriodUs);
    EXPECT_EQ(parsed.flags, steps[b].flags);
    EXPECT_EQ(parsed.values_count, 3 * steps[b].count);
    first += steps[b].count;
  }
  EXPECT_EQ(restorer.NextIndex(), first);
}

TEST(BsnSlotBatch, StreamStartingAtIndexZeroCarriesItExplicitly) {
  app::SlotBatchWriter writer;
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  const NodeBatch batch = Encode(writer, 0, 7);
  // proto3 would leave a zero index out; the slot form writes it, so a
  // batch that carries its index always says so.
  EXPECT_EQ(batch.slot[0], 0x08);
  EXPECT_EQ(batch.slot[1], 0x00);
  BsnSlotBatchHeader header;
  EXPECT_EQ(Restore(restorer, batch.slot, header), batch.full);
  EXPECT_TRUE(header.indexCarried);
  EXPECT_EQ(header.firstSampleIndex, 0u);
}

TEST(BsnSlotBatch, AfterALossOnlyABatchCarryingItsIndexResynchronises) {
  app::SlotBatchWriter writer;
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  BsnSlotBatchHeader header;
  const NodeBatch first = Encode(writer, 0, 7, kCalibrated);
  EXPECT_EQ(Restore(restorer, first.slot, header), first.full);
  const NodeBatch disturbed = Encode(writer, 7, 7, kCalibrated | kDisturbed);
  EXPECT_EQ(Restore(restorer, disturbed.slot, header), disturbed.full);
  // The next batches never reach the coordinator; it reports them lost.
  (void)Encode(writer, 14, 7, kCalibrated);
  restorer.MarkLost();
  // A batch coded against flags the coordinator never saw is refused.
  const NodeBatch blind = Encode(writer, 21, 7, kCalibrated);
  uint8_t out[160];
  uint16_t length = 0;
  EXPECT_EQ(restorer.Restore(ByteView(blind.slot.data(), blind.slot.size()), MutableByteView(out, sizeof(out)), length,
                             header),
            Error::kNotFound);
  // The node dropped a batch from its full ring: the next carries its index
  // and its flags against 0, so the stale reference does not matter.
  writer.CarryIndexNext();
  const NodeBatch resync = Encode(writer, 35, 7, kCalibrated);
  EXPECT_EQ(Restore(restorer, resync.slot, header), resync.full);
  EXPECT_TRUE(header.indexCarried);
  EXPECT_EQ(header.flags, kCalibrated);
  EXPECT_EQ(header.firstSampleTimeUs, kSample0Us + 35 * kPeriodUs);
  EXPECT_EQ(restorer.NextIndex(), 42u);
  // And the stream goes on from there without index or flags.
  const NodeBatch next = Encode(writer, 42, 7, kCalibrated);
  EXPECT_EQ(next.slot[0], wire::Tag(app::kSlotFieldValuesWDropped, wire::kWireLength));
  EXPECT_EQ(Restore(restorer, next.slot, header), next.full);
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
  EXPECT_EQ(restore({0x10, 0x90, 0x4e, 0x32, 0x03, 2, 4, 6}), Error::kParse);  // a period: not a slot batch
  EXPECT_EQ(restore({0x18, 0x01, 0x32, 0x03, 2, 4, 6}), Error::kParse);        // a time
  EXPECT_EQ(restore({0x28, 0x01, 0x32, 0x03, 2, 4, 6}), Error::kParse);        // dropped component in field 5
  EXPECT_EQ(restore({0x52, 0x03, 2, 4, 6}), Error::kParse);                    // values in field 10
  EXPECT_EQ(restore({0x32, 0x03, 2, 4, 6, 0x3a, 0x03, 2, 4, 6}), Error::kParse);  // values twice
  EXPECT_EQ(restore({0x08, 0x01, 0x08, 0x02, 0x32, 0x03, 2, 4, 6}), Error::kParse);  // index twice
  EXPECT_EQ(restore({0x20, 0x01}), Error::kParse);                  // no samples
  EXPECT_EQ(restore({0x32, 0x00}), Error::kParse);                  // an empty values field
  EXPECT_EQ(restore({0x32, 0x02, 0x02, 0x04}), Error::kParse);      // 2 values: not whole samples
  EXPECT_EQ(restore({0x32, 0x05, 0x02, 0x04}), Error::kParse);      // packed field cut short
  EXPECT_EQ(restore({0x32, 0x03, 2, 4, 0x80}), Error::kParse);      // a value cut short
  EXPECT_EQ(restore({0x20, 0x80}), Error::kParse);                  // varint cut short
  EXPECT_EQ(restore({0x2d, 0, 0, 0, 0}), Error::kParse);            // fixed32: not in the message
  app::SlotBatchWriter writer;
  const NodeBatch good = Encode(writer, 0, 7);
  EXPECT_EQ(restore(good.slot, 10), Error::kNoBufs);
  EXPECT_EQ(restorer.NextIndex(), 0u);
  EXPECT_EQ(restore(good.slot), Error::kNone);
  EXPECT_EQ(restorer.NextIndex(), 7u);
}

// Random streams: orientations wandering so that every component takes its
// turn as the largest, flags changing now and then, batches of 1-12
// samples written whole or cut to a random slot room, and now and then a
// batch lost for good (the node carries the index next). Every batch the
// coordinator restores is byte for byte the full message of the same
// samples.
TEST(BsnSlotBatch, RandomStreamsRebuildExactly) {
  const uint32_t flagSets[] = {0, kCalibrated, kCalibrated | kDisturbed, kCalibrated | 4u, kDisturbed | 4u};
  size_t restoredBatches = 0;
  size_t cutBatches = 0;
  size_t resyncs = 0;
  uint32_t droppedSeen = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    Rng rng(seed);
    app::SlotBatchWriter writer;
    BsnSlotBatchRestorer restorer;
    restorer.Configure(kPeriodUs, kSample0Us);
    float q[4] = {1, 0, 0, 0};
    uint32_t next = rng.Uniform(100000);
    uint32_t flags = kCalibrated;
    for (int b = 0; b < 60; ++b) {
      // The next samples: small steps, now and then a large turn.
      std::vector<app::Quaternion> samples;
      const uint32_t count = 1 + rng.Uniform(12);
      for (uint32_t k = 0; k < count; ++k) {
        const float step = rng.Bernoulli(0.05) ? 0.8f : 0.01f;
        for (float& c : q) c += step * static_cast<float>(rng.NextGaussian());
        samples.push_back(app::Quaternion{q[0], q[1], q[2], q[3]});
      }
      if (rng.Bernoulli(0.2)) flags = flagSets[rng.Uniform(5)];
      const bool lostForGood = rng.Bernoulli(0.1);
      const size_t room = rng.Bernoulli(0.5) ? 8 + rng.Uniform(40) : 90;
      uint8_t slot[90];
      size_t length = 0;
      size_t taken = 0;
      const Error written = writer.WriteSamples(samples.data(), samples.size(), next, flags,
                                                MutableByteView(slot, room), length, taken);
      if (written == Error::kNoBufs) continue;  // not even one sample fits that room
      ASSERT_EQ(written, Error::kNone) << seed << " " << b;
      ASSERT_LE(length, room);
      ASSERT_GE(taken, 1u);
      cutBatches += taken < samples.size() ? 1 : 0;
      // The same samples with every field, as the node would send them outside the schedule.
      app::DeltaBatchEncoder encoder;
      encoder.Start(next, kPeriodUs, kSample0Us + next * kPeriodUs);
      encoder.SetFlags(flags);
      for (size_t k = 0; k < taken; ++k) ASSERT_EQ(encoder.Append(samples[k]), Error::kNone);
      uint8_t full[app::kMaxAppPayload];
      size_t fullLength = 0;
      ASSERT_EQ(app::WriteMessage(encoder.GetBatch(), MutableByteView(full, sizeof(full)), fullLength), Error::kNone);
      droppedSeen |= 1u << encoder.GetBatch().dropped_component;
      next += static_cast<uint32_t>(taken);
      if (lostForGood) {
        // Never reaches the coordinator, which reports the gap; the node
        // dropped it from its ring, so its next batch carries the index.
        restorer.MarkLost();
        writer.CarryIndexNext();
        ++resyncs;
        continue;
      }
      BsnSlotBatchHeader header;
      EXPECT_EQ(Restore(restorer, std::vector<uint8_t>(slot, slot + length), header),
                std::vector<uint8_t>(full, full + fullLength))
          << seed << " " << b;
      ++restoredBatches;
    }
  }
  EXPECT_GT(restoredBatches, 900u);
  EXPECT_GT(cutBatches, 50u);  // the overflow rule was exercised
  EXPECT_GT(resyncs, 50u);
  EXPECT_EQ(droppedSeen, 0xfu);  // every component was left out somewhere
}

TEST(SlotBatchWriter, WritesTheLongestPrefixThatFitsTheSlotAndKeepsTheRest) {
  std::vector<app::Quaternion> samples;
  for (uint32_t i = 0; i < 20; ++i) samples.push_back(Attitude(i));
  app::SlotBatchWriter writer;
  BsnSlotBatchRestorer restorer;
  restorer.Configure(kPeriodUs, kSample0Us);
  constexpr size_t kRoom = 16;
  uint8_t slot[kRoom];
  size_t length = 0;
  size_t taken = 0;
  ASSERT_EQ(writer.WriteSamples(samples.data(), samples.size(), 100, kCalibrated, MutableByteView(slot, kRoom), length,
                                taken),
            Error::kNone);
  ASSERT_GT(taken, 1u);
  ASSERT_LT(taken, samples.size());
  EXPECT_LE(length, kRoom);
  // One more sample would not have fitted.
  app::SlotBatchWriter fresh;
  uint8_t larger[64];
  size_t longer = 0;
  size_t all = 0;
  ASSERT_EQ(fresh.WriteSamples(samples.data(), taken + 1, 100, kCalibrated, MutableByteView(larger, sizeof(larger)),
                               longer, all),
            Error::kNone);
  EXPECT_EQ(all, taken + 1);
  EXPECT_GT(longer, kRoom);
  // The rest goes in the next batch of the stream, without index.
  uint8_t second[64];
  size_t secondLength = 0;
  size_t secondTaken = 0;
  ASSERT_EQ(writer.WriteSamples(samples.data() + taken, samples.size() - taken, static_cast<uint32_t>(100 + taken),
                                kCalibrated, MutableByteView(second, sizeof(second)), secondLength, secondTaken),
            Error::kNone);
  EXPECT_EQ(secondTaken, samples.size() - taken);
  BsnSlotBatchHeader header;
  EXPECT_FALSE(Restore(restorer, std::vector<uint8_t>(slot, slot + length), header).empty());
  EXPECT_EQ(header.firstSampleIndex, 100u);
  EXPECT_EQ(header.samples, taken);
  EXPECT_FALSE(Restore(restorer, std::vector<uint8_t>(second, second + secondLength), header).empty());
  EXPECT_FALSE(header.indexCarried);
  EXPECT_EQ(header.firstSampleIndex, 100u + taken);
  EXPECT_EQ(restorer.NextIndex(), 120u);
}

TEST(SlotBatchWriter, RefusesWhatItCannotWriteAndStaysWhereItWas) {
  app::SlotBatchWriter writer;
  const app::Quaternion one[1] = {Attitude(0)};
  uint8_t tiny[3];
  size_t length = 7;
  size_t taken = 7;
  EXPECT_EQ(writer.WriteSamples(one, 1, 9, kCalibrated, MutableByteView(tiny, sizeof(tiny)), length, taken),
            Error::kNoBufs);
  EXPECT_EQ(length, 0u);
  EXPECT_EQ(taken, 0u);
  EXPECT_TRUE(writer.CarriesIndexNext());
  const app::Quaternion zero[1] = {app::Quaternion{0, 0, 0, 0}};
  uint8_t room[32];
  EXPECT_EQ(writer.WriteSamples(zero, 1, 9, kCalibrated, MutableByteView(room, sizeof(room)), length, taken),
            Error::kInvalidArgs);
  bsn_OrientationDeltaBatch empty = bsn_OrientationDeltaBatch_init_zero;
  EXPECT_EQ(writer.Write(empty, MutableByteView(room, sizeof(room)), length), Error::kInvalidArgs);
  bsn_OrientationDeltaBatch badDropped = bsn_OrientationDeltaBatch_init_zero;
  badDropped.values_count = 3;
  badDropped.dropped_component = 4;
  EXPECT_EQ(writer.Write(badDropped, MutableByteView(room, sizeof(room)), length), Error::kInvalidArgs);
  EXPECT_TRUE(writer.CarriesIndexNext());
}

}  // namespace
}  // namespace bsn::mac::test
