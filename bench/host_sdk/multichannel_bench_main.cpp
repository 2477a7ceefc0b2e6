// Standalone `bsn bench multichannel`: bsn_multichannel_bench [--json] [--seconds S]
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "multichannel_bench.hpp"

int main(int argc, char** argv) {
  bsn::bench::MultichannelOptions options;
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
  return bsn::bench::PrintMultichannelBench(options, json, std::cout);
}
