// `bsn sim`: runs a scenario (a preset or a TOML file, docs/scenarios.md)
// in virtual time as fast as possible and prints the per-node and network
// summary (table or --json): the star/range scenarios through RunStar, the
// body scenarios through RunBodyNetwork.
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "bsn/commands.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/sim/body/body_scenario.hpp"
#include "bsn/sim/body_network.hpp"
#include "bsn/sim/scenario.hpp"
#include "bsn/sim/star_network.hpp"
#include "bsn/sim_serve.hpp"  // simrt: --realtime/--serve/--pty

namespace bsn::tools {

namespace {

struct SimOptions {
  std::string scenario;
  double seconds = 0.0;  // 0: the scenario's duration
  int64_t seed = -1;     // < 0: the scenario's seed
  std::vector<std::string> sets;
  std::string record;
  std::string pcap;
  bool json = false;
  bool list = false;
  bool traceHash = false;
  SimServeOptions serve;  // simrt: --realtime/--serve/--pty (sim_serve.cpp)
};

void PrintProgress(double aFraction) {
  constexpr int kWidth = 40;
  const int filled = static_cast<int>(aFraction * kWidth);
  std::fprintf(stderr, "\r[%s%s] %3d%%", std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(kWidth - filled), ' ').c_str(), static_cast<int>(aFraction * 100.0));
  if (aFraction >= 1.0) std::fprintf(stderr, "\n");
}

// A body scenario: coordinator and MARG nodes on the moving body, decoded
// by the host SDK (RunBodyNetwork).
void RunBody(const sim::Scenario& aScenario, const SimOptions& aOptions) {
  sim::BodyNetworkConfig config;
  try {
    config = sim::BodyNetworkConfigFromScenario(aScenario);
  } catch (const sim::ScenarioError& error) {
    throw CommandError{2, error.what()};
  }
  config.recordPath = aOptions.record;
  sim::BodyRunOptions options;
  options.faults = aScenario.faults;
  options.interference = aScenario.interference;
  options.pcapPath = aOptions.pcap;
  if (!aOptions.json && isatty(STDERR_FILENO)) options.progress = PrintProgress;
  sim::BodyNetworkResult result;
  try {
    // simrt: a paced or served run goes through sim_serve.cpp.
    result = aOptions.serve.Active() ? RunServedBody(config, options, aOptions.serve)
                                     : sim::RunBodyNetwork(config, options);
  } catch (const host::RecordingError& error) {
    throw CommandError{1, error.what()};
  } catch (const std::invalid_argument& error) {
    throw CommandError{2, error.what()};
  } catch (const std::runtime_error& error) {
    throw CommandError{1, error.what()};
  }
  if (aOptions.json) {
    std::cout << sim::FormatBodyNetworkJson(result) << "\n";
  } else {
    std::cout << sim::FormatBodyNetworkText(result);
    if (!aOptions.record.empty()) std::cout << "recording: " << aOptions.record << "\n";
    if (!aOptions.pcap.empty()) std::cout << "pcap: " << aOptions.pcap << "\n";
  }
}

void Run(const SimOptions& aOptions) {
  if (aOptions.list) {
    for (const sim::PresetInfo& preset : sim::Presets()) std::printf("%-13s %s\n", preset.name, preset.description);
    return;
  }
  if (aOptions.scenario.empty()) throw CommandError{2, "give a SCENARIO (a preset, see --list, or a .toml file)"};
  std::vector<std::string> overrides = aOptions.sets;
  if (aOptions.seconds != 0.0) overrides.push_back("duration=" + std::to_string(aOptions.seconds));
  if (aOptions.seed >= 0) overrides.push_back("seed=" + std::to_string(aOptions.seed));
  sim::Scenario scenario;
  try {
    scenario = sim::LoadScenario(aOptions.scenario, overrides);
  } catch (const sim::ScenarioError& error) {
    throw CommandError{2, error.what()};
  }
  if (scenario.kind == "body") {
    if (aOptions.traceHash) {
      throw CommandError{2, "--trace-hash is computed by the star/range scenarios; a body run's check of "
                            "\"same seed, same run\" is its byte-identical --record"};
    }
    RunBody(scenario, aOptions);
    return;
  }
  if (aOptions.serve.Active()) {  // simrt
    throw CommandError{2, "--realtime, --serve and --pty need a body scenario (a coordinator host link); '" +
                              scenario.name + "' is a plain-MAC " + scenario.kind + " scenario"};
  }
  if (!aOptions.record.empty()) {
    throw CommandError{2, "--record needs a coordinator host link; the star/range scenarios are plain MAC "
                          "(no host link): use a body scenario (lower-body-7, upper-body, full-body-15, goniometer)"};
  }
  sim::RunOptions options;
  options.pcapPath = aOptions.pcap;
  options.traceHash = aOptions.traceHash;
  if (!aOptions.json && isatty(STDERR_FILENO)) options.progress = PrintProgress;
  sim::RunSummary summary;
  try {
    summary = sim::RunStar(scenario, options);
  } catch (const sim::ScenarioError& error) {
    throw CommandError{2, error.what()};
  } catch (const std::runtime_error& error) {
    throw CommandError{1, error.what()};
  }
  if (aOptions.json) {
    std::cout << sim::FormatSummaryJson(summary) << "\n";
  } else {
    std::cout << sim::FormatSummaryText(summary);
    if (!aOptions.pcap.empty()) std::cout << "pcap: " << aOptions.pcap << "\n";
  }
}

}  // namespace

void RegisterSimCommand(CLI::App& aApp) {
  auto options = std::make_shared<SimOptions>();
  CLI::App* command = aApp.add_subcommand(
      "sim", "Run a network scenario (preset or TOML file) in virtual time and print the per-node and network summary");
  command->add_option("scenario", options->scenario, "Preset name (see --list) or scenario .toml file");
  command->add_flag("--list", options->list, "List the presets");
  command->add_option("--seconds", options->seconds, "Simulated seconds (overrides duration)");
  command->add_option("--seed", options->seed, "Seed (overrides seed)");
  command->add_option("--set", options->sets, "Override a scenario key: KEY=VALUE (dotted keys for tables), repeatable");
  command->add_option("--record", options->record, "Write a .bsnrec of the coordinator's host link");
  command->add_option("--pcap", options->pcap, "Write every frame on the air to a pcap file");
  command->add_flag("--json", options->json, "Print the summary as one JSON object");
  command->add_flag("--trace-hash", options->traceHash,
                    "Star/range: hash every frame start and reception outcome into network.trace_hash");
  AddSimServeOptions(*command, options->serve);  // simrt
  command->callback([options] { Run(*options); });
}

}  // namespace bsn::tools
