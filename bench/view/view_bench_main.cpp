// bench_view_server [--json]: the view-server table without the bsn CLI.
#include <cstring>
#include <iostream>

#include "view_bench.hpp"

int main(int argc, char** argv) {
  const bool json = argc > 1 && std::strcmp(argv[1], "--json") == 0;
  return bsn::bench::PrintViewServerBench(bsn::bench::ViewBenchOptions{}, json, std::cout);
}
