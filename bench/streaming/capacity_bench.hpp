// bench/streaming: streaming capacity on one channel (issue 9, `bsn bench
// capacity`): for each MAC mode, sample rate and frame error rate, the
// largest node count with >= 99.9 % of samples delivered and p99 latency
// (acquisition to coordinator) <= 100 ms, found by bisection over packet-level
// runs in virtual time.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "batch_size_trace.hpp"

namespace bsn::bench {

enum class StreamMacMode : uint8_t { kNonbeacon, kGts, kBsn };
const char* StreamMacModeName(StreamMacMode aMode);

// Octets of an orientation batch of n samples: header + first + (n - 1) * delta.
struct BatchSizeModel {
  uint8_t headerOctets = 6;   // stream, sequence, first-sample time
  uint8_t firstOctets = 8;    // first quaternion, 4 x int16
  uint8_t deltaOctets = 4;    // each further sample, delta coded
  // Frames: every batch at least the delta batch's worst case (what
  // admission can rely on), or 1 batch in burstEvery (0: none) at it, the
  // others at the linear model (admission then sizes slots on the model and
  // the overflow goes to spare slots).
  bool worstCaseFloor = false;
  uint8_t burstEvery = 0;
  // Header octets the slot form leaves out of that worst case (18: index,
  // period, time and the dropped component's field,
  // bsn/app/slot_batch_writer.hpp); 0: the full message.
  uint8_t omittedHeaderOctets = 0;
  const char* name = "compact";
  // Trace-driven (the default, DeltaBatchMeasured): every batch's octets
  // come from the measured trace of the run's rate (node k on segment
  // k mod segments, own phase offset), and admission sizes the slot on the
  // admitQuantile of the measured ceil(rate x BI)-sample batches; the fields
  // above then only size the nonbeacon and GTS frames' sample counts.
  std::shared_ptr<BatchSizeTraceSet> traces;
  double admitQuantile = 0.90;
  const BatchSizeTrace* trace = nullptr;  // resolved by RunCapacity for its rate
};

// The app profile's OrientationDeltaBatch at its worst case
// (bsn::app::CalculateDeltaBatchMaxSize, exact for n <= 21 samples): what
// admission can rely on.
BatchSizeModel DeltaBatchWorstCase();
// The default: admission on the typical slot-form OrientationDeltaBatch
// (slot-form header at its worst case: a flag change 2, values tag and
// length 2; first sample 6, then 4
// octets a sample: docs/app-profile.md measures 3.7-3.9 payload octets per
// sample at 50-200 Hz, header included), with 1 batch in 30 at the worst
// case (6 per sample: an assumption, not measured) to exercise the overflow rule.
BatchSizeModel DeltaBatchTypical();
// The default: measured slot-form batches of the full-body-15 walking
// trace (batch_size_trace.hpp), admission on their p90.
BatchSizeModel DeltaBatchMeasured(const TraceSpec& aSpec = TraceSpec{});
// The same with the full 20-octet header (no slot form).
BatchSizeModel DeltaBatchTypicalFullHeader();
// The compact model of docs/streaming.md (6 + 8 + 4 (n - 1)).
inline BatchSizeModel CompactModel() { return BatchSizeModel{}; }

struct CapacityRun {
  StreamMacMode mode = StreamMacMode::kBsn;
  uint32_t rateHz = 100;
  double frameErrorRate = 0.01;
  uint32_t nodes = 24;
  bool secured = false;
  double warmupSeconds = 2.0;
  double seconds = 6.0;  // measured window (samples acquired in it)
  uint64_t seed = 1;
  uint8_t beaconOrder = 2;  // bsn
  bool standardIfs = false;  // bsn: aTurnaroundTime after each slot frame (true: LIFS)
  int retxSlots = -1;        // bsn: retransmission slots; -1: 2 at frame error <= 2 %, else 4
  bool tunedCsma = false;   // nonbeacon: macMaxCSMABackoffs 5, macMaxBE 8, macMaxFrameRetries 7
  BatchSizeModel size = DeltaBatchMeasured();
};

struct CapacityRunResult {
  bool admitted = true;         // bsn: every node admitted
  std::string admission;        // bsn: status of the first refusal
  double shortfallMs = 0;       // bsn: shortfall of that refusal
  uint64_t samples = 0;         // acquired in the window
  uint64_t delivered = 0;       // ...delivered (once) by the end of the drain
  double deliveryRatio = 0;
  double p99LatencyMs = 0;
  double channelUtilisation = 0;  // frames on air / time, window only
  uint64_t retransmissions = 0;
  uint64_t duplicates = 0;
  // nonbeacon: MSDUs the MAC gave up on, by cause.
  uint64_t noAck = 0;
  uint64_t channelAccessFailures = 0;
  uint64_t queueOverflows = 0;
  // bsn secured: slot frames refused by CCM* or the replay check, or not sent for want of keys (0 expected).
  uint64_t securityFailures = 0;
};

CapacityRunResult RunCapacity(const CapacityRun& aRun);
bool MeetsTarget(const CapacityRunResult& aResult);

struct CapacityPoint {
  StreamMacMode mode;
  uint32_t rateHz;
  double frameErrorRate;
  bool secured;
  uint32_t maxNodes;
  CapacityRunResult atMax;  // the run at maxNodes (the 1-node run when 0)
  uint32_t runs;
  uint8_t beaconOrder;      // bsn: the better of BO 1 and BO 2
  bool standardIfs;         // bsn
  bool tunedCsma;           // nonbeacon
};

// Bisection on the node count in [1, aUpper]; runs at the same seed.
// aBase gives the durations, seed, size model and (bsn) the slot gap.
CapacityPoint FindCapacity(StreamMacMode aMode, uint32_t aRateHz, double aFrameErrorRate, bool aSecured,
                           const CapacityRun& aBase, uint32_t aUpper);

struct CapacityBenchOptions {
  std::vector<uint32_t> rates{25, 50, 60, 100, 200};
  std::vector<double> frameErrorRates{0.01, 0.05};
  std::vector<StreamMacMode> modes{StreamMacMode::kNonbeacon, StreamMacMode::kGts, StreamMacMode::kBsn};
  bool secured = true;    // also report secured (bsn and nonbeacon)
  bool turnaroundGap = true;  // report bsn with both gaps: LIFS and aTurnaroundTime (the default)
  bool tunedCsma = true;      // also report nonbeacon with the PIB's maximum backoffs and retries
  double seconds = 6.0;
  uint64_t seed = 1;
  BatchSizeModel size = DeltaBatchMeasured();
};

// Table with assumptions, or a JSON array of {mac_mode, rate_hz,
// frame_error_rate, max_nodes, delivery_ratio, p99_latency_ms,
// channel_utilisation, secured, ...}. Returns 0.
int PrintCapacityBench(const CapacityBenchOptions& aOptions, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
