#include "batch_size_trace.hpp"

#include <algorithm>
#include <cstdio>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/slot_batch_writer.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/node/app/local_network_clock.hpp"
#include "bsn/node/app/node_app.hpp"
#include "bsn/node/app/simulated_sensor_source.hpp"
#include "bsn/sim/body/body_model.hpp"
#include "bsn/sim/body/segment_truth.hpp"
#include "bsn/sim/sim_board.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::bench {
namespace {

class DiscardUplink final : public node::Uplink {
 public:
  Error Send(app::ClusterId, ByteView) override { return Error::kNone; }
};

sim::MotionScript ScriptFor(sim::MotionKind aMotion, double aSeconds) {
  sim::MotionScript script;
  sim::MotionStep step;
  step.kind = aMotion;
  switch (aMotion) {
    case sim::MotionKind::kStairs:
      // One stair per step at 110 steps/min: enough stairs for the trace.
      step.stairs = static_cast<int>(aSeconds * step.cadenceStepsPerMin / 60.0) + 4;
      script.steps.push_back(step);
      break;
    case sim::MotionKind::kSitToStand: {
      // Sit 2 s, rise 2 s, stand 2 s, sit down again (the cross-fade).
      sim::MotionStep stand;
      stand.kind = sim::MotionKind::kStand;
      stand.durationS = 2.0;
      for (double t = 0; t < aSeconds; t += 6.0) {
        script.steps.push_back(step);
        script.steps.push_back(stand);
      }
      break;
    }
    default:
      step.kind = sim::MotionKind::kWalk;
      script.steps.push_back(step);
      break;
  }
  return script;
}

std::vector<sim::Segment> SegmentsOf(TraceBody aBody) {
  if (aBody == TraceBody::kLowerBody7) {
    return {sim::Segment::kPelvis,     sim::Segment::kLeftThigh,  sim::Segment::kLeftShank, sim::Segment::kLeftFoot,
            sim::Segment::kRightThigh, sim::Segment::kRightShank, sim::Segment::kRightFoot};
  }
  std::vector<sim::Segment> all;
  for (int i = 0; i < sim::kSegmentCount; ++i) all.push_back(static_cast<sim::Segment>(i));
  return all;
}

// The node application's fused quaternion right after each sample.
std::vector<app::Quaternion> RecordSegment(const sim::BodyModel& aBody, sim::Segment aSegment, uint32_t aRateHz,
                                           const TraceSpec& aSpec) {
  VirtualScheduler scheduler(3);
  sim::SegmentSensorTruth truth(aBody, aSegment);
  node::SimulatedSensorSource sensors(truth, 42 + static_cast<uint64_t>(aSegment));
  DiscardUplink uplink;
  node::LocalNetworkClock clock;
  sim::SimBoard board;
  node::NodeApp app(scheduler, sensors, uplink, clock, board, nullptr, nullptr);
  node::NodeAppSettings settings;
  settings.rateHz = static_cast<uint16_t>(aRateHz);
  settings.representation = bsn_Representation_REPRESENTATION_QUATERNION_DELTA;
  IgnoreError(app.SetSettings(settings));
  app.Start();
  scheduler.RunFor(static_cast<TimeUs>(aSpec.settleSeconds * kUsPerSecond));
  const size_t count = static_cast<size_t>(aSpec.seconds * aRateHz);
  std::vector<app::Quaternion> samples;
  samples.reserve(count);
  const TimeUs step = std::max<TimeUs>(1, static_cast<TimeUs>(kUsPerSecond / aRateHz / 4));
  uint32_t seen = app.GetNextSampleIndex();
  while (samples.size() < count) {
    scheduler.RunFor(step);
    if (app.GetNextSampleIndex() == seen) continue;
    seen = app.GetNextSampleIndex();
    const Eigen::Quaternionf q = app.GetFilter().GetQuaternion().normalized();
    samples.push_back(app::Quaternion{q.w(), q.x(), q.y(), q.z()});
  }
  return samples;
}

}  // namespace

app::SlotBatchWriter SteadyStreamWriter(const app::Quaternion& aSample) {
  // In the middle of a stream: the previous batch (any samples) had the same
  // flags and the coordinator counts the index, so neither is sent.
  app::SlotBatchWriter writer;
  app::DeltaBatchEncoder previous(1);
  previous.Start(0, 0, 0);
  previous.SetFlags(bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED);
  IgnoreError(previous.Append(aSample));
  uint8_t wire[app::kMaxAppPayload];
  size_t length = 0;
  IgnoreError(writer.Write(previous.GetBatch(), MutableByteView(wire, sizeof(wire)), length));
  return writer;
}

