// bench_soak [--nodes N] [--seconds S] [--report S] [--json]: the soak run
// standalone (the CI smoke test runs a short one; `bsn bench soak` the hour).
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "soak_bench.hpp"

int main(int aArgc, char** aArgv) {
  bsn::bench::SoakOptions options;
  bool json = false;
  for (int i = 1; i < aArgc; ++i) {
    const bool hasValue = i + 1 < aArgc;
    if (std::strcmp(aArgv[i], "--json") == 0) {
      json = true;
    } else if (std::strcmp(aArgv[i], "--nodes") == 0 && hasValue) {
      options.nodes = static_cast<uint32_t>(std::strtoul(aArgv[++i], nullptr, 10));
    } else if (std::strcmp(aArgv[i], "--seconds") == 0 && hasValue) {
      options.seconds = static_cast<uint32_t>(std::strtoul(aArgv[++i], nullptr, 10));
    } else if (std::strcmp(aArgv[i], "--report") == 0 && hasValue) {
      options.reportSeconds = static_cast<uint32_t>(std::strtoul(aArgv[++i], nullptr, 10));
    } else if (std::strcmp(aArgv[i], "--warmup") == 0 && hasValue) {
      options.warmupSeconds = static_cast<uint32_t>(std::strtoul(aArgv[++i], nullptr, 10));
    } else {
      std::cerr << "usage: bench_soak [--nodes 1..24] [--seconds S>0] [--report S>0] [--warmup S] [--json]\n";
      return 2;
    }
  }
  if (options.nodes < 1 || options.nodes > 24 || options.seconds == 0 || options.reportSeconds == 0) {
    std::cerr << "bench_soak: expected --nodes 1..24, --seconds > 0, --report > 0\n";
    return 2;
  }
  return bsn::bench::PrintSoak(options, json, std::cout);
}
