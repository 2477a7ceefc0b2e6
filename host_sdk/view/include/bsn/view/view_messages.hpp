// The JSON documents of the view that are not display frames: the 4 Hz
// "stats" message (the per-node table), the /api/stats document (the host
// SDK's own node statistics, keys as `bsn replay --json`), and the handling
// of one command message from a page. docs/view.md lists every key.
#pragma once

#include <string>

#include "bsn/view/display_model.hpp"
#include "bsn/view/view_source.hpp"

namespace bsn::view {

struct ServerCounters {
  uint64_t clients = 0;
  uint64_t framesSent = 0;     // display frames handed to clients' sockets
  uint64_t framesDropped = 0;  // display frames a slow client's queue dropped
};

std::string BuildStatsMessage(const ViewSource& aSource, const DisplayModel& aModel,
                              const ServerCounters& aServer);
std::string BuildApiStats(const ViewSource& aSource);

// Parses and carries out one page command; returns the {"type":"reply",...}
// message for the sender (ok, or the error that says what was expected).
// A notice for every page (recording started/stopped) goes to aModel.
std::string HandleClientMessage(const std::string& aText, ViewSource& aSource, DisplayModel& aModel);

}  // namespace bsn::view
