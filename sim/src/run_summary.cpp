#include "bsn/sim/run_summary.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace bsn::sim {

std::string JsonString(const std::string& aText) {
  std::string out = "\"";
  for (const char c : aText) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof(escape), "\\u%04x", c);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string JsonNumber(double aValue) {
  if (!std::isfinite(aValue)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", aValue);
  return text;
}

std::string FormatSummaryText(const RunSummary& aSummary) {
  std::ostringstream out;
  char line[512];
  out << "scenario " << aSummary.scenario << ", seed " << aSummary.seed << "\n\n";
  out << "| node    | sent   | delivered % | lost   | latency p50 ms | p99 ms | RSSI dBm | LQI   | retries | NO_ACK | CAF  | queue full |\n";
  out << "|---------|--------|-------------|--------|----------------|--------|----------|-------|---------|--------|------|------------|\n";
  for (const NodeSummary& node : aSummary.nodes) {
    char rssi[16] = "-";
    char lqi[16] = "-";
    if (std::isfinite(node.rssiDbm)) std::snprintf(rssi, sizeof(rssi), "%.1f", node.rssiDbm);
    if (std::isfinite(node.lqi)) std::snprintf(lqi, sizeof(lqi), "%.1f", node.lqi);
    std::snprintf(line, sizeof(line), "| %-7s | %6llu | %11.2f | %6llu | %14.2f | %6.2f | %8s | %5s | %7llu | %6llu | %4llu | %10llu |\n",
                  node.label.c_str(), static_cast<unsigned long long>(node.sent), node.deliveredPercent,
                  static_cast<unsigned long long>(node.lost), node.latencyP50Ms, node.latencyP99Ms, rssi, lqi,
                  static_cast<unsigned long long>(node.retries), static_cast<unsigned long long>(node.noAck),
                  static_cast<unsigned long long>(node.channelAccessFailures),
                  static_cast<unsigned long long>(node.queueFull));
    out << line;
  }
  const NetworkSummary& n = aSummary.network;
  std::snprintf(line, sizeof(line),
                "\nnetwork: %llu frames sent, %llu delivered, delivery_ratio %.4f, latency mean %.2f ms p99 %.2f ms,\n"
                "channel utilisation %.2f %% (%llu frames on air), %.1f s simulated in %.3f s wall (%.0fx real time)\n",
                static_cast<unsigned long long>(n.framesSent), static_cast<unsigned long long>(n.framesDelivered),
                n.deliveryRatio, n.latencyMeanMs, n.latencyP99Ms, 100.0 * n.channelUtilisation,
                static_cast<unsigned long long>(n.airFrames), n.simSeconds, n.wallSeconds,
                n.wallSeconds > 0 ? n.simSeconds / n.wallSeconds : 0.0);
  out << line;
  if (!n.security.empty()) {
    out << "security " << n.security << ": " << n.securityRejected << " received frames rejected (" << n.micFailures
        << " MIC failures), "
        << n.counterRejected << " repeated frame counters (retransmissions after a lost ACK)\n";
  }
  return out.str();
}

std::string FormatSummaryJson(const RunSummary& aSummary) {
  std::ostringstream out;
  out << "{\"scenario\":" << JsonString(aSummary.scenario) << ",\"seed\":" << aSummary.seed << ",\"nodes\":[";
  for (size_t i = 0; i < aSummary.nodes.size(); ++i) {
    const NodeSummary& node = aSummary.nodes[i];
    out << (i ? "," : "") << "{\"label\":" << JsonString(node.label) << ",\"sent\":" << node.sent
        << ",\"delivered\":" << node.delivered << ",\"delivered_pct\":" << JsonNumber(node.deliveredPercent)
        << ",\"lost_samples\":" << node.lost << ",\"latency_p50_ms\":" << JsonNumber(node.latencyP50Ms)
        << ",\"latency_p99_ms\":" << JsonNumber(node.latencyP99Ms) << ",\"rssi_dbm\":" << JsonNumber(node.rssiDbm)
        << ",\"lqi\":" << JsonNumber(node.lqi) << ",\"retries\":" << node.retries << ",\"no_ack\":" << node.noAck
        << ",\"channel_access_failures\":" << node.channelAccessFailures << ",\"queue_full\":" << node.queueFull
        << ",\"orientation_rms_deg\":null}";
  }
  const NetworkSummary& n = aSummary.network;
  out << "],\"network\":{\"frames_sent\":" << n.framesSent << ",\"frames_delivered\":" << n.framesDelivered
      << ",\"delivery_ratio\":" << JsonNumber(n.deliveryRatio) << ",\"latency_mean_ms\":" << JsonNumber(n.latencyMeanMs)
      << ",\"latency_p99_ms\":" << JsonNumber(n.latencyP99Ms)
      << ",\"channel_utilisation\":" << JsonNumber(n.channelUtilisation) << ",\"air_frames\":" << n.airFrames
      << ",\"sim_seconds\":" << JsonNumber(n.simSeconds) << ",\"wall_seconds\":" << JsonNumber(n.wallSeconds)
      << ",\"trace_hash\":";
  if (n.hasTraceHash) {
    out << "\"" << std::hex << n.traceHash << std::dec << "\"";
  } else {
    out << "null";
  }
  if (!n.security.empty()) {
    out << ",\"security\":" << JsonString(n.security) << ",\"security_rejected\":" << n.securityRejected
        << ",\"mic_failures\":" << n.micFailures
        << ",\"counter_rejected\":" << n.counterRejected;
  }
  out << "}}";
  return out.str();
}

}  // namespace bsn::sim
