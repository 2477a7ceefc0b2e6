// `bench_streaming_batch_sizes [--json] [--seconds S]`: the measured
// slot-form batch size distribution (batch_size_trace.hpp).
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "batch_size_trace.hpp"

int main(int argc, char** argv) {
  bsn::bench::BatchSizeBenchOptions options;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      options.seconds = std::atof(argv[++i]);
    } else {
      std::cerr << "usage: " << argv[0] << " [--json] [--seconds S]\n";
      return 2;
    }
  }
  return bsn::bench::PrintBatchSizeBench(options, json, std::cout);
}
