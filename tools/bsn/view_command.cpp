// bsn view URI [--listen HOST:PORT] [--web-root DIR] [--record F] [--seconds N]:
// the live view in the browser (issue 11, docs/view.md). Opens the stream,
// serves the page and the WebSocket until Ctrl-C (or --seconds).
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "bsn/commands.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/host/transport.hpp"
#include "bsn/host/uri.hpp"
#include "bsn/view/view_server.hpp"

namespace bsn::tools {

namespace {

std::atomic<bool> gViewStop{false};  // set by SIGINT/SIGTERM; a signal handler needs a global

void OnViewSignal(int) { gViewStop = true; }

struct ViewArgs {
  std::string uri;
  std::string listen = "127.0.0.1:8080";
  std::string webRoot;
  std::string record;
  double seconds = 0.0;
  double frameHz = 30.0;
  size_t queueFrames = 4;
  bool exitAtEnd = false;
};

void SplitListen(const std::string& aListen, std::string& aHost, uint16_t& aPort) {
  const size_t colon = aListen.rfind(':');
  const std::string portText = colon == std::string::npos ? "" : aListen.substr(colon + 1);
  char* end = nullptr;
  const unsigned long port = std::strtoul(portText.c_str(), &end, 10);
  if (colon == std::string::npos || colon == 0 || portText.empty() || *end != '\0' || port > 65535) {
    throw CommandError{2, "view: --listen expects HOST:PORT (e.g. 127.0.0.1:8080, port 0 = any free), got '" +
                              aListen + "'"};
  }
  aHost = aListen.substr(0, colon);
  aPort = static_cast<uint16_t>(port);
}

std::string ExecutablePath() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string() : self.string();
}

void RunView(const ViewArgs& aArgs) {
  view::ViewServerSettings settings;
  SplitListen(aArgs.listen, settings.address, settings.port);
  if (!(aArgs.frameHz >= 1.0 && aArgs.frameHz <= 120.0)) {
    throw CommandError{2, "view: --frame-hz expects 1..120"};
  }
  settings.frameHz = aArgs.frameHz;
  settings.clientQueueFrames = aArgs.queueFrames;
  settings.webRoot = view::FindWebRoot(aArgs.webRoot, ExecutablePath());
  if (!aArgs.webRoot.empty() && settings.webRoot.empty()) {
    throw CommandError{2, "view: --web-root '" + aArgs.webRoot + "' holds no index.html (build it: tools/build-web.sh)"};
  }
  view::DisplayModel model;
  std::unique_ptr<view::ViewSource> source;
  try {
    source = std::make_unique<view::ViewSource>(aArgs.uri, model);
    if (!aArgs.record.empty()) {
      source->StartRecording(aArgs.record);
    }
  } catch (const host::UriError& e) {
    throw CommandError{2, e.what()};
  } catch (const std::exception& e) {
    throw CommandError{1, e.what()};
  }
  view::ViewServer server(settings, *source, model);
  try {
    server.Start();
  } catch (const std::exception& e) {
    throw CommandError{1, e.what()};
  }
  source->Start();
  std::cout << "bsn view: " << source->Describe() << "\n"
            << "bsn view: listening on http://" << settings.address << ":" << server.Port() << "/\n";
  if (settings.webRoot.empty()) {
    std::cout << "bsn view: no built page found (run tools/build-web.sh or pass --web-root); serving the API only\n";
  } else {
    std::cout << "bsn view: page from " << settings.webRoot << "\n";
  }
  std::cout.flush();
  gViewStop = false;
  std::signal(SIGINT, OnViewSignal);
  std::signal(SIGTERM, OnViewSignal);
  const auto started = std::chrono::steady_clock::now();
  while (!gViewStop) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (aArgs.seconds > 0.0 && elapsed >= aArgs.seconds) {
      break;
    }
    if (aArgs.exitAtEnd && source->Ended()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last stats reach the pages
      break;
    }
  }
  server.Stop();
  const view::RecordingStatus recording = source->StopRecording();
  source->Close();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  const view::ServerCounters counters = server.Counters();
  std::cout << "bsn view: " << source->Counters().samples << " samples decoded, " << counters.framesSent
            << " display frames sent, " << counters.framesDropped << " dropped for slow pages";
  if (!recording.path.empty()) {
    std::cout << "; recorded " << recording.records << " records to " << recording.path;
  }
  std::cout << "\n";
}

}  // namespace

void RegisterViewCommand(CLI::App& aApp) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* command = aApp.add_subcommand(
      "view", "Live view in the browser: 3D segments, joint angles, per-node link health (docs/view.md)");
  command->add_option("uri", args->uri, "Stream URI: serial:DEV, tcp://HOST:PORT, file:REC.bsnrec[?speed=F], sim:...")
      ->required();
  command->add_option("--listen", args->listen, "HOST:PORT to serve on (port 0: any free port)")
      ->capture_default_str();
  command->add_option("--web-root", args->webRoot,
                      "Directory of the built page (default: web/dist found beside the executable or the source tree)");
  command->add_option("--record", args->record, "Record every received byte to this .bsnrec from the start");
  command->add_option("--seconds", args->seconds, "Stop after this many seconds (default: until Ctrl-C)");
  command->add_flag("--exit-at-end", args->exitAtEnd, "Stop when the stream ends (a live link closes, a replay ends)");
  command->add_option("--frame-hz", args->frameHz, "Display frames per second to each page (1..120)")
      ->capture_default_str();
  command->add_option("--queue-frames", args->queueFrames,
                      "Display frames queued per page before the oldest is dropped")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  command->callback([args] { RunView(*args); });
}

}  // namespace bsn::tools
