// Octets per orientation sample on the air, per stream mode and rate, with
// realistic body motion: the node application (sensor models, fusion,
// batching) on a walking body (sim's BodyModel, lower-body-7 placements),
// 60 s of level walking after 5 s for the filter to settle (not counted);
// every APS payload counted.
// Modes: raw 9-axis (RawBatch), smallest-three quaternion (OrientationBatch)
// and delta-coded quaternion (OrientationDeltaBatch). "frame" adds what
// each payload carries on the air: the 37 octets of MAC/security/NWK/APS
// headers, MIC and FCS (bsn/app/frame_budget.hpp) and the 6-octet PHY
// header (802.15.4-2006 6.3: preamble 4, SFD 1, PHR 1).
//   app_profile_delta_size_bench [--seconds S]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "bsn/app/delta_batch.hpp"
#include "bsn/node/app/local_network_clock.hpp"
#include "bsn/node/app/node_app.hpp"
#include "bsn/node/app/simulated_sensor_source.hpp"
#include "bsn/sim/body/body_model.hpp"
#include "bsn/sim/body/segment_truth.hpp"
#include "bsn/sim/sim_board.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace {

using namespace bsn;

constexpr size_t kPhyHeaderOctets = 6;  // 802.15.4-2006 6.3.1: preamble, SFD, frame length

class CountingUplink final : public node::Uplink {
 public:
  Error Send(app::ClusterId aCluster, ByteView aPayload) override {
    if (aCluster == app::ClusterId::kOrientationBatch || aCluster == app::ClusterId::kOrientationDeltaBatch ||
        aCluster == app::ClusterId::kRawBatch) {
      ++frames;
      octets += aPayload.size;
    }
    return Error::kNone;
  }
  uint64_t frames = 0;
  uint64_t octets = 0;
};

struct Row {
  double payloadPerSample = 0;
  double framePerSample = 0;
  double samplesPerFrame = 0;
};

Row Run(const sim::BodyModel& aBody, sim::Segment aSegment, uint16_t aRateHz, bsn_StreamMode aMode,
        bsn_Representation aRepresentation, double aSeconds) {
  VirtualScheduler scheduler(3);
  sim::SegmentSensorTruth truth(aBody, aSegment);
  node::SimulatedSensorSource sensors(truth, 42 + static_cast<uint64_t>(aSegment));
  CountingUplink uplink;
  node::LocalNetworkClock clock;
  sim::SimBoard board;
  node::NodeApp app(scheduler, sensors, uplink, clock, board, nullptr, nullptr);
  node::NodeAppSettings settings;
  settings.rateHz = aRateHz;
  settings.streamMode = aMode;
  settings.representation = aRepresentation;
  if (app.SetSettings(settings) != Error::kNone) {
    std::fprintf(stderr, "settings refused\n");
    std::exit(1);
  }
  app.Start();
  scheduler.RunFor(static_cast<TimeUs>(5e6));  // the filter settles, not counted
  const uint64_t frames0 = uplink.frames, octets0 = uplink.octets;
  scheduler.RunFor(static_cast<TimeUs>(aSeconds * 1e6));
  const double samples = aSeconds * aRateHz;
  const double frames = static_cast<double>(uplink.frames - frames0);
  const double octets = static_cast<double>(uplink.octets - octets0);
  Row row;
  row.payloadPerSample = octets / samples;
  row.framePerSample = (octets + frames * (app::kFrameOverhead + kPhyHeaderOctets)) / samples;
  row.samplesPerFrame = samples / frames;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 60.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "usage: %s [--seconds S]\n", argv[0]);
      return 2;
    }
  }
  sim::WalkParams walk;
  const sim::BodyModel body(sim::BodyDimensions{}, walk);
  const sim::Segment segments[] = {sim::Segment::kPelvis,     sim::Segment::kLeftThigh, sim::Segment::kLeftShank,
                                   sim::Segment::kLeftFoot,   sim::Segment::kRightThigh, sim::Segment::kRightShank,
                                   sim::Segment::kRightFoot};
  struct Mode {
    const char* name;
    bsn_StreamMode mode;
    bsn_Representation representation;
  };
  const Mode modes[] = {
      {"raw 9-axis (RawBatch)", bsn_StreamMode_STREAM_MODE_RAW, bsn_Representation_REPRESENTATION_QUATERNION},
      {"quaternion (OrientationBatch)", bsn_StreamMode_STREAM_MODE_ORIENTATION,
       bsn_Representation_REPRESENTATION_QUATERNION},
      {"delta quaternion (OrientationDeltaBatch)", bsn_StreamMode_STREAM_MODE_ORIENTATION,
       bsn_Representation_REPRESENTATION_QUATERNION_DELTA},
  };
  std::printf("Octets per sample, node application on the 7 lower-body segments of a walking body\n");
  std::printf("(%.0f s walking at %.0f steps/min, mean over the segments; frame = payload + %zu header/MIC/FCS"
              " + %zu PHY octets per frame)\n\n",
              seconds, walk.cadenceStepsPerMin, app::kFrameOverhead, kPhyHeaderOctets);
  std::printf("| mode | rate Hz | payload octets/sample | frame octets/sample | samples/frame |\n");
  std::printf("|---|---|---|---|---|\n");
  const uint16_t rates[] = {25, 50, 100, 200};
  for (const Mode& mode : modes) {
    for (uint16_t rate : rates) {
      Row mean;
      for (sim::Segment segment : segments) {
        const Row row = Run(body, segment, rate, mode.mode, mode.representation, seconds);
        mean.payloadPerSample += row.payloadPerSample / 7;
        mean.framePerSample += row.framePerSample / 7;
        mean.samplesPerFrame += row.samplesPerFrame / 7;
      }
      std::printf("| %s | %u | %.2f | %.2f | %.1f |\n", mode.name, rate, mean.payloadPerSample, mean.framePerSample,
                  mean.samplesPerFrame);
    }
  }
  std::printf("\nworst case (CalculateDeltaBatchMaxSize): %zu octets for %zu samples, 6 per sample beyond the"
              " 20-octet header\n",
              app::CalculateDeltaBatchMaxSize(app::CalculateDeltaBatchMaxSamples()),
              app::CalculateDeltaBatchMaxSamples());
  return 0;
}
