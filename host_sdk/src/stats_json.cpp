// JSON of the statistics (stats_json.hpp). Hand-written: a few flat objects
// do not justify a JSON library dependency.
#include "bsn/host/stats_json.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace bsn::host {

namespace {
std::string Number(double aValue) {
  if (!std::isfinite(aValue)) {
    return "null";
  }
  char text[64];
  std::snprintf(text, sizeof(text), "%.6g", aValue);
  return text;
}

std::string Quote(const std::string& aText) {
  std::string out = "\"";
  for (char c : aText) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}
}  // namespace

std::string FormatShortAddress(uint16_t aAddress) {
  char text[8];
  std::snprintf(text, sizeof(text), "0x%04x", aAddress);
  return text;
}

std::string FormatIeeeAddress(uint64_t aAddress) {
  char text[24];
  std::snprintf(text, sizeof(text), "0x%016" PRIx64, aAddress);
  return text;
}

const char* CalibrationPhaseName(int aPhase) {
  switch (aPhase) {
    case 0:
      return "collecting";
    case 1:
      return "fitting";
    case 2:
      return "valid";
    case 3:
      return "rejected";
    default:
      return "-";
  }
}

std::string NodeSummaryToJson(const NodeSummary& aNode) {
  const NodeStats& s = aNode.Primary();
  std::ostringstream out;
  out << "{\"label\":" << Quote(aNode.label) << ",\"short_addr\":" << Quote(FormatShortAddress(aNode.shortAddress))
      << ",\"ieee_addr\":" << Quote(FormatIeeeAddress(aNode.ieeeAddress))
      << ",\"samples_received\":" << s.loss.samplesReceived << ",\"samples_lost\":" << s.loss.samplesLost
      << ",\"duplicates\":" << s.loss.duplicates << ",\"out_of_order\":" << s.loss.outOfOrder
      << ",\"late\":" << s.loss.late << ",\"sequence_restarts\":" << s.sequenceRestarts << ",\"loss_pct\":" << Number(s.loss.LossPercent())
      << ",\"loss_pct_1s\":" << Number(s.lossPct1s) << ",\"loss_pct_10s\":" << Number(s.lossPct10s)
      << ",\"frames_received\":" << s.framesReceived << ",\"burst_histogram\":{";
  bool first = true;
  for (const auto& [length, count] : s.burstHistogram) {
    out << (first ? "" : ",") << "\"" << length << "\":" << count;
    first = false;
  }
  out << "},\"rssi_dbm_mean\":" << Number(s.rssiDbm.count ? s.rssiDbm.Mean() : NAN)
      << ",\"rssi_dbm_min\":" << Number(s.rssiDbm.count ? s.rssiDbm.min : NAN)
      << ",\"lqi_mean\":" << Number(s.lqi.count ? s.lqi.Mean() : NAN)
      << ",\"lqi_min\":" << Number(s.lqi.count ? s.lqi.min : NAN) << ",\"jitter_us\":" << Number(s.jitterUs)
      << ",\"latency_us_mean\":" << Number(s.latencyUs.count ? s.latencyUs.Mean() : NAN)
      << ",\"latency_us_max\":" << Number(s.latencyUs.count ? s.latencyUs.max : NAN)
      << ",\"rate_hz\":" << Number(aNode.RateHz())
      << ",\"mac_retries\":" << (s.haveNodeStatus ? std::to_string(s.macRetries) : "null")
      << ",\"battery_mv\":" << (aNode.hasStatus ? std::to_string(aNode.batteryMv) : "null")
      << ",\"calibration_phase\":" << Quote(CalibrationPhaseName(aNode.calibrationPhase))
      << ",\"stream\":" << Quote(&s == &aNode.orientation ? "orientation" : "raw")
      << ",\"raw_samples_received\":" << aNode.raw.loss.samplesReceived
      << ",\"raw_samples_lost\":" << aNode.raw.loss.samplesLost << "}";
  return out.str();
}

std::string ReplaySummaryToJson(const ReplaySummary& aSummary) {
  std::ostringstream out;
  const DecoderCounters& c = aSummary.counters;
  out << "{\"records\":" << c.records << ",\"bytes\":" << aSummary.bytes
      << ",\"wall_seconds\":" << Number(aSummary.wallSeconds) << ",\"chunks\":" << aSummary.chunks
      << ",\"torn_bytes\":" << aSummary.tornBytes << ",\"damaged_frames\":" << c.damagedFrames
      << ",\"malformed_records\":" << c.malformedRecords << ",\"malformed_payloads\":" << c.malformedPayloads
      << ",\"unknown_record_types\":" << c.unknownRecordTypes << ",\"unknown_clusters\":" << c.unknownClusters
      << ",\"samples\":" << c.samples << ",\"lost_slots\":" << c.lostSlots << ",\"nodes\":[";
  for (size_t i = 0; i < aSummary.nodes.size(); ++i) {
    out << (i ? "," : "") << NodeSummaryToJson(aSummary.nodes[i]);
  }
  out << "]}";
  return out.str();
}

}  // namespace bsn::host
