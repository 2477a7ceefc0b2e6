// `bsn rangetest`: per distance, N frames through the full MAC (CSMA-CA,
// ACK, retries) between one device and the coordinator; measured
// first-attempt PER beside the Annex E analytical PER, delivery after
// retries, RSSI/LQI; table, --json, --csv, and a PNG plot via matplotlib.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bsn/commands.hpp"
#include "bsn/sim/plain_mac_security.hpp"
#include "bsn/sim/range_test.hpp"

namespace bsn::tools {

namespace {

struct RangeOptions {
  std::string distance = "10:150:10";
  int txPower = 0;
  int payload = 20;
  std::string security = sim::kDefaultSecurityName;
  int frames = 1000;
  int channel = 11;
  std::string model = "log-distance-fixed";
  uint64_t seed = 1;
  bool json = false;
  bool csv = false;
  std::string plot;
};

// The plot script: PER (measured and analytical) and delivery after
// retries against distance.
constexpr const char kPlotScript[] = R"py(
import csv, sys
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("matplotlib is not installed (Debian: python3-matplotlib)\n")
    sys.exit(3)
rows = list(csv.DictReader(open(sys.argv[1])))
d = [float(r["distance_m"]) for r in rows]
fig, ax = plt.subplots(figsize=(7, 4.5))
ax.plot(d, [float(r["per_first_attempt"]) for r in rows], "o", label="PER, first attempt (measured)")
ax.plot(d, [float(r["analytical_per"]) for r in rows], "-", label="PER, Annex E analytical")
ax.plot(d, [float(r["delivery_after_retries"]) for r in rows], "s--", label="delivery after retries")
ax.set_xlabel("distance (m)")
ax.set_ylabel("probability")
ax.set_ylim(-0.02, 1.02)
ax.grid(True, alpha=0.3)
ax.legend()
ax.set_title(sys.argv[3])
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
)py";

void Plot(const std::vector<sim::RangePoint>& aPoints, const std::string& aPath, const std::string& aTitle) {
  const std::string base = aPath + ".tmp";
  const std::string csvPath = base + ".csv";
  const std::string scriptPath = base + ".py";
  {
    std::ofstream csv(csvPath);
    std::ofstream script(scriptPath);
    csv << sim::FormatRangeCsv(aPoints);
    script << kPlotScript;
    if (!csv || !script) throw CommandError{1, "--plot: cannot write temporary files next to '" + aPath + "'"};
  }
  const std::string command = "/usr/bin/python3 '" + scriptPath + "' '" + csvPath + "' '" + aPath + "' '" + aTitle + "'";
  const int status = std::system(command.c_str());
  std::remove(csvPath.c_str());
  std::remove(scriptPath.c_str());
  if (status != 0) {
    throw CommandError{1, "--plot: /usr/bin/python3 with matplotlib failed (is python3-matplotlib installed?); "
                          "the table was printed, no PNG written"};
  }
}

void Run(const RangeOptions& aOptions) {
  if (aOptions.json && aOptions.csv) throw CommandError{2, "--json and --csv exclude each other"};
  std::vector<double> distances;
  try {
    distances = sim::ParseDistanceRange(aOptions.distance);
  } catch (const std::invalid_argument& error) {
    throw CommandError{2, error.what()};
  }
  if (aOptions.txPower < -30 || aOptions.txPower > 10) throw CommandError{2, "--tx-power must be -30..10 dBm"};
  mac::SecurityLevel security = mac::SecurityLevel::kNone;
  if (!sim::ParseSecurityLevelName(aOptions.security, security)) {
    std::string names;
    for (const std::string& name : sim::SecurityLevelNames()) names += (names.empty() ? "" : ", ") + name;
    throw CommandError{2, "--security must be one of " + names + " (got '" + aOptions.security + "')"};
  }
  const int maxPayload = sim::MaxPlainMacPayload(security);
  if (aOptions.payload < 4 || aOptions.payload > maxPayload) {
    throw CommandError{2, "--payload must be 4.." + std::to_string(maxPayload) + " octets at --security " +
                              aOptions.security + " (4-octet counter; 127 - 11 octets of header and FCS - " +
                              std::to_string(sim::SecurityOverheadOctets(security)) +
                              " of auxiliary security header and MIC)"};
  }
  if (aOptions.frames < 1 || aOptions.frames > 10000000) throw CommandError{2, "--frames must be 1..10000000"};
  if (aOptions.channel < 11 || aOptions.channel > 26) throw CommandError{2, "--channel must be 11..26"};
  sim::RangeTestConfig config;
  // The star preset's channel (46.68 dB at 1 m, n = 3, -107 dBm noise
  // floor) unless another model is named; the other models keep their own
  // reference loss but use the same receiver.
  config.channel.model = aOptions.model;
  if (aOptions.model == "log-distance") config.channel.shadowingSigmaDb = 4.0;
  if (aOptions.model == "on-body-cm3") config.channel.shadowingSigmaDb = 3.8;
  if (aOptions.model != "log-distance-fixed" && aOptions.model != "log-distance" && aOptions.model != "free-space" &&
      aOptions.model != "on-body-cm3") {
    throw CommandError{2, "--model must be log-distance-fixed, log-distance, free-space or on-body-cm3 (got '" +
                              aOptions.model + "')"};
  }
  config.txPowerDbm = aOptions.txPower;
  config.payload = aOptions.payload;
  config.security = security;
  config.frames = aOptions.frames;
  config.radioChannel = aOptions.channel;
  config.seed = aOptions.seed;
  std::vector<sim::RangePoint> points;
  for (const double d : distances) points.push_back(sim::RunRangePoint(config, d));
  if (aOptions.json) {
    std::cout << sim::FormatRangeJson(points);
  } else if (aOptions.csv) {
    std::cout << sim::FormatRangeCsv(points);
  } else {
    std::printf("bsn rangetest: model %s, channel %d, tx power %d dBm, %d-octet payload, security %s (PSDU %d), "
                "%d frames per point, noise floor %.1f dBm, seed %llu\n\n",
                aOptions.model.c_str(), aOptions.channel, aOptions.txPower, aOptions.payload, aOptions.security.c_str(),
                sim::RangePsduLength(aOptions.payload, security), aOptions.frames, config.channel.noiseFloorDbm, static_cast<unsigned long long>(aOptions.seed));
    std::cout << sim::FormatRangeText(points);
    uint64_t rejected = 0, micFailures = 0;
    for (const sim::RangePoint& point : points) {
      rejected += point.securityRejected;
      micFailures += point.micFailures;
    }
    if (security != mac::SecurityLevel::kNone) {
      std::printf("\nsecurity %s: %llu received frames rejected (%llu MIC failures)\n", aOptions.security.c_str(),
                  static_cast<unsigned long long>(rejected), static_cast<unsigned long long>(micFailures));
    }
  }
  if (!aOptions.plot.empty()) {
    Plot(points, aOptions.plot,
         "rangetest: " + aOptions.model + ", " + std::to_string(aOptions.txPower) + " dBm, " +
             std::to_string(aOptions.payload) + "-octet payload, security " + aOptions.security);
    if (!aOptions.json && !aOptions.csv) std::printf("\nplot: %s\n", aOptions.plot.c_str());
  }
}

}  // namespace

