// bench/view (issue 11): what the live view costs the decoder and what a
// page can draw. view-server: samples/s decoded through ViewSource with 0, 1
// and 4 WebSocket clients reading display frames, against decoding without
// a server. view-page: frame rate of the page in chromium with 24 nodes.
#pragma once

#include <ostream>
#include <string>

namespace bsn::bench {

struct ViewBenchOptions {
  unsigned nodes = 24;
  double seconds = 300.0;  // recorded time of the synthetic stream
  unsigned rateHz = 100;
};

int PrintViewServerBench(const ViewBenchOptions& aOptions, bool aJson, std::ostream& aOut);
// Runs bench/view/page_fps.mjs (node + playwright-core + chromium) against
// `aCli view` of a 24-node replay; aCli is the bsn executable.
int PrintViewPageBench(const std::string& aCli, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
