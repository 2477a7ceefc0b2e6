// bsn bench NAME [--json] [--list]: runs a named benchmark and prints its
// tables. A registry, so each area adds its own: append an entry to
// kBenchmarks (or a block in AllBenchmarks for a table of them) with a run
// function that prints text or JSON to the stream and returns an exit code.
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bsn/commands.hpp"
#include "capacity_bench.hpp"
#include "multichannel_bench.hpp"
#include "node_benches.hpp"
#include "sim_speed_bench.hpp"
#include "soak_bench.hpp"
#include "sync_bench.hpp"
#include "view_bench.hpp"

namespace bsn::tools {

namespace {

struct BenchArgs {
  std::string name;
  bool json = false;
  bool list = false;
  std::string data;  // optional input directory (e.g. BROAD trials)
};

struct BenchEntry {
  std::string name;
  std::string description;
  std::function<int(const BenchArgs&, std::ostream&)> run;
};

std::vector<BenchEntry> AllBenchmarks() {
  std::vector<BenchEntry> entries;
  // node/: goniometer, dynamic, magnetic, broad, fusion-cost.
  size_t count = 0;
  const bench::NodeBenchEntry* node = bench::GetNodeBenches(count);
  for (size_t i = 0; i < count; ++i) {
    auto run = node[i].run;
    entries.push_back({node[i].name, node[i].description, [run](const BenchArgs& aArgs, std::ostream& aOut) {
                         bench::NodeBenchOptions options;
                         options.broadDir = aArgs.data;
                         const bench::Report report = run(options);
                         if (aArgs.json) {
                           bench::PrintJson(report, aOut);
                         } else {
                           bench::PrintText(report, aOut);
                         }
                         return 0;
                       }});
  }
  // bench/streaming (issue 9): network time alignment.
  entries.push_back({"sync", "network time alignment of 24 nodes to beacon SFD timestamps, 10 min virtual",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintSyncBench(bench::SyncBenchOptions{}, aArgs.json, aOut);
                     }});
  // bench/host_sdk (issue 9): 3 coordinators x 24 nodes merged into one host time base.
  entries.push_back({"multichannel", "3 coordinators x 24 nodes at 100 Hz (+/-50 ppm, 20 ms jitter) merged by the host SDK; alignment vs truth",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintMultichannelBench(bench::MultichannelOptions{}, aArgs.json, aOut);
                     }});
  // bench/streaming (issue 9): capacity of one channel per MAC mode, rate and frame error rate.
  entries.push_back({"capacity", "largest node count with >= 99.9 % delivery and p99 <= 100 ms, nonbeacon vs BSN schedule",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintCapacityBench(bench::CapacityBenchOptions{}, aArgs.json, aOut);
                     }});
  // bench/streaming (issue 9): the measured slot-form batch sizes the capacity bench is driven by.
  entries.push_back({"batch-sizes", "slot-form orientation delta batch sizes of the fused body motion per rate and BO (mean, p50, p90, p99, max)",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintBatchSizeBench(bench::BatchSizeBenchOptions{}, aArgs.json, aOut);
                     }});
  // bench/soak (issue 10): 24 nodes for 1 simulated hour, host memory at start and end.
  entries.push_back({"soak", "24 nodes for 1 simulated hour into the host SDK; memory growth within its bound",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintSoak(bench::SoakOptions{}, aArgs.json, aOut);
                     }});
  // bench/sim (issue 8): simulation speed, star and the body presets.
  entries.push_back({"sim", "simulated node-seconds per wall second: star 1/8/24 nodes at 100 Hz, body presets with fusion",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintSimSpeedBench(bench::SimSpeedOptions{}, aArgs.json, aOut);
                     }});
  // bench/view (issue 11): the live view's server and page.
  entries.push_back({"view-server", "samples/s decoded with the view server feeding 0, 1 and 4 WebSocket clients vs decoder only",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       return bench::PrintViewServerBench(bench::ViewBenchOptions{}, aArgs.json, aOut);
                     }});
  entries.push_back({"view-page", "frame rate of the live-view page in headless chromium with 24 nodes",
                     [](const BenchArgs& aArgs, std::ostream& aOut) {
                       std::error_code error;
                       const std::string self = std::filesystem::read_symlink("/proc/self/exe", error).string();
                       return bench::PrintViewPageBench(self, aArgs.json, aOut);
                     }});
  // Other areas: add their entries here.
  return entries;
}

}  // namespace

void RegisterBenchCommand(CLI::App& aApp) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* command = aApp.add_subcommand("bench", "Run a named benchmark and print its tables (--list shows them)");
  command->add_option("name", args->name, "Benchmark name (see --list)");
  command->add_flag("--json", args->json, "Print the tables as JSON");
  command->add_flag("--list", args->list, "List the benchmarks");
  command->add_option("--data", args->data, "Input data directory, for benchmarks that read files (broad)");
  command->callback([args] {
    const std::vector<BenchEntry> entries = AllBenchmarks();
    if (args->list || args->name.empty()) {
      for (const BenchEntry& e : entries) {
        std::cout << e.name << "\t" << e.description << "\n";
      }
      if (args->name.empty() && !args->list) {
        throw CommandError{2, "bench: expected a benchmark NAME (listed above)"};
      }
      return;
    }
    for (const BenchEntry& e : entries) {
      if (e.name == args->name) {
        const int code = e.run(*args, std::cout);
        if (code != 0) {
          throw CommandError{code, "bench " + e.name + " failed"};
        }
        return;
      }
    }
    std::string names;
    for (const BenchEntry& e : entries) {
      names += " " + e.name;
    }
    throw CommandError{2, "bench: unknown benchmark '" + args->name + "'; expected one of:" + names};
  });
}

}  // namespace bsn::tools
