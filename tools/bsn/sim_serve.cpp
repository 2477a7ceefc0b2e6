// `bsn sim ... --realtime --serve/--pty`: see sim_serve.hpp.
#include "bsn/sim_serve.hpp"

#include <csignal>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "bsn/commands.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/sim/serve/paced_run.hpp"
#include "bsn/sim/serve/pty_host_link.hpp"
#include "bsn/sim/serve/sim_transport.hpp"
#include "bsn/sim/serve/tcp_host_link_server.hpp"

namespace bsn::tools {

namespace {

volatile std::sig_atomic_t gInterrupted = 0;  // set by SIGINT/SIGTERM only
void HandleSignal(int) { gInterrupted = 1; }

}  // namespace

void AddSimServeOptions(CLI::App& aCommand, SimServeOptions& aOptions) {
  aCommand.add_flag("--realtime", aOptions.realTime, "Pace virtual time to the wall clock (body scenarios)");
  aCommand.add_option("--speed", aOptions.speed, "With --realtime: virtual seconds per wall second (default 1)")
      ->check(CLI::Range(0.01, 1000.0));
  aCommand.add_option("--serve", aOptions.serve,
                      "Serve the coordinator's host link to TCP clients: tcp://HOST:PORT (port 0: any free port)");
  aCommand.add_flag("--pty", aOptions.pty, "Serve the host link on a pseudo-terminal (its path is printed)");
  aCommand.add_option("--baud", aOptions.baud, "Host-link baud of the pty (default 115200)")
      ->check(CLI::Range(300, 4000000));
}

sim::BodyNetworkResult RunServedBody(const sim::BodyNetworkConfig& aConfig, const sim::BodyRunOptions& aOptions,
                                     const SimServeOptions& aServe) {
  std::unique_ptr<sim::BodyNetwork> network;
  try {
    network = std::make_unique<sim::BodyNetwork>(aConfig, aOptions);
  } catch (const std::invalid_argument& error) {
    throw CommandError{2, error.what()};
  } catch (const std::exception& error) {
    throw CommandError{1, error.what()};
  }
  sim::PacedRunOptions paced;
  paced.realTime = aServe.realTime;
  paced.speed = aServe.speed;
  sim::PacedRun run(std::move(network), paced);
  auto inject = [&run](ByteView aBytes) { run.Inject(aBytes); };

  std::unique_ptr<sim::TcpHostLinkServer> server;
  std::unique_ptr<sim::PtyHostLink> pty;
  if (!aServe.serve.empty()) {
    std::string host;
    uint16_t port = 0;
    try {
      sim::ParseTcpServeUri(aServe.serve, host, port);
    } catch (const std::invalid_argument& error) {
      throw CommandError{2, std::string("--serve: ") + error.what()};
    }
    try {
      server = std::make_unique<sim::TcpHostLinkServer>(host, port, inject);
    } catch (const std::exception& error) {
      throw CommandError{1, error.what()};
    }
    std::printf("serving tcp://%s:%u\n", host.c_str(), static_cast<unsigned>(server->Port()));
  }
  if (aServe.pty) {
    try {
      pty = std::make_unique<sim::PtyHostLink>(aServe.baud, inject);
    } catch (const std::exception& error) {
      throw CommandError{1, error.what()};
    }
    std::printf("pty %s (%u baud)\n", pty->SlavePath().c_str(), aServe.baud);
  }
  std::fflush(stdout);

  std::string failure;
  std::mutex failureMutex;
  run.Start(
      [&](TimeUs, ByteView aBytes) {
        if (server) server->Broadcast(aBytes);
        if (pty) pty->Send(aBytes);
      },
      {},
      [&](const std::string& aWhat) {
        std::lock_guard<std::mutex> lock(failureMutex);
        failure = aWhat;
      });
  gInterrupted = 0;
  auto previousInt = std::signal(SIGINT, HandleSignal);
  auto previousTerm = std::signal(SIGTERM, HandleSignal);
  while (!run.Finished()) {
    if (gInterrupted) {
      run.Stop();
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  run.Wait();
  std::signal(SIGINT, previousInt);
  std::signal(SIGTERM, previousTerm);
  if (server) server->Close();
  if (pty) pty->Close();
  {
    std::lock_guard<std::mutex> lock(failureMutex);
    if (!failure.empty()) throw CommandError{1, failure};
  }
  return run.Result();
}

void RegisterSimStreamScheme(CLI::App&) { sim::RegisterSimTransport(host::TransportRegistry::Default()); }

}  // namespace bsn::tools
