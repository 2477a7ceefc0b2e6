// The star scenario: end devices on a circle around a PAN coordinator, each
// sending plain MAC data frames with ACK request through the nonbeacon MAC
// (unslotted CSMA-CA, default PIB) over the simulated Medium in virtual
// time. No NWK, no fusion: the comparison point with ns-3's lr-wpan.
#pragma once

#include <functional>
#include <string>

#include "bsn/sim/run_summary.hpp"
#include "bsn/sim/scenario.hpp"

namespace bsn::sim {

struct RunOptions {
  std::string pcapPath;  // empty: no capture
  // Fold every tx start and rx outcome into RunSummary's trace hash
  // (phy::TraceHasher): a one-number "same seed, same run" check, which costs
  // a tenth of a busy run, so it is computed only when asked for.
  bool traceHash = false;
  // Called every simulated 0.1 s with the fraction done (progress bar).
  std::function<void(double)> progress;
};

// Runs aScenario (kind "star") for its duration, then lets frames in flight
// finish (0.5 s), and summarises. Throws ScenarioError for a scenario it
// cannot run and std::runtime_error if the pcap cannot be written.
RunSummary RunStar(const Scenario& aScenario, const RunOptions& aOptions = {});

}  // namespace bsn::sim