const char* TraceBodyName(TraceBody aBody) {
  return aBody == TraceBody::kLowerBody7 ? "lower-body-7" : "full-body-15";
}

BatchSizeTrace::BatchSizeTrace(uint32_t aRateHz, const TraceSpec& aSpec) : mRateHz(aRateHz), mSpec(aSpec) {
  const sim::BodyModel body(sim::BodyDimensions{}, ScriptFor(aSpec.motion, aSpec.settleSeconds + aSpec.seconds));
  for (const sim::Segment segment : SegmentsOf(aSpec.body)) mSamples.push_back(RecordSegment(body, segment, aRateHz, aSpec));
}

void BatchSizeTrace::Fill(size_t aSegment, size_t aStart, uint32_t aCount) const {
  if (aSegment == mCachedSegment && aStart == mCachedStart) return;
  mCachedSegment = aSegment;
  mCachedStart = aStart;
  const std::vector<app::Quaternion>& samples = mSamples[aSegment];
  // A streaming node's batch, written by its stream's SlotBatchWriter:
  // the CALIBRATED flag set, as after the node's start-up calibration.
  app::DeltaBatchEncoder encoder(kMaxTraceBatch);
  encoder.Start(0, 0, 0);
  encoder.SetFlags(bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED);
  const app::SlotBatchWriter writer = SteadyStreamWriter(samples[aStart % samples.size()]);
  mCached[0] = 0;
  bool refused = false;
  for (uint32_t n = 1; n <= kMaxTraceBatch; ++n) {
    refused = refused || encoder.Append(samples[(aStart + n - 1) % samples.size()]) != Error::kNone;
    const size_t octets = writer.Size(encoder.GetBatch());
    mCached[n] = refused || octets >= kTraceUnencodable ? kTraceUnencodable : static_cast<uint8_t>(octets);
  }
  (void)aCount;
}

uint8_t BatchSizeTrace::SegmentBatchOctets(size_t aSegment, size_t aStart, uint32_t aCount) const {
  if (aCount == 0) return 0;
  if (aCount > kMaxTraceBatch || mSamples.empty()) return kTraceUnencodable;
  Fill(aSegment % mSamples.size(), aStart % SamplesPerSegment(), aCount);
  return mCached[aCount];
}

uint8_t BatchSizeTrace::NodeBatchOctets(uint32_t aNode, uint32_t aFirst, uint32_t aCount) const {
  if (mSamples.empty()) return kTraceUnencodable;
  const size_t segments = mSamples.size();
  // Nodes on the same segment (more nodes than segments) start 2.3 s apart
  // in the motion, and every node 0.11 s after the one before: different
  // gait phases.
  const size_t offset = static_cast<size_t>(((aNode / segments) * 2.3 + aNode * 0.11) * mRateHz);
  return SegmentBatchOctets(aNode % segments, offset + aFirst, aCount);
}

const BatchSizeTrace& BatchSizeTraceSet::For(uint32_t aRateHz) {
  std::unique_ptr<BatchSizeTrace>& trace = mTraces[aRateHz];
  if (!trace) trace = std::make_unique<BatchSizeTrace>(aRateHz, mSpec);
  return *trace;
}

uint32_t SamplesPerInterval(uint32_t aRateHz, uint8_t aBeaconOrder) {
  const TimeUs bi = mac::SuperframeTiming(aBeaconOrder, 0).BeaconIntervalUs();
  return static_cast<uint32_t>((static_cast<uint64_t>(aRateHz) * static_cast<uint64_t>(bi) + kUsPerSecond - 1) /
                               kUsPerSecond);
}

