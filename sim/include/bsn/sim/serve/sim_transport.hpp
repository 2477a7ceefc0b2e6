// The `sim:` stream scheme: sim:SCENARIO[?realtime=1|0&seconds=N&seed=S&speed=F]
// runs a body scenario (a preset such as lower-body-7, or a .toml file) in
// process and hands its coordinator's host link to the host SDK as if it
// came from a serial port: host receive times from the system clock,
// commands written to the transport reach the coordinator. realtime=1 (the
// default) paces virtual time to the wall clock; realtime=0 runs as fast as
// possible. The stream ends cleanly (closed handler with no error) when the
// scenario's duration is reached. Host only.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bsn/host/transport.hpp"
#include "bsn/sim/body_network.hpp"

namespace bsn::sim {

// A body scenario as BodyNetwork takes it.
struct BodyRun {
  std::string name;
  BodyNetworkConfig config;
  BodyRunOptions options;  // faults and interference from the scenario
};

// Loads a body scenario (preset or file) with "key=value" overrides; throws
// ScenarioError (with key and line) for a bad one or one that is not a body
// scenario (star and range have no coordinator host link).
BodyRun LoadBodyRun(const std::string& aNameOrPath, const std::vector<std::string>& aOverrides = {});

// Opens sim:...; throws host::UriError for a bad query value and
// host::TransportError for a scenario that cannot run (the message says why).
std::unique_ptr<host::Transport> OpenSimTransport(const host::Uri& aUri);

// Adds the `sim` scheme to aRegistry (the bsn CLI and the Python module
// call this at start-up). Idempotent.
void RegisterSimTransport(host::TransportRegistry& aRegistry = host::TransportRegistry::Default());

}  // namespace bsn::sim
