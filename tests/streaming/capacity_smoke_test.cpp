// One point of `bsn bench capacity` (the full bisection runs in bench/):
// the schedule carries what it admits with the delivery and latency
// targets met, refuses more, and the run is reproducible.
#include <gtest/gtest.h>

#include <sstream>

#include "capacity_bench.hpp"

namespace bsn::bench {
namespace {

// The bench's measured size source (full-body walking trace, p90
// admission), recorded once per process and shorter than the bench's 40 s.
const BatchSizeModel& Measured() {
  static const BatchSizeModel kMeasured = [] {
    TraceSpec spec;
    spec.seconds = 15.0;
    return DeltaBatchMeasured(spec);
  }();
  return kMeasured;
}

// aMeasured false: the synthetic size model (the MAC comparison points do
// not depend on the sizes' source).
CapacityRun Point(uint32_t aNodes, bool aMeasured = true) {
  CapacityRun run;
  run.size = aMeasured ? Measured() : DeltaBatchTypical();
  run.mode = StreamMacMode::kBsn;
  run.rateHz = 60;
  run.frameErrorRate = 0.01;
  run.nodes = aNodes;
  run.warmupSeconds = 1.0;
  run.seconds = 2.0;
  return run;
}

TEST(CapacitySmoke, ScheduleMeetsTheTargetsAtOnePoint) {
  const CapacityRunResult result = RunCapacity(Point(12));
  EXPECT_TRUE(result.admitted) << result.admission;
  EXPECT_EQ(result.samples, 12u * 120u);
  EXPECT_GE(result.deliveryRatio, 0.999);
  EXPECT_LE(result.p99LatencyMs, 100.0);
  EXPECT_GT(result.p99LatencyMs, 30.0);  // batching over a 61.44 ms interval is not free
  EXPECT_GT(result.channelUtilisation, 0.2);
  EXPECT_LT(result.channelUtilisation, 1.0);
  EXPECT_TRUE(MeetsTarget(result));
  EXPECT_EQ(result.delivered, RunCapacity(Point(12)).delivered);  // same seed, same run
}

TEST(CapacitySmoke, AdmissionCapsTheNodeCount) {
  const CapacityRunResult result = RunCapacity(Point(40));
  EXPECT_FALSE(result.admitted);
  EXPECT_EQ(result.admission, "superframe_full");
  EXPECT_GT(result.shortfallMs, 0.0);
  EXPECT_FALSE(MeetsTarget(result));
}

// The 60 Hz target in the default (secured) configuration:
// 32 nodes admitted and carried at 1 % frame error, the 33rd refused.
TEST(CapacitySmoke, SecuredScheduleCarries32NodesAt60Hz) {
  CapacityRun run = Point(32);
  run.secured = true;
  const CapacityRunResult result = RunCapacity(run);
  EXPECT_TRUE(result.admitted) << result.admission;
  EXPECT_EQ(result.samples, 32u * 120u);
  EXPECT_EQ(result.securityFailures, 0u);
  EXPECT_TRUE(MeetsTarget(result)) << result.deliveryRatio << " " << result.p99LatencyMs;
  run.nodes = 33;
  const CapacityRunResult more = RunCapacity(run);
  EXPECT_FALSE(more.admitted);
  EXPECT_EQ(more.admission, "superframe_full");
}

TEST(CapacitySmoke, NonbeaconPointRunsThroughTheMac) {
  CapacityRun run = Point(2, false);
  run.mode = StreamMacMode::kNonbeacon;
  const CapacityRunResult result = RunCapacity(run);
  EXPECT_EQ(result.samples, 2u * 120u);
  EXPECT_GE(result.deliveryRatio, 0.999);
  EXPECT_LE(result.p99LatencyMs, 100.0);
}

// Standard GTS with ACK and retransmission inside the GTS (GtsDevice): the
// lost frames and ACKs are carried, but a beacon the node misses costs it
// that superframe's GTS, and its batch one BI: at 5 % the latency bound breaks.
TEST(CapacitySmoke, StandardGtsRetransmitsButMissedBeaconsCostABeaconInterval) {
  CapacityRun run = Point(3, false);
  run.mode = StreamMacMode::kGts;
  run.frameErrorRate = 0.0;
  const CapacityRunResult clean = RunCapacity(run);
  EXPECT_TRUE(clean.admitted) << clean.admission;  // three GTSs granted over the air
  EXPECT_DOUBLE_EQ(clean.deliveryRatio, 1.0);
  EXPECT_LE(clean.p99LatencyMs, 100.0);
  run.frameErrorRate = 0.05;
  const CapacityRunResult lossy = RunCapacity(run);
  EXPECT_GE(lossy.deliveryRatio, 0.999);  // was below 0.99 without ACKs: a lost frame was a lost batch
  EXPECT_GT(lossy.retransmissions, 0u);
  EXPECT_GT(lossy.p99LatencyMs, 100.0);
  EXPECT_FALSE(MeetsTarget(lossy));
}

TEST(CapacitySmoke, DeltaBatchWorstCaseModelMatchesTheProfile) {
  const BatchSizeModel model = DeltaBatchWorstCase();
  // bsn::app::CalculateDeltaBatchMaxSize(n) = 20 + 1 + varint(6 n) + 6 n.
  EXPECT_EQ(model.headerOctets + model.firstOctets, 28);
  EXPECT_EQ(model.deltaOctets, 6);
}

}  // namespace
}  // namespace bsn::bench
