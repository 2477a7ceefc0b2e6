// The HTTP + WebSocket server of `bsn view` (Boost.Beast, one io_context on
// one thread of its own, so every session handler runs on that thread and
// needs no strand). It serves the built page from a directory, /api/stats
// and /api/status, and /ws: display frames at frameHz, the stats message at
// statsHz, notices as they come, and it carries out the page's commands.
//
// Backpressure: each WebSocket client has a bounded queue with one write in
// flight. Display frames and stats messages are replaceable: when a client
// already holds clientQueueFrames of them unsent, the oldest one is dropped
// (the next frame has the newest orientation of every node anyway; only the
// plot points of the dropped frame are missing for that client, and the
// drop is counted). Notices and replies are never dropped. Nothing here
// waits for the decoder's thread beyond the short locks of DisplayModel and
// ViewSource queries, and the decoder never waits for a client.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "bsn/view/display_model.hpp"
#include "bsn/view/view_messages.hpp"
#include "bsn/view/view_source.hpp"

namespace bsn::view {

struct ViewServerSettings {
  std::string address = "127.0.0.1";
  uint16_t port = 8080;  // 0: any free port (see Port())
  std::string webRoot;   // directory with index.html; empty: only the API
  double frameHz = 30.0;
  double statsHz = 4.0;
  size_t clientQueueFrames = 4;
  // SO_SNDBUF of each connection (0: the system's autotuned default). A
  // small buffer makes a stalled page show up as queue drops at once rather
  // than after megabytes of kernel buffering.
  int socketSendBufferBytes = 0;
};

class ViewServer {
 public:
  ViewServer(const ViewServerSettings& aSettings, ViewSource& aSource, DisplayModel& aModel);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  // Binds and starts the server thread. Throws std::runtime_error naming the
  // address when it cannot listen (in use, bad address).
  void Start();
  void Stop();  // idempotent; closes every session and joins the thread

  uint16_t Port() const;
  ServerCounters Counters() const;

 private:
  class Impl;
  std::unique_ptr<Impl> mImpl;
};

// A directory with the built page: aExplicit if given (must hold
// index.html), else the first of: <exe dir>/../web/dist,
// <exe dir>/../../web/dist, <exe dir>/../share/bsn/web, and the web/dist of
// the source tree this was built from. Empty when none holds index.html.
std::string FindWebRoot(const std::string& aExplicit, const std::string& aExecutablePath);

}  // namespace bsn::view
