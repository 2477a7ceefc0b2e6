// A body scenario (scenario = "body", docs/scenarios.md) as the config
// RunBodyNetwork takes.
#pragma once

#include "bsn/sim/body_network_config.hpp"
#include "bsn/sim/scenario.hpp"

namespace bsn::sim {

// Throws ScenarioError for a scenario that is not a body scenario or asks
// for something the body network does not model (a node crystal error).
BodyNetworkConfig BodyNetworkConfigFromScenario(const Scenario& aScenario);

}  // namespace bsn::sim
