// libFuzzer target for the scenario reader (TOML, scenario.hpp): arbitrary
// text, and the first line doubling as a --set override. Invariants: the
// only exception is ScenarioError with a message; a scenario that parses has
// its values inside the ranges docs/scenarios.md states.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "bsn/sim/scenario.hpp"

namespace {

bool Finite(const bsn::sim::Vec3& aV) {
  return std::isfinite(aV.x) && std::isfinite(aV.y) && std::isfinite(aV.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* aData, size_t aSize) {
  using namespace bsn::sim;
  const std::string text(reinterpret_cast<const char*>(aData), aSize);
  std::vector<std::string> overrides;
  const size_t newline = text.find('\n');
  if (newline != std::string::npos && newline > 0 && text[0] == '#') {
    overrides.push_back(text.substr(1, newline - 1));  // "#nodes=3" -> --set nodes=3
  }
  try {
    const Scenario scenario = ParseScenario(text, "fuzz.toml", overrides);
    if (!(scenario.duration > 0.0) || !std::isfinite(scenario.duration)) std::abort();
    if (scenario.star.nodes < 0 || scenario.coordinator.channel < 11 || scenario.coordinator.channel > 26) {
      std::abort();
    }
    if (!Finite(scenario.coordinator.position)) std::abort();
    for (const InterferenceConfig& i : scenario.interference) {
      if (!Finite(i.position) || !(i.dutyCycle >= 0.0 && i.dutyCycle <= 1.0)) std::abort();
    }
    for (const FaultConfig& f : scenario.faults) {
      if (!(f.at >= 0.0) || !(f.duration >= 0.0)) std::abort();
    }
  } catch (const ScenarioError& aError) {
    if (aError.what()[0] == '\0') std::abort();
  }
  return 0;
}
