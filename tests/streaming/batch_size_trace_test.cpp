// The measured batch sizes that drive the capacity bench: they are the
// app profile's own slot-form encoding of the fused body motion (checked by
// encoding the same samples with nanopb and rebuilding the full message on
// the coordinator side), deterministic, and shaped like body motion (about
// 4 octets per sample at 100 Hz, well under the worst case).
#include <gtest/gtest.h>

#include "batch_size_trace.hpp"
#include "bsn/app/delta_batch.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/app/slot_batch_writer.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"

namespace bsn::bench {
namespace {

TraceSpec ShortWalk() {
  TraceSpec spec;
  spec.body = TraceBody::kLowerBody7;
  spec.settleSeconds = 2.0;
  spec.seconds = 4.0;
  return spec;
}

TEST(BatchSizeTrace, SizesAreTheEncodedSlotFormBatches) {
  const BatchSizeTrace trace(100, ShortWalk());
  ASSERT_EQ(trace.Segments(), 7u);
  ASSERT_EQ(trace.SamplesPerSegment(), 400u);
  for (size_t segment = 0; segment < trace.Segments(); ++segment) {
    for (size_t start = 1; start + 7 <= 400; start += 37) {
      // A stream past its first batch (which carried the index and the
      // flags), as the node's writer and the coordinator's restorer see it.
      app::SlotBatchWriter writer;
      mac::BsnSlotBatchRestorer restorer;
      restorer.Configure(10000, 0);
      uint8_t wire[128];
      uint8_t full[160];
      size_t length = 0;
      uint16_t fullLength = 0;
      mac::BsnSlotBatchHeader header;
      size_t taken = 0;
      ASSERT_EQ(writer.WriteSamples(&trace.SegmentSamples(segment)[start - 1], 1, 0,
                                    bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED,
                                    MutableByteView(wire, sizeof(wire)), length, taken),
                Error::kNone);
      ASSERT_EQ(restorer.Restore(ByteView(wire, length), MutableByteView(full, sizeof(full)), fullLength, header),
                Error::kNone);
      ASSERT_EQ(writer.WriteSamples(&trace.SegmentSamples(segment)[start], 7, 1,
                                    bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED,
                                    MutableByteView(wire, sizeof(wire)), length, taken),
                Error::kNone);
      ASSERT_EQ(taken, 7u);
      EXPECT_EQ(trace.SegmentBatchOctets(segment, start, 7), length) << segment << " " << start;
      // The coordinator rebuilds a standard batch of 7 samples from it.
      ASSERT_EQ(restorer.Restore(ByteView(wire, length), MutableByteView(full, sizeof(full)), fullLength, header),
                Error::kNone);
      EXPECT_EQ(header.samples, 7u);
      bsn_OrientationDeltaBatch rebuilt;
      ASSERT_EQ(app::ParseMessage(ByteView(full, fullLength), rebuilt), Error::kNone);
      EXPECT_EQ(rebuilt.values_count, 21u);
      EXPECT_EQ(rebuilt.first_sample_index, 1u);
      EXPECT_EQ(rebuilt.flags, static_cast<uint32_t>(bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED));
    }
  }
}

TEST(BatchSizeTrace, DistributionOfWalkingAt100Hz) {
  const BatchSizeTrace trace(100, ShortWalk());
  const BatchSizeStats stats = MeasureBatchSizes(trace, SamplesPerInterval(100, 2));
  EXPECT_EQ(stats.samplesPerBatch, 7u);  // ceil(100 Hz x 61.44 ms)
  EXPECT_EQ(stats.batches, 7u * (400u / 7u));
  EXPECT_LE(stats.p50, stats.p90);
  EXPECT_LE(stats.p90, stats.p99);
  EXPECT_LE(stats.p99, stats.max);
  // 2 header octets (the values' tag and length: unchanged flags and the
  // dropped component cost nothing in slot form) + 3 values per sample at
  // 1-2 octets each; the slot-form worst case is 2 + 6 n = 44.
  EXPECT_GT(stats.meanOctets, 2.0 + 7 * 3.0 - 1.0);
  EXPECT_LT(stats.meanOctets, 2.0 + 7 * 4.0);
  EXPECT_LE(stats.max, 44u);
  EXPECT_EQ(stats.unencodable, 0u);
  // Same motion, same seeds: the same sizes.
  const BatchSizeTrace again(100, ShortWalk());
  const BatchSizeStats repeat = MeasureBatchSizes(again, 7);
  EXPECT_DOUBLE_EQ(repeat.meanOctets, stats.meanOctets);
  EXPECT_EQ(repeat.max, stats.max);
}

TEST(BatchSizeTrace, NodesFollowTheirSegmentsAtOwnPhases) {
  const BatchSizeTrace trace(100, ShortWalk());
  // Node 3 is segment 3 from its own offset; node 10 the same segment later.
  EXPECT_EQ(trace.NodeBatchOctets(3, 0, 7), trace.SegmentBatchOctets(3, 33, 7));  // 0.33 s at 100 Hz
  EXPECT_EQ(trace.NodeBatchOctets(10, 0, 7), trace.SegmentBatchOctets(3, 340, 7));  // 2.3 s + 1.1 s
  EXPECT_EQ(trace.NodeBatchOctets(3, 0, 0), 0);
  EXPECT_EQ(trace.NodeBatchOctets(3, 0, kMaxTraceBatch + 1), kTraceUnencodable);
}

}  // namespace
}  // namespace bsn::bench
