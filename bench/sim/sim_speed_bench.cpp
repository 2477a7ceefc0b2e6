#include "sim_speed_bench.hpp"

#include <cstdio>

#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/body_network.hpp"
#include "bsn/sim/scenario.hpp"
#include "bsn/sim/star_network.hpp"

namespace bsn::bench {

std::vector<SimSpeedRow> RunSimSpeedBench(const SimSpeedOptions& aOptions) {
  std::vector<SimSpeedRow> rows;
  const std::string seed = "seed=" + std::to_string(aOptions.seed);
  for (int nodes : {1, 8, 24}) {
    const sim::Scenario scenario = sim::LoadScenario(
        "star", {"nodes=" + std::to_string(nodes), "rate=100", "duration=" + std::to_string(aOptions.starSeconds), seed});
    const sim::RunSummary summary = sim::RunStar(scenario);
    SimSpeedRow row;
    row.scenario = "star";
    row.nodes = nodes;
    row.rateHz = 100;
    row.sent = summary.network.framesSent;
    row.delivery = summary.network.deliveryRatio;
    row.simSeconds = summary.network.simSeconds;
    row.wallSeconds = summary.network.wallSeconds;
    rows.push_back(row);
  }
  for (const std::string& preset : aOptions.bodyPresets) {
    const sim::Scenario scenario =
        sim::LoadScenario(preset, {"duration=" + std::to_string(aOptions.bodySeconds), seed});
    const sim::BodyNetworkConfig config = sim::BodyNetworkConfigFromScenario(scenario);
    const sim::BodyNetworkResult result = sim::RunBodyNetwork(config);
    SimSpeedRow row;
    row.scenario = preset;
    row.nodes = static_cast<int>(config.nodes.size());
    row.rateHz = config.rateHz;
    row.sent = result.samplesExpected;
    row.delivery = result.deliveryRatio;
    row.simSeconds = result.simSeconds;
    row.wallSeconds = result.wallSeconds;
    rows.push_back(row);
  }
  return rows;
}

int PrintSimSpeedBench(const SimSpeedOptions& aOptions, bool aJson, std::ostream& aOut) {
  const std::vector<SimSpeedRow> rows = RunSimSpeedBench(aOptions);
  char line[256];
  if (aJson) {
    aOut << "[";
    for (size_t i = 0; i < rows.size(); ++i) {
      const SimSpeedRow& r = rows[i];
      std::snprintf(line, sizeof(line),
                    "%s{\"scenario\":\"%s\",\"nodes\":%d,\"rate_hz\":%d,\"sent\":%llu,\"delivery_ratio\":%.6f,"
                    "\"sim_seconds\":%.3f,\"wall_seconds\":%.4f,\"node_seconds_per_wall_second\":%.1f,"
                    "\"real_time_factor\":%.1f}",
                    i ? "," : "", r.scenario.c_str(), r.nodes, r.rateHz, static_cast<unsigned long long>(r.sent),
                    r.delivery, r.simSeconds, r.wallSeconds, r.NodeSecondsPerWallSecond(), r.RealTimeFactor());
      aOut << line;
    }
    aOut << "]\n";
    return 0;
  }
  std::snprintf(line, sizeof(line),
                "bsn sim speed, one thread, virtual time, seed %llu: star (plain MAC, 20-octet payload + ACK, 5 m "
                "circle) %.0f s; body presets (MAC/NWK/APS, fusion on every node, host SDK decoding) %.0f s\n\n",
                static_cast<unsigned long long>(aOptions.seed), aOptions.starSeconds, aOptions.bodySeconds);
  aOut << line;
  aOut << "| scenario     | nodes | rate Hz | frames/samples | delivery | wall s | node-s / wall s | x real time |\n";
  aOut << "|--------------|-------|---------|----------------|----------|--------|-----------------|-------------|\n";
  for (const SimSpeedRow& r : rows) {
    std::snprintf(line, sizeof(line), "| %-12s | %5d | %7d | %14llu | %7.2f%% | %6.3f | %15.0f | %11.0f |\n",
                  r.scenario.c_str(), r.nodes, r.rateHz, static_cast<unsigned long long>(r.sent), 100.0 * r.delivery,
                  r.wallSeconds, r.NodeSecondsPerWallSecond(), r.RealTimeFactor());
    aOut << line;
  }
  aOut << "\nstar: frames sent/delivered at the MAC; body: samples taken by the nodes / decoded by the host SDK\n"
          "(the last ~200 ms batch per node is still in flight when a run ends and counts as not delivered).\n"
          "ns-3 lr-wpan comparison: tools/bench-ns3.sh BUILD_DIR (optional libns3-dev, target bench_ns3_star).\n";
  return 0;
}

}  // namespace bsn::bench
