// bench/soak (issue 10 item 6): 24 nodes stream for 1 simulated hour into
// the host SDK's decoder; the process's memory is read at the start and at
// every report interval, and the growth after the warm-up must stay inside
// a stated bound. `bsn bench soak` and the standalone bench_soak.
#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

namespace bsn::bench {

struct SoakOptions {
  uint32_t nodes = 24;
  uint32_t seconds = 3600;        // virtual time after the join
  uint32_t reportSeconds = 600;   // one table row per interval
  uint32_t warmupSeconds = 60;    // the baseline is taken here (decoder windows filled)
  uint16_t rateHz = 50;
  uint64_t seed = 1;
  // The bound: heap in use and RSS may grow at most this much from the
  // baseline to the end.
  uint64_t heapBoundKb = 1024;
  uint64_t rssBoundKb = 4096;
};

struct SoakRow {
  double virtualSeconds = 0.0;
  double wallSeconds = 0.0;
  uint64_t samples = 0;      // received by the host, all nodes
  uint64_t lostSlots = 0;    // lost slots the host marked
  uint64_t rssKb = 0;        // VmRSS of /proc/self/status
  uint64_t heapKb = 0;       // mallinfo2 in-use bytes / 1024
};

struct SoakResult {
  bool joined = false;
  std::vector<SoakRow> rows;  // start (after join), baseline, every interval, end
  SoakRow baseline;
  uint64_t heapGrowthKb = 0;
  uint64_t rssGrowthKb = 0;
  bool withinBound = false;
};

SoakResult RunSoak(const SoakOptions& aOptions);
// Prints the table (or one JSON object); returns 0 within the bound, 1 if
// the memory grew past it or a node never joined.
int PrintSoak(const SoakOptions& aOptions, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
