// bench/sim: how fast the simulator runs whole networks (`bsn bench sim`,
// standalone bench_sim_speed): the star preset (plain MAC) at 100 frames/s
// for 1, 8 and 24 nodes, and the body presets with fusion on every node,
// in simulated node-seconds per wall-clock second.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace bsn::bench {

struct SimSpeedOptions {
  double starSeconds = 20.0;  // virtual seconds per star run
  double bodySeconds = 10.0;  // virtual seconds per body run
  uint64_t seed = 1;
  std::vector<std::string> bodyPresets{"lower-body-7", "upper-body", "full-body-15"};
};

struct SimSpeedRow {
  std::string scenario;
  int nodes = 0;
  int rateHz = 0;
  uint64_t sent = 0;       // frames (star) or samples (body)
  double delivery = 0.0;   // 0..1
  double simSeconds = 0.0;
  double wallSeconds = 0.0;
  double NodeSecondsPerWallSecond() const { return nodes * simSeconds / wallSeconds; }
  double RealTimeFactor() const { return simSeconds / wallSeconds; }
};

std::vector<SimSpeedRow> RunSimSpeedBench(const SimSpeedOptions& aOptions);
// A table (text) or a JSON array of rows with keys scenario, nodes, rate_hz,
// sent, delivery_ratio, sim_seconds, wall_seconds, node_seconds_per_wall_second,
// real_time_factor. Returns 0.
int PrintSimSpeedBench(const SimSpeedOptions& aOptions, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
