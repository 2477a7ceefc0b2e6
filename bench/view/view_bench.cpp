// The live view's benchmarks (view_bench.hpp).
#include "view_bench.hpp"

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <thread>
#include <vector>

#include "bsn/host/replay.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "bsn/view/view_server.hpp"

namespace bsn::bench {

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

// A page stand-in: reads every message until the server closes.
struct BenchClient {
  std::atomic<uint64_t> messages{0};
  std::atomic<uint64_t> frames{0};
  std::atomic<uint64_t> bytes{0};
  std::thread thread;

  void Start(uint16_t aPort, std::atomic<int>& aConnected) {
    thread = std::thread([this, aPort, &aConnected] {
      try {
        net::io_context io;
        websocket::stream<tcp::socket> ws(io);
        ws.next_layer().connect(tcp::endpoint(net::ip::make_address("127.0.0.1"), aPort));
        ws.handshake("127.0.0.1", "/ws");
        ++aConnected;
        for (;;) {
          beast::flat_buffer buffer;
          ws.read(buffer);
          ++messages;
          bytes += buffer.size();
          if (beast::buffers_to_string(buffer.data()).rfind("{\"type\":\"frame\"", 0) == 0) {
            ++frames;
          }
        }
      } catch (const std::exception&) {
        // closed by the server at the end
      }
    });
  }
};

struct ServerRun {
  unsigned clients = 0;
  bool server = false;
  double wallSeconds = 0.0;
  uint64_t samples = 0;
  uint64_t records = 0;
  double framesPerClientPerS = 0.0;
  double kbPerClientPerS = 0.0;
  uint64_t framesDropped = 0;
};

ServerRun RunOnce(const std::string& aRecording, bool aServer, unsigned aClients) {
  ServerRun run;
  run.server = aServer;
  run.clients = aClients;
  view::DisplayModel model;
  // speed=1e6: the recorded pace compressed a millionfold, i.e. as fast as
  // the decoder goes, through the same ReplayPlayer path as a live view.
  view::ViewSource source("file:" + aRecording + "?speed=1000000&paused=1", model);
  view::ViewServerSettings settings;
  settings.port = 0;
  std::unique_ptr<view::ViewServer> server;
  std::vector<std::unique_ptr<BenchClient>> clients;
  std::atomic<int> connected{0};
  if (aServer) {
    server = std::make_unique<view::ViewServer>(settings, source, model);
    server->Start();
    for (unsigned i = 0; i < aClients; ++i) {
      clients.push_back(std::make_unique<BenchClient>());
      clients.back()->Start(server->Port(), connected);
    }
    while (connected < static_cast<int>(aClients)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  source.Start();
  const auto started = std::chrono::steady_clock::now();
  source.SetPaused(false);
  while (!source.Ended()) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  run.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  run.samples = source.Counters().samples;
  run.records = source.Counters().records;
  if (server) {
    run.framesDropped = server->Counters().framesDropped;
    server->Stop();
  }
  source.Close();
  uint64_t frames = 0;
  uint64_t bytes = 0;
  for (auto& client : clients) {
    client->thread.join();
    frames += client->frames;
    bytes += client->bytes;
  }
  if (aClients > 0) {
    run.framesPerClientPerS = static_cast<double>(frames) / aClients / run.wallSeconds;
    run.kbPerClientPerS = static_cast<double>(bytes) / aClients / run.wallSeconds / 1024.0;
  }
  return run;
}

}  // namespace

int PrintViewServerBench(const ViewBenchOptions& aOptions, bool aJson, std::ostream& aOut) {
  host::SyntheticStreamSettings settings;
  settings.nodes = aOptions.nodes;
  settings.seconds = aOptions.seconds;
  settings.rateHz = aOptions.rateHz;
  settings.frameLossProbability = 0.01;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("bsn_view_bench_" + std::to_string(::getpid()) + ".bsnrec")).string();
  host::WriteRecording(host::GenerateSyntheticStream(settings), path);

  const auto replayStart = std::chrono::steady_clock::now();
  const host::ReplaySummary bare = host::ReplayRecording(path, nullptr);
  const double bareSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - replayStart).count();

