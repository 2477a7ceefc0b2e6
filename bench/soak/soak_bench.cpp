// The soak run: see soak_bench.hpp.
#include "soak_bench.hpp"

#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "fault_network.hpp"

namespace bsn::bench {
namespace {

uint64_t RssKb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoull(line.substr(6));
  }
  return 0;
}

// Under AddressSanitizer malloc is ASan's and mallinfo2 reads zero: ask its
// allocator instead (weak, so a plain build links without it).
extern "C" size_t __sanitizer_get_current_allocated_bytes() __attribute__((weak));

uint64_t HeapKb() {
  if (__sanitizer_get_current_allocated_bytes != nullptr) return __sanitizer_get_current_allocated_bytes() / 1024;
  const struct mallinfo2 info = mallinfo2();
  return (info.uordblks + info.hblkhd) / 1024;  // in use: arena chunks + mmapped blocks
}

uint64_t Growth(uint64_t aFrom, uint64_t aTo) { return aTo > aFrom ? aTo - aFrom : 0; }

}  // namespace

SoakResult RunSoak(const SoakOptions& aOptions) {
  const auto wallStart = std::chrono::steady_clock::now();
  faults::FaultNetworkConfig config;
  config.seed = aOptions.seed;
  config.nodes = aOptions.nodes;
  config.rateHz = aOptions.rateHz;
  config.keepSamples = false;  // counts only: the soak measures the SDK, not a growing test log
  faults::FaultNetwork network(config);
  SoakResult result;
  result.joined = network.Start(10000000);

  const TimeUs t0 = network.Now();
  auto row = [&] {
    SoakRow r;
    r.virtualSeconds = static_cast<double>(network.Now() - t0) * 1e-6;
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    for (size_t i = 0; i < network.NodeCount(); ++i) {
      r.samples += network.ReceivedCount(i);
      r.lostSlots += network.LostCount(i);
    }
    r.rssKb = RssKb();
    r.heapKb = HeapKb();
    return r;
  };
  result.rows.push_back(row());
  const uint32_t warmup = std::min(aOptions.warmupSeconds, aOptions.seconds);
  network.RunFor(static_cast<TimeUs>(warmup) * 1000000);
  result.baseline = row();
  result.rows.push_back(result.baseline);
  uint32_t at = warmup;
  while (at < aOptions.seconds) {
    const uint32_t step = std::min(aOptions.reportSeconds - at % aOptions.reportSeconds, aOptions.seconds - at);
    network.RunFor(static_cast<TimeUs>(step) * 1000000);
    at += step;
    result.rows.push_back(row());
  }
  const SoakRow& end = result.rows.back();
  result.heapGrowthKb = Growth(result.baseline.heapKb, end.heapKb);
  result.rssGrowthKb = Growth(result.baseline.rssKb, end.rssKb);
  result.withinBound = result.joined && result.heapGrowthKb <= aOptions.heapBoundKb &&
                       result.rssGrowthKb <= aOptions.rssBoundKb;
  return result;
}

int PrintSoak(const SoakOptions& aOptions, bool aJson, std::ostream& aOut) {
  const SoakResult result = RunSoak(aOptions);
  char line[256];
  if (aJson) {
    aOut << "{\"nodes\":" << aOptions.nodes << ",\"seconds\":" << aOptions.seconds << ",\"rate_hz\":" << aOptions.rateHz
         << ",\"joined\":" << (result.joined ? "true" : "false") << ",\"rows\":[";
    for (size_t i = 0; i < result.rows.size(); ++i) {
      const SoakRow& r = result.rows[i];
      std::snprintf(line, sizeof(line),
                    "%s{\"virtual_s\":%.0f,\"wall_s\":%.1f,\"samples\":%llu,\"lost_slots\":%llu,\"rss_kb\":%llu,"
                    "\"heap_kb\":%llu}",
                    i ? "," : "", r.virtualSeconds, r.wallSeconds, static_cast<unsigned long long>(r.samples),
                    static_cast<unsigned long long>(r.lostSlots), static_cast<unsigned long long>(r.rssKb),
                    static_cast<unsigned long long>(r.heapKb));
      aOut << line;
    }
    aOut << "],\"heap_growth_kb\":" << result.heapGrowthKb << ",\"rss_growth_kb\":" << result.rssGrowthKb
         << ",\"heap_bound_kb\":" << aOptions.heapBoundKb << ",\"rss_bound_kb\":" << aOptions.rssBoundKb
         << ",\"within_bound\":" << (result.withinBound ? "true" : "false") << "}\n";
    return result.withinBound ? 0 : 1;
  }
  aOut << "soak: " << aOptions.nodes << " nodes at " << aOptions.rateHz << " Hz, " << aOptions.seconds
       << " s virtual, coordinator -> host link -> host SDK decoder (one process); memory of this process\n";
  std::snprintf(line, sizeof(line), "%10s %9s %12s %10s %9s %10s %9s\n", "virtual_s", "wall_s", "samples",
                "lost_slots", "delivery", "rss_kb", "heap_kb");
  aOut << line;
  for (const SoakRow& r : result.rows) {
    const double total = static_cast<double>(r.samples + r.lostSlots);
    std::snprintf(line, sizeof(line), "%10.0f %9.1f %12llu %10llu %8.3f%% %10llu %9llu\n", r.virtualSeconds,
                  r.wallSeconds, static_cast<unsigned long long>(r.samples),
                  static_cast<unsigned long long>(r.lostSlots), total > 0 ? 100.0 * r.samples / total : 0.0,
                  static_cast<unsigned long long>(r.rssKb), static_cast<unsigned long long>(r.heapKb));
    aOut << line;
  }
  std::snprintf(line, sizeof(line),
                "growth after the %u s warm-up: heap %llu KB (bound %llu), RSS %llu KB (bound %llu): %s\n",
                std::min(aOptions.warmupSeconds, aOptions.seconds), static_cast<unsigned long long>(result.heapGrowthKb),
                static_cast<unsigned long long>(aOptions.heapBoundKb),
                static_cast<unsigned long long>(result.rssGrowthKb),
                static_cast<unsigned long long>(aOptions.rssBoundKb),
                !result.joined ? "FAIL (a node did not join)" : result.withinBound ? "ok" : "FAIL");
  aOut << line;
  return result.withinBound ? 0 : 1;
}

}  // namespace bsn::bench