BatchSizeStats MeasureBatchSizes(const BatchSizeTrace& aTrace, uint32_t aSamplesPerBatch) {
  BatchSizeStats stats;
  stats.samplesPerBatch = aSamplesPerBatch;
  std::vector<uint32_t> sizes;
  double sum = 0;
  const size_t length = aTrace.SamplesPerSegment();
  for (size_t segment = 0; segment < aTrace.Segments(); ++segment) {
    for (size_t start = 0; start + aSamplesPerBatch <= length; start += aSamplesPerBatch) {
      const uint8_t octets = aTrace.SegmentBatchOctets(segment, start, aSamplesPerBatch);
      if (octets == kTraceUnencodable) ++stats.unencodable;
      sizes.push_back(octets);
      sum += octets;
    }
  }
  if (sizes.empty()) return stats;
  std::sort(sizes.begin(), sizes.end());
  const auto at = [&](double aQuantile) {
    const size_t index = static_cast<size_t>(aQuantile * static_cast<double>(sizes.size() - 1) + 0.5);
    return sizes[std::min(index, sizes.size() - 1)];
  };
  stats.batches = sizes.size();
  stats.meanOctets = sum / static_cast<double>(sizes.size());
  stats.p50 = at(0.50);
  stats.p90 = at(0.90);
  stats.p99 = at(0.99);
  stats.max = sizes.back();
  const auto above = std::upper_bound(sizes.begin(), sizes.end(), stats.p90);
  stats.aboveP90 = static_cast<double>(sizes.end() - above) / static_cast<double>(sizes.size());
  return stats;
}

int PrintBatchSizeBench(const BatchSizeBenchOptions& aOptions, bool aJson, std::ostream& aOut) {
  std::vector<TraceSpec> specs = aOptions.specs;
  if (specs.empty()) {
    const TraceSpec walkFull{TraceBody::kFullBody15, sim::MotionKind::kWalk};
    const TraceSpec walkLower{TraceBody::kLowerBody7, sim::MotionKind::kWalk};
    const TraceSpec stairs{TraceBody::kFullBody15, sim::MotionKind::kStairs};
    const TraceSpec sitStand{TraceBody::kFullBody15, sim::MotionKind::kSitToStand};
    specs = {walkFull, walkLower, stairs, sitStand};
  }
  char line[1024];
  if (!aJson) {
    std::snprintf(line, sizeof(line),
                  "Slot-form OrientationDeltaBatch sizes on a simulated body (issue 9)\n"
                  "# node application (sensor models + fusion) per segment, %.0f s after 5 s settling; batches of\n"
                  "# ceil(rate x BI) consecutive fused samples (what one beacon interval closes at most), encoded by\n"
                  "# app::DeltaBatchEncoder, written by app::SlotBatchWriter as a steady stream's batch (flags CALIBRATED,\n"
                  "# unchanged: no index, period, time, flags, dropped-component field); octets = MSDU.\n\n"
                  "| body | motion | rate Hz | BO | samples | batches | mean | p50 | p90 | p99 | max | mean/sample | > p90 | split |\n"
                  "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
                  aOptions.seconds);
    aOut << line;
  } else {
    aOut << "[";
  }
  bool first = true;
  for (TraceSpec spec : specs) {
    spec.seconds = aOptions.seconds;
    for (const uint32_t rate : aOptions.rates) {
      const BatchSizeTrace trace(rate, spec);
      for (const uint8_t bo : {uint8_t{1}, uint8_t{2}}) {
        const uint32_t n = SamplesPerInterval(rate, bo);
        const BatchSizeStats s = MeasureBatchSizes(trace, n);
        if (aJson) {
          std::snprintf(line, sizeof(line),
                        "%s\n  {\"body\": \"%s\", \"motion\": \"%s\", \"rate_hz\": %u, \"beacon_order\": %u, "
                        "\"samples_per_batch\": %u, \"batches\": %llu, \"mean\": %.2f, \"p50\": %u, \"p90\": %u, "
                        "\"p99\": %u, \"max\": %u, \"above_p90\": %.4f, \"split\": %llu}",
                        first ? "" : ",", TraceBodyName(spec.body), sim::MotionKindName(spec.motion), rate, bo, n,
                        static_cast<unsigned long long>(s.batches), s.meanOctets, s.p50, s.p90, s.p99, s.max, s.aboveP90,
                        static_cast<unsigned long long>(s.unencodable));
        } else {
          std::snprintf(line, sizeof(line), "| %s | %s | %u | %u | %u | %llu | %.1f | %u | %u | %u | %u | %.2f | %.1f %% | %llu |\n",
                        TraceBodyName(spec.body), sim::MotionKindName(spec.motion), rate, bo, n,
                        static_cast<unsigned long long>(s.batches), s.meanOctets, s.p50, s.p90, s.p99, s.max,
                        s.meanOctets / n, s.aboveP90 * 100.0, static_cast<unsigned long long>(s.unencodable));
        }
        aOut << line;
        first = false;
      }
    }
  }
  if (aJson) aOut << "\n]\n";
  return 0;
}

}  // namespace bsn::bench
