// A body run's summary as a terminal table and as JSON (keys documented in
// docs/sim-output.md; the network keys match the star run's).
#include <cstdio>
#include <sstream>

#include "bsn/sim/body_network.hpp"
#include "bsn/sim/run_summary.hpp"

namespace bsn::sim {

std::string FormatBodyNetworkText(const BodyNetworkResult& aResult) {
  std::ostringstream out;
  char line[320];
  std::snprintf(line, sizeof(line), "%-8s %6s %9s %6s %8s %8s %5s %4s %8s %9s %8s\n", "label", "joined", "delivered",
                "lost", "p50_ms", "p99_ms", "rssi", "lqi", "roll_deg", "pitch_deg", "yaw_deg");
  out << line;
  for (const BodyNodeResult& n : aResult.nodes) {
    const std::string rssi = n.hasLink ? std::to_string(n.rssiDbm) : "-";
    const std::string lqi = n.hasLink ? std::to_string(n.lqi) : "-";
    std::snprintf(line, sizeof(line), "%-8s %6s %8.2f%% %6llu %8.1f %8.1f %5s %4s %8.2f %9.2f %8.2f\n",
                  n.label.c_str(), n.joined ? "yes" : "no", n.deliveredPercent,
                  static_cast<unsigned long long>(n.samplesLost), n.latencyP50Ms, n.latencyP99Ms, rssi.c_str(),
                  lqi.c_str(), n.rmsRollDeg, n.rmsPitchDeg, n.rmsYawDeg);
    out << line;
  }
  std::snprintf(line, sizeof(line),
                "network: samples %llu/%llu delivery_ratio %.4f, frames %llu sent %llu delivered, latency mean %.1f ms "
                "p99 %.1f ms, channel utilisation %.2f %%\n"
                "knee_rms_left %.2f deg knee_rms_right %.2f deg, sim_seconds %.1f wall_seconds %.2f\n",
                static_cast<unsigned long long>(aResult.samplesReceived),
                static_cast<unsigned long long>(aResult.samplesExpected), aResult.deliveryRatio,
                static_cast<unsigned long long>(aResult.framesSent),
                static_cast<unsigned long long>(aResult.framesDelivered), aResult.latencyMeanMs, aResult.latencyP99Ms,
                100.0 * aResult.channelUtilisation, aResult.kneeRmsErrorLeftDeg, aResult.kneeRmsErrorRightDeg,
                aResult.simSeconds, aResult.wallSeconds);
  out << line;
  if (!aResult.formed) {
    out << "network: the coordinator formed no network (every channel of its mask above the ED limit?)\n";
  } else {
    out << "network: formed on channel " << static_cast<int>(aResult.channel) << "\n";
  }
  std::string clocks;
  for (const BodyNodeResult& n : aResult.nodes) {
    if (n.crystalPpm == 0.0) continue;
    if (aResult.macMode == "bsn") {
      std::snprintf(line, sizeof(line), "%s%s %+.1f ppm (stamps off by p99 %.0f us, max %.0f us)",
                    clocks.empty() ? "" : ", ", n.label.c_str(), n.crystalPpm, n.clockErrorP99Us, n.clockErrorMaxUs);
    } else {
      std::snprintf(line, sizeof(line), "%s%s %+.1f ppm (stamps off by up to %.2f ms)", clocks.empty() ? "" : ", ",
                    n.label.c_str(), n.crystalPpm, n.maxClockErrorMs);
    }
    clocks += line;
  }
  if (!clocks.empty()) out << "crystals: " << clocks << "\n";
  if (aResult.macMode == "bsn") {
    // Which node streams in which BSN slot, and why one does not.
    std::string streams;
    for (const BodyNodeResult& n : aResult.nodes) {
      const std::string state = n.bsnStream >= 0 ? "stream " + std::to_string(n.bsnStream) : n.stream;
      streams += (streams.empty() ? "" : ", ") + n.label + " " + state;
    }
    out << "bsn schedule: " << streams << "\n";
    std::snprintf(line, sizeof(line), "bsn slot frames: %llu (%s), %llu refused by security, %llu replays\n",
                  static_cast<unsigned long long>(aResult.bsnSlotFrames),
                  aResult.bsnSecured ? "CCM* ENC-MIC-32" : "unsecured",
                  static_cast<unsigned long long>(aResult.bsnSecurityFailures),
                  static_cast<unsigned long long>(aResult.bsnReplayed));
    out << line;
  }
  return out.str();
}

std::string FormatBodyNetworkJson(const BodyNetworkResult& aResult) {
  std::ostringstream out;
  out << "{\"nodes\":[";
  for (size_t i = 0; i < aResult.nodes.size(); ++i) {
    const BodyNodeResult& n = aResult.nodes[i];
    out << (i ? "," : "") << "{\"label\":" << JsonString(n.label) << ",\"short_addr\":" << n.shortAddress
        << ",\"joined\":" << (n.joined ? "true" : "false") << ",\"sent\":" << n.samplesExpected
        << ",\"delivered\":" << n.samplesReceived << ",\"delivered_pct\":" << JsonNumber(n.deliveredPercent)
        << ",\"lost_samples\":" << n.samplesLost << ",\"frames_sent\":" << n.framesSent
        << ",\"retries\":" << n.macRetries << ",\"reboots\":" << n.reboots
        << ",\"latency_p50_ms\":" << JsonNumber(n.latencyP50Ms) << ",\"latency_p99_ms\":" << JsonNumber(n.latencyP99Ms)
        << ",\"rssi_dbm\":" << (n.hasLink ? std::to_string(n.rssiDbm) : "null")
        << ",\"lqi\":" << (n.hasLink ? std::to_string(n.lqi) : "null")
        << ",\"rms_roll_deg\":" << JsonNumber(n.rmsRollDeg) << ",\"rms_pitch_deg\":" << JsonNumber(n.rmsPitchDeg)
        << ",\"rms_yaw_deg\":" << JsonNumber(n.rmsYawDeg) << ",\"crystal_ppm\":" << JsonNumber(n.crystalPpm)
        << ",\"clock_error_ms\":" << JsonNumber(n.maxClockErrorMs);
    if (aResult.macMode == "bsn") {
      out << ",\"clock_error_p50_us\":" << JsonNumber(n.clockErrorP50Us)
          << ",\"clock_error_p99_us\":" << JsonNumber(n.clockErrorP99Us)
          << ",\"clock_error_max_us\":" << JsonNumber(n.clockErrorMaxUs);
      out << ",\"stream\":" << JsonString(n.stream) << ",\"bsn_stream\":" << n.bsnStream
          << ",\"slot_frames\":" << n.slotFrames << ",\"slot_retransmissions\":" << n.slotRetransmissions;
    }
    out << "}";
  }
  out << "],\"network\":{\"mac_mode\":" << JsonString(aResult.macMode) << ",\"frames_sent\":" << aResult.framesSent << ",\"frames_delivered\":" << aResult.framesDelivered
      << ",\"samples_expected\":" << aResult.samplesExpected << ",\"samples_delivered\":" << aResult.samplesReceived
      << ",\"delivery_ratio\":" << JsonNumber(aResult.deliveryRatio)
      << ",\"latency_mean_ms\":" << JsonNumber(aResult.latencyMeanMs)
      << ",\"latency_p99_ms\":" << JsonNumber(aResult.latencyP99Ms)
      << ",\"channel_utilisation\":" << JsonNumber(aResult.channelUtilisation) << ",\"air_frames\":" << aResult.airFrames
      << ",\"knee_rms_error_left_deg\":" << JsonNumber(aResult.kneeRmsErrorLeftDeg)
      << ",\"knee_rms_error_right_deg\":" << JsonNumber(aResult.kneeRmsErrorRightDeg)
      << ",\"formed\":" << (aResult.formed ? "true" : "false")
      << ",\"channel\":" << (aResult.formed ? std::to_string(aResult.channel) : "null")
      << ",\"sim_seconds\":" << JsonNumber(aResult.simSeconds) << ",\"wall_seconds\":" << JsonNumber(aResult.wallSeconds)
      << "}}";
  return out.str();
}

}  // namespace bsn::sim
