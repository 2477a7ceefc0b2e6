// bench/streaming: measured sizes of the slot-form OrientationDeltaBatch
// (issue 9, `bsn bench batch-sizes`). The node application (sensor models,
// fusion) runs on sim's body model; its fused quaternion at every sample is
// recorded per segment, and batches of those samples are delta-coded with
// the app profile's DeltaBatchEncoder and sized in slot form by
// app::SlotBatchWriter as a steady stream's batches (docs/streaming.md,
// "Slot batches"), exactly what a node sends in its slot. The capacity
// bench takes each node's batch sizes from such a trace (segment and phase
// offset per node) instead of a size model.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <ostream>
#include <vector>

#include "bsn/app/samples.hpp"
#include "bsn/app/slot_batch_writer.hpp"
#include "bsn/sim/body/motion_script.hpp"

namespace bsn::bench {

enum class TraceBody : uint8_t { kLowerBody7, kFullBody15 };
const char* TraceBodyName(TraceBody aBody);

struct TraceSpec {
  TraceBody body = TraceBody::kFullBody15;
  sim::MotionKind motion = sim::MotionKind::kWalk;  // walk, stairs or sit-to-stand
  double settleSeconds = 5.0;   // the filter settles; not recorded
  double seconds = 40.0;        // recorded per segment
};

// Octets of a slot-form batch of n samples: n = 1 ... kMaxTraceBatch.
constexpr uint32_t kMaxTraceBatch = 32;
// Octets reported for a batch the encoder refuses to extend (a residual
// beyond +/-8191 or the dropped component too small): it must be split.
constexpr uint8_t kTraceUnencodable = 255;

class BatchSizeTrace {
 public:
  BatchSizeTrace(uint32_t aRateHz, const TraceSpec& aSpec);

  uint32_t RateHz() const { return mRateHz; }
  const TraceSpec& Spec() const { return mSpec; }
  size_t Segments() const { return mSamples.size(); }
  size_t SamplesPerSegment() const { return mSamples.empty() ? 0 : mSamples[0].size(); }
  // The fused orientation of segment aSegment, one per sample period.
  const std::vector<app::Quaternion>& SegmentSamples(size_t aSegment) const { return mSamples[aSegment]; }

  // Slot-form octets of the batch of node aNode's samples aFirst ...
  // aFirst + aCount - 1 (kTraceUnencodable: the encoder refused one).
  // Node k follows segment k mod Segments() from a phase offset of its own.
  uint8_t NodeBatchOctets(uint32_t aNode, uint32_t aFirst, uint32_t aCount) const;
  // The same for the samples of segment aSegment from trace index aStart.
  uint8_t SegmentBatchOctets(size_t aSegment, size_t aStart, uint32_t aCount) const;

 private:
  void Fill(size_t aSegment, size_t aStart, uint32_t aCount) const;

  uint32_t mRateHz;
  TraceSpec mSpec;
  std::vector<std::vector<app::Quaternion>> mSamples;  // per segment, one per sample period
  // Cumulative sizes of the last batch start asked for (the overflow rule
  // asks for every count of one start in turn).
  mutable size_t mCachedSegment = SIZE_MAX;
  mutable size_t mCachedStart = SIZE_MAX;
  mutable uint8_t mCached[kMaxTraceBatch + 1] = {};
};

// A stream's slot-form writer past its first batch, whose previous batch
// had the trace's flags (CALIBRATED): what sizes a steady stream's batches.
app::SlotBatchWriter SteadyStreamWriter(const app::Quaternion& aSample);

// Traces built on first use, one per rate.
class BatchSizeTraceSet {
 public:
  explicit BatchSizeTraceSet(const TraceSpec& aSpec) : mSpec(aSpec) {}
  const BatchSizeTrace& For(uint32_t aRateHz);
  const TraceSpec& Spec() const { return mSpec; }

 private:
  TraceSpec mSpec;
  std::map<uint32_t, std::unique_ptr<BatchSizeTrace>> mTraces;
};

struct BatchSizeStats {
  uint32_t samplesPerBatch = 0;
  uint64_t batches = 0;
  double meanOctets = 0;
  uint32_t p50 = 0, p90 = 0, p99 = 0, max = 0;
  uint64_t unencodable = 0;  // batches the encoder had to split
  double aboveP90 = 0;       // share of batches longer than p90 (what overflows a slot sized on it)
};

// Every segment's trace cut into consecutive batches of aSamplesPerBatch.
BatchSizeStats MeasureBatchSizes(const BatchSizeTrace& aTrace, uint32_t aSamplesPerBatch);
// Most samples one beacon interval of order aBeaconOrder holds at aRateHz
// (what BsnSchedulePlan admits for): ceil(rate * BI).
uint32_t SamplesPerInterval(uint32_t aRateHz, uint8_t aBeaconOrder);

struct BatchSizeBenchOptions {
  std::vector<uint32_t> rates{25, 50, 60, 100, 200};
  std::vector<TraceSpec> specs;  // empty: full-body-15 and lower-body-7 walking, full-body stairs and sit-to-stand
  double seconds = 40.0;
};
int PrintBatchSizeBench(const BatchSizeBenchOptions& aOptions, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
