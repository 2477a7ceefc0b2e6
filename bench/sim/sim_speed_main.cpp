// bench_sim_speed [--seconds S] [--body-seconds S] [--seed N] [--json]: see
// sim_speed_bench.hpp.
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "sim_speed_bench.hpp"

int main(int argc, char** argv) {
  bsn::bench::SimSpeedOptions options;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      options.starSeconds = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--body-seconds") == 0 && i + 1 < argc) {
      options.bodySeconds = std::atof(argv[++i]);
    } else if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) {
      options.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      std::cerr << "usage: " << argv[0] << " [--seconds S] [--body-seconds S] [--seed N] [--json]\n";
      return 2;
    }
  }
  if (!(options.starSeconds > 0) || !(options.bodySeconds >= 1.0)) {
    std::cerr << "bench_sim_speed: --seconds must be > 0 and --body-seconds >= 1\n";
    return 2;
  }
  return bsn::bench::PrintSimSpeedBench(options, json, std::cout);
}
