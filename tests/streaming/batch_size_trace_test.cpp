// The measured batch sizes that drive the capacity bench: they are the
// app profile's own slot-form encoding of the fused body motion (checked by
// encoding the same samples with nanopb and rebuilding the full message on
// the coordinator side), deterministic, and shaped like body motion (about
// 4 octets per sample at 100 Hz, well under the worst case).
#include <gtest/gtest.h>

#include "batch_size_trace.hpp"
#include "bsn/app/delta_batch.hpp"
#include "bsn/app/messages.hpp"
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
    for (size_t start = 0; start + 7 <= 400; start += 37) {
      app::DeltaBatchEncoder encoder(7);
      encoder.Start(0, 0, 0);
      encoder.SetFlags(bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED);
      for (size_t i = 0; i < 7; ++i) ASSERT_EQ(encoder.Append(trace.SegmentSamples(segment)[start + i]), Error::kNone);
      uint8_t wire[128];
      size_t length = 0;
      ASSERT_EQ(app::EncodeFields(bsn_OrientationDeltaBatch_fields, &encoder.GetBatch(), MutableByteView(wire, sizeof(wire)),
                                  length),
                Error::kNone);
      EXPECT_EQ(trace.SegmentBatchOctets(segment, start, 7), length) << segment << " " << start;
      // The coordinator rebuilds a standard batch of 7 samples from it.
      mac::BsnSlotBatchRestorer restorer;
      restorer.Configure(10000, 0);
      uint8_t full[160];
      uint16_t fullLength = 0;
      mac::BsnSlotBatchHeader header;
      ASSERT_EQ(restorer.Restore(ByteView(wire, length), MutableByteView(full, sizeof(full)), fullLength, header),
                Error::kNone);
      EXPECT_EQ(header.samples, 7u);
      bsn_OrientationDeltaBatch rebuilt;
      ASSERT_EQ(app::ParseMessage(ByteView(full, fullLength), rebuilt), Error::kNone);
      EXPECT_EQ(rebuilt.values_count, 21u);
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
  // 6 header octets + 3 values per sample at 1-2 octets each; the slot-form
  // worst case is 6 + 6 n = 48.
  EXPECT_GT(stats.meanOctets, 6.0 + 7 * 3.0 - 1.0);
  EXPECT_LT(stats.meanOctets, 6.0 + 7 * 4.0);
  EXPECT_LE(stats.max, 48u);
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
