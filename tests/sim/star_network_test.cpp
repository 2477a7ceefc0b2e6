// The star scenario end to end: delivery, latency and airtime agree with
// what the load implies; the same seed repeats the run bit for bit; faults
// cost what they should.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bsn/sim/scenario.hpp"
#include "bsn/sim/star_network.hpp"

namespace bsn::sim {
namespace {

std::string ReadFile(const std::string& aPath) {
  std::ifstream file(aPath, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

TEST(StarNetworkTest, LightLoadAtFiveMetresDeliversEverything) {
  const RunSummary summary = RunStar(LoadScenario("star", {"duration=5"}));
  ASSERT_EQ(summary.nodes.size(), 8u);
  // 8 nodes x 10 /s x 5 s, start offsets < one period.
  EXPECT_EQ(summary.network.framesSent, 400u);
  EXPECT_GE(summary.network.deliveryRatio, 0.995);
  // SNR at 5 m is 60.3 - 21.0 = 39.3 dB: no bit errors, so a loss can only
  // be a collision; p50 latency is CSMA backoff + airtime, a few ms.
  EXPECT_GT(summary.network.latencyMeanMs, 1.0);
  EXPECT_LT(summary.network.latencyMeanMs, 10.0);
  // RSSI = 0 dBm - (46.68 + 30 log10 5) = -67.6 dBm.
  for (const NodeSummary& node : summary.nodes) EXPECT_NEAR(node.rssiDbm, -67.6, 1.0) << node.label;
  // Airtime: 80 frames/s x (41 + 6) octets x 32 us + 80 ACKs x (5 + 6) x 32 us = 14.8 %
  // (a 31-octet PSDU in clear, + 10 octets of ENC-MIC-32) when every frame
  // goes once; retransmissions after a collision add their airtime (seeds
  // differ: 800-890 frames on air in 5 s), so scale by the frames on air.
  EXPECT_GE(summary.network.airFrames, 800u);
  EXPECT_GE(summary.network.channelUtilisation, 0.1485 - 0.002);
  EXPECT_NEAR(summary.network.channelUtilisation, 0.1485 * static_cast<double>(summary.network.airFrames) / 800.0,
              0.01);
}

TEST(StarNetworkTest, HeavyLoadLosesFramesToContention) {
  const RunSummary light = RunStar(LoadScenario("star", {"duration=3", "nodes=24", "rate=10"}));
  const RunSummary heavy = RunStar(LoadScenario("star", {"duration=3", "nodes=24", "rate=100", "payload=100"}));
  // 24 x 10 /s x 1.5 ms fills a third of the channel: a few CSMA collisions.
  // Offered airtime at 24 x 100 /s x (117 + 11) octets x 32 us exceeds it ~10 times.
  EXPECT_GT(light.network.deliveryRatio, 0.95);
  EXPECT_LT(heavy.network.deliveryRatio, 0.6);
  EXPECT_GT(heavy.network.latencyP99Ms, light.network.latencyP99Ms);
}

// After the duration the MAC queues of a saturated network still hold
// frames: the drain lets them finish and count; with none they are lost.
TEST(StarNetworkTest, DrainLetsQueuedFramesFinish) {
  const std::vector<std::string> saturated = {"duration=1", "nodes=8", "rate=100", "security=none"};
  std::vector<std::string> none = saturated;
  none.push_back("drain=0");
  const RunSummary cut = RunStar(LoadScenario("star", none));
  const RunSummary drained = RunStar(LoadScenario("star", saturated));  // default 0.5 s
  EXPECT_EQ(cut.network.framesSent, drained.network.framesSent);
  EXPECT_GT(drained.network.framesDelivered, cut.network.framesDelivered + 8);
  try {
    LoadScenario("star", {"drain=11"});
    ADD_FAILURE() << "drain=11 accepted";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("drain"), std::string::npos) << error.what();
  }
}

TEST(StarNetworkTest, SameSeedSameRunDifferentSeedDifferentRun) {
  const std::string pathA = testing::TempDir() + "star_a.pcap";
  const std::string pathB = testing::TempDir() + "star_b.pcap";
  RunOptions options;
  options.pcapPath = pathA;
  options.traceHash = true;
  const RunSummary a = RunStar(LoadScenario("star", {"duration=2", "seed=7"}), options);
  options.pcapPath = pathB;
  const RunSummary b = RunStar(LoadScenario("star", {"duration=2", "seed=7"}), options);
  RunOptions hashOnly;
  hashOnly.traceHash = true;
  const RunSummary c = RunStar(LoadScenario("star", {"duration=2", "seed=8"}), hashOnly);
  ASSERT_TRUE(a.network.hasTraceHash);
  EXPECT_EQ(a.network.traceHash, b.network.traceHash);
  EXPECT_NE(a.network.traceHash, c.network.traceHash);
  const std::string bytesA = ReadFile(pathA);
  EXPECT_GT(bytesA.size(), 24u + 100u * 16u);
  EXPECT_EQ(bytesA, ReadFile(pathB));
  std::remove(pathA.c_str());
  std::remove(pathB.c_str());
}

TEST(StarNetworkTest, BlackoutCostsItsShareOfOneNode) {
  const Scenario scenario = ParseScenario(std::string(FindPreset("star")) +
                                              "\n[[fault]]\nkind = \"blackout\"\nat = 2.0\nduration = 2.0\nnode = 3\n",
                                          "blackout", {"duration=10"});
  const RunSummary summary = RunStar(scenario);
  // Node 3 loses 2 s of 10 (20 samples); the others lose nothing.
  EXPECT_NEAR(summary.nodes[2].deliveredPercent, 80.0, 1.5);
  EXPECT_GT(summary.nodes[2].noAck, 15u);
  for (size_t i = 0; i < summary.nodes.size(); ++i) {
    if (i != 2) {
      EXPECT_GE(summary.nodes[i].deliveredPercent, 99.0) << i;
    }
  }
}

TEST(StarNetworkTest, NodeRebootAndCoordinatorRestartLoseTheirWindow) {
  const Scenario scenario = ParseScenario(
      std::string(FindPreset("star")) +
          "\n[[fault]]\nkind = \"node_reboot\"\nat = 1.0\nduration = 1.0\nnode = 1\n"
          "[[fault]]\nkind = \"coordinator_restart\"\nat = 5.0\nduration = 0.5\n",
      "faults", {"duration=10"});
  const RunSummary summary = RunStar(scenario);
  // Node 1: 1 s rebooting + 0.5 s coordinator off = 15 % lost; others 5 %.
  EXPECT_NEAR(summary.nodes[0].deliveredPercent, 85.0, 2.0);
  for (size_t i = 1; i < summary.nodes.size(); ++i) EXPECT_NEAR(summary.nodes[i].deliveredPercent, 95.0, 2.0) << i;
}

TEST(StarNetworkTest, WifiInterfererOnTheChannelCausesLoss) {
  const RunSummary clean = RunStar(LoadScenario("star", {"duration=3", "distance=60", "coordinator.channel=17"}));
  const Scenario noisy = ParseScenario(std::string(FindPreset("star")) +
                                           "\n[[interference]]\nkind = \"wifi\"\nposition = [3.0, 0.0, 0.0]\n"
                                           "centre_mhz = 2437.0\npower_dbm = 15.0\nduty_cycle = 0.5\n",
                                       "wifi", {"duration=3", "distance=60", "coordinator.channel=17"});
  const RunSummary interfered = RunStar(noisy);
  EXPECT_GT(clean.network.deliveryRatio, 0.99);
  EXPECT_LT(interfered.network.deliveryRatio, clean.network.deliveryRatio - 0.05);
}

// The data frames of a LINKTYPE 195 capture (PSDU with FCS per record).
std::vector<std::string> DataFrames(const std::string& aPcap) {
  std::vector<std::string> frames;
  for (size_t at = 24; at + 16 <= aPcap.size();) {
    const auto* header = reinterpret_cast<const uint8_t*>(aPcap.data() + at);
    const size_t length = header[8] | (header[9] << 8) | (header[10] << 16) | (static_cast<size_t>(header[11]) << 24);
    const std::string psdu = aPcap.substr(at + 16, length);
    at += 16 + length;
    if (psdu.size() > 5 && (psdu[0] & 0x07) == 1) frames.push_back(psdu);  // frame type data
  }
  return frames;
}

TEST(StarNetworkTest, SecuredByDefaultNothingInClearOnTheAir) {
  const std::string path = testing::TempDir() + "star_secured.pcap";
  RunOptions options;
  options.pcapPath = path;
  const RunSummary summary = RunStar(LoadScenario("star", {"duration=1", "nodes=3"}), options);
  EXPECT_EQ(summary.network.security, "enc-mic-32");
  EXPECT_GE(summary.network.deliveryRatio, 0.99);
  EXPECT_EQ(summary.network.securityRejected, 0u);
  EXPECT_EQ(summary.network.micFailures, 0u);
  const std::vector<std::string> frames = DataFrames(ReadFile(path));
  std::remove(path.c_str());
  ASSERT_GE(frames.size(), 30u);
  size_t zeros = 0;
  for (const std::string& psdu : frames) {
    // FC bit 3 security enabled, frame version 1 (2006) in bits 12-13
    // (802.15.4-2006 7.2.1.1); MHR 9 octets, then the auxiliary header:
    // security control 0x0d (level 5 ENC-MIC-32, key id mode 1, 7.6.2.2),
    // frame counter (4), key index 1; 20-octet payload + MIC 4 + FCS 2.
    ASSERT_EQ(psdu.size(), 9u + 6u + 20u + 4u + 2u);
    EXPECT_EQ(psdu[0] & 0x08, 0x08);
    EXPECT_EQ((psdu[1] >> 4) & 0x03, 1);
    EXPECT_EQ(static_cast<uint8_t>(psdu[9]), 0x0d);
    EXPECT_EQ(static_cast<uint8_t>(psdu[14]), 1);
    // The plaintext is a 4-octet counter and 16 zero octets; encrypted,
    // about 1 octet in 256 is zero.
    zeros += static_cast<size_t>(std::count(psdu.begin() + 15, psdu.begin() + 35, '\0'));
  }
  EXPECT_LT(zeros, frames.size()) << "plaintext zeros on the air";
}

TEST(StarNetworkTest, SecurityNoneSendsInClear) {
  const std::string path = testing::TempDir() + "star_clear.pcap";
  RunOptions options;
  options.pcapPath = path;
  const RunSummary summary = RunStar(LoadScenario("star", {"duration=1", "nodes=3", "security=none"}), options);
  EXPECT_EQ(summary.network.security, "none");
  EXPECT_GE(summary.network.deliveryRatio, 0.99);
  const std::vector<std::string> frames = DataFrames(ReadFile(path));
  std::remove(path.c_str());
  ASSERT_GE(frames.size(), 30u);
  for (const std::string& psdu : frames) {
    ASSERT_EQ(psdu.size(), 9u + 20u + 2u);
    EXPECT_EQ(psdu[0] & 0x08, 0);
    EXPECT_EQ(psdu.substr(13, 16), std::string(16, '\0'));  // counter, then the zero fill
  }
}

TEST(StarNetworkTest, PayloadAndNodesAreCheckedAgainstTheSecuredLimits) {
  const auto errorOf = [](const std::vector<std::string>& aOverrides) {
    try {
      LoadScenario("star", aOverrides);
    } catch (const ScenarioError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  const std::string payload = errorOf({"payload=107"});
  EXPECT_NE(payload.find("--set payload=107"), std::string::npos) << payload;
  EXPECT_NE(payload.find("at most 106"), std::string::npos) << payload;
  EXPECT_EQ(errorOf({"payload=106"}), "");
  EXPECT_EQ(errorOf({"payload=116", "security=none"}), "");
  EXPECT_NE(errorOf({"payload=103", "security=enc-mic-64"}).find("at most 102"), std::string::npos);
  EXPECT_NE(errorOf({"nodes=33"}).find("device table"), std::string::npos);
  EXPECT_EQ(errorOf({"nodes=33", "security=none"}), "");
  const std::string level = errorOf({"security=enc"});
  EXPECT_NE(level.find("enc-mic-32"), std::string::npos) << level;
}

TEST(StarNetworkTest, JsonHasTheDocumentedKeys) {
  const RunSummary summary = RunStar(LoadScenario("star", {"duration=1", "nodes=2"}));
  const std::string json = FormatSummaryJson(summary);
  for (const char* key : {"\"nodes\":[", "\"network\":{", "\"label\":\"node1\"", "\"delivered_pct\"",
                          "\"lost_samples\"", "\"latency_p50_ms\"", "\"latency_p99_ms\"", "\"rssi_dbm\"", "\"lqi\"",
                          "\"frames_sent\"", "\"frames_delivered\"", "\"delivery_ratio\"", "\"latency_mean_ms\"",
                          "\"channel_utilisation\"", "\"sim_seconds\"", "\"wall_seconds\"", "\"security\":\"enc-mic-32\"",
                          "\"security_rejected\":0", "\"mic_failures\":0"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace bsn::sim
