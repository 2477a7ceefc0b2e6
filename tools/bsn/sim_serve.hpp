// `bsn sim SCENARIO --realtime --serve tcp://HOST:PORT --pty`: a body run
// paced to the wall clock whose coordinator host link is served to TCP
// clients and/or a pseudo-terminal, as a hardware coordinator's would be.
#pragma once

#include <cstdint>
#include <string>

#include "CLI/CLI.hpp"
#include "bsn/sim/body_network.hpp"

namespace bsn::tools {

struct SimServeOptions {
  bool realTime = false;
  double speed = 1.0;       // virtual seconds per wall second (--realtime)
  std::string serve;        // tcp://HOST:PORT; empty: no TCP
  bool pty = false;
  uint32_t baud = 115200;   // the pty's pacing (the coordinator's UART)

  bool Active() const { return realTime || !serve.empty() || pty; }
};

// Adds --realtime, --speed, --serve, --pty, --baud to `bsn sim`.
void AddSimServeOptions(CLI::App& aCommand, SimServeOptions& aOptions);

// Runs the network as aServe asks. Prints "serving tcp://HOST:PORT" and/or
// "pty /dev/pts/N" on stdout (flushed) before the run starts; Ctrl-C ends
// the run early with a summary. Throws CommandError (2: bad option, 1: the
// run or the socket failed).
sim::BodyNetworkResult RunServedBody(const sim::BodyNetworkConfig& aConfig, const sim::BodyRunOptions& aOptions,
                                     const SimServeOptions& aServe);

// Registers the sim: stream scheme (sim:lower-body-7) for every command
// that opens a URI (monitor, record, node, view).
void RegisterSimStreamScheme(CLI::App& aApp);

}  // namespace bsn::tools
