// What a `bsn sim` run reports: one row per node and one for the network.
// Keys of the JSON form are documented in docs/scenarios.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bsn::sim {

struct NodeSummary {
  std::string label;
  uint64_t sent = 0;       // samples (MSDUs) generated
  uint64_t delivered = 0;  // distinct samples received by the coordinator
  uint64_t lost = 0;       // sent - delivered
  double deliveredPercent = 0.0;
  double latencyP50Ms = 0.0;  // generation to first reception at the coordinator
  double latencyP99Ms = 0.0;
  double rssiDbm = 0.0;  // mean over the frames the coordinator received (NaN if none)
  double lqi = 0.0;
  uint64_t retries = 0;
  uint64_t noAck = 0;
  uint64_t channelAccessFailures = 0;
  uint64_t queueFull = 0;
};

struct NetworkSummary {
  uint64_t framesSent = 0;       // samples offered by every node
  uint64_t framesDelivered = 0;  // distinct samples at the coordinator
  double deliveryRatio = 0.0;
  double latencyMeanMs = 0.0;
  double latencyP99Ms = 0.0;
  double channelUtilisation = 0.0;  // sum of frame airtimes (ACKs included) / sim time
  uint64_t airFrames = 0;           // frames put on the air (retries, ACKs)
  double simSeconds = 0.0;
  double wallSeconds = 0.0;
  bool hasTraceHash = false;  // RunOptions::traceHash was set
  uint64_t traceHash = 0;     // TraceHasher over the whole run (same seed, same hash)
  // MAC security of the run's frames (plain-MAC runs; empty: not reported)
  // and the coordinator's rejections of received frames.
  std::string security;
  uint64_t securityRejected = 0;  // refused, counter errors aside
  uint64_t micFailures = 0;       // among them
  // COUNTER_ERROR: a retransmission of a frame already accepted (its ACK
  // was lost; same frame counter) or a replay.
  uint64_t counterRejected = 0;
};

struct RunSummary {
  std::string scenario;
  uint64_t seed = 0;
  std::vector<NodeSummary> nodes;
  NetworkSummary network;
};

// JSON helpers shared by the run summaries: a quoted, escaped string; a
// number with 6 significant digits, or null when not finite.
std::string JsonString(const std::string& aText);
std::string JsonNumber(double aValue);

// The summary as a table for a terminal.
std::string FormatSummaryText(const RunSummary& aSummary);
// The summary as one JSON object {"scenario", "seed", "nodes": [...], "network": {...}}.
std::string FormatSummaryJson(const RunSummary& aSummary);

}  // namespace bsn::sim