void RegisterRangetestCommand(CLI::App& aApp) {
  auto options = std::make_shared<RangeOptions>();
  CLI::App* command = aApp.add_subcommand(
      "rangetest", "Frames through the full MAC (ACK, retries) per distance: measured PER beside the analytical PER");
  command->add_option("--distance", options->distance, "Distances A:B:STEP in metres (or one distance)")
      ->capture_default_str();
  command->add_option("--tx-power", options->txPower, "Transmit power, dBm")->capture_default_str();
  command->add_option("--payload", options->payload, "MAC payload octets")->capture_default_str();
  command->add_option("--security", options->security,
                      "MAC security of the data frames: none, mic-32, mic-64, mic-128, enc-mic-32, enc-mic-64, "
                      "enc-mic-128 (the analytical PER uses the secured PSDU length)")
      ->capture_default_str();
  command->add_option("--frames", options->frames, "Frames per point")->capture_default_str();
  command->add_option("--channel", options->channel, "802.15.4 channel 11..26")->capture_default_str();
  command->add_option("--model", options->model,
                      "Path loss: log-distance-fixed (46.68 dB at 1 m, n = 3), log-distance (Friis at 1 m, n = 3, "
                      "sigma 4 dB), free-space, on-body-cm3")
      ->capture_default_str();
  command->add_option("--seed", options->seed, "Seed")->capture_default_str();
  command->add_flag("--json", options->json, "Print the points as a JSON array");
  command->add_flag("--csv", options->csv, "Print the points as CSV");
  command->add_option("--plot", options->plot, "Write a PNG plot (needs /usr/bin/python3 with matplotlib)");
  command->callback([options] { Run(*options); });
}

}  // namespace bsn::tools