  // Best of three per setup: the machine is shared, and the best run is
  // the one least disturbed by others.
  auto best = [&](bool aServer, unsigned aClients) {
    ServerRun fastest = RunOnce(path, aServer, aClients);
    for (int i = 0; i < 2; ++i) {
      const ServerRun run = RunOnce(path, aServer, aClients);
      if (run.wallSeconds < fastest.wallSeconds) {
        fastest = run;
      }
    }
    return fastest;
  };
  std::vector<ServerRun> runs;
  runs.push_back(best(false, 0));
  for (unsigned clients : {0u, 1u, 4u}) {
    runs.push_back(best(true, clients));
  }
  std::filesystem::remove(path);

  const double baseline = static_cast<double>(runs[0].samples) / runs[0].wallSeconds;
  if (aJson) {
    aOut << "{\"bench\":\"view-server\",\"nodes\":" << aOptions.nodes << ",\"samples\":" << bare.counters.samples
         << ",\"replay_only_samples_per_s\":" << static_cast<double>(bare.counters.samples) / bareSeconds
         << ",\"runs\":[";
    for (size_t i = 0; i < runs.size(); ++i) {
      const ServerRun& r = runs[i];
      aOut << (i ? "," : "") << "{\"server\":" << (r.server ? "true" : "false") << ",\"clients\":" << r.clients
           << ",\"samples_per_s\":" << static_cast<double>(r.samples) / r.wallSeconds
           << ",\"vs_decoder_only\":" << static_cast<double>(r.samples) / r.wallSeconds / baseline
           << ",\"samples\":" << r.samples << ",\"frames_per_client_per_s\":" << r.framesPerClientPerS
           << ",\"kb_per_client_per_s\":" << r.kbPerClientPerS << ",\"frames_dropped\":" << r.framesDropped << "}";
    }
    aOut << "]}\n";
  } else {
    aOut << "view-server: " << aOptions.nodes << " nodes x " << aOptions.seconds << " s at " << aOptions.rateHz
         << " Hz, 1 % frame loss (" << bare.counters.samples << " samples, " << bare.counters.records
         << " records), decoded as fast as possible (best of 3)\n";
    aOut << std::fixed << std::setprecision(0) << "  ReplayRecording (no view at all): "
         << static_cast<double>(bare.counters.samples) / bareSeconds << " samples/s\n\n";
    aOut << "  setup                   samples/s   vs decoder-only   frames/s/client   KiB/s/client   dropped\n";
    for (const ServerRun& r : runs) {
      char line[200];
      std::snprintf(line, sizeof(line), "  %-22s %10.0f   %15.3f   %15.1f   %12.1f   %7llu\n",
                    !r.server ? "decoder + model only" : (std::string("server, ") + std::to_string(r.clients) +
                                                          (r.clients == 1 ? " client" : " clients")).c_str(),
                    static_cast<double>(r.samples) / r.wallSeconds, static_cast<double>(r.samples) / r.wallSeconds / baseline,
                    r.framesPerClientPerS, r.kbPerClientPerS, static_cast<unsigned long long>(r.framesDropped));
      aOut << line;
    }
    aOut << "  (every run decodes all " << runs[0].samples
         << " samples; frames are 30 Hz snapshots of all nodes plus 50 Hz plot points)\n";
  }
  for (const ServerRun& r : runs) {
    if (r.samples != bare.counters.samples) {
      aOut << "view-server: a run decoded " << r.samples << " samples, expected " << bare.counters.samples << "\n";
      return 1;
    }
  }
  return 0;
}

int PrintViewPageBench(const std::string& aCli, bool aJson, std::ostream& aOut) {
  // 24 nodes at 100 Hz for 60 s, replayed at the recorded pace.
  host::SyntheticStreamSettings settings;
  settings.nodes = 24;
  settings.seconds = 60.0;
  settings.rateHz = 100;
  const std::string path =
      (std::filesystem::temp_directory_path() / ("bsn_view_page_" + std::to_string(::getpid()) + ".bsnrec")).string();
  host::WriteRecording(host::GenerateSyntheticStream(settings), path);
  const std::string command = "node " BSN_VIEW_BENCH_DIR "/page_fps.mjs --cli '" + aCli + "' --web " BSN_VIEW_WEB_DIR +
                              " --recording " + path + (aJson ? " --json" : "");
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) {
    aOut << "view-page: cannot run node\n";
    return 1;
  }
  char buffer[4096];
  while (std::fgets(buffer, sizeof(buffer), pipe) != nullptr) {
    aOut << buffer;
  }
  const int status = ::pclose(pipe);
  std::filesystem::remove(path);
  return status == 0 ? 0 : 1;
}

}  // namespace bsn::bench
