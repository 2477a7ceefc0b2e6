// lower-body-7 walking through the whole stack: every node joins, the host
// SDK receives at least 99 % of the samples, the knee flexion the host
// computes from decoded thigh and shank orientations follows the body
// model's truth, and the same seed gives byte-identical host-link output.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "bsn/host/decoder.hpp"
#include "bsn/sim/body_network.hpp"

namespace bsn::sim {
namespace {

constexpr double kKneeRmsLimitDeg = 3.0;

BodyNetworkConfig Walk(uint64_t aSeed, double aSeconds) {
  BodyNetworkConfig config = LowerBody7Preset();
  config.seed = aSeed;
  config.seconds = aSeconds;
  return config;
}

TEST(BodyNetworkTest, LowerBody7WalkingJoinsDeliversAndTracksTheKnee) {
  const BodyNetworkResult result = RunBodyNetwork(Walk(7, 25.0));
  ASSERT_EQ(result.nodes.size(), 7u);
  for (const BodyNodeResult& node : result.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_GT(node.samplesExpected, 20u * 50u) << node.label;  // streaming for most of the run at 50 Hz
    EXPECT_GE(node.deliveredPercent, 99.0) << node.label;
    EXPECT_EQ(node.samplesLost, 0u) << node.label;
    // On-body CM3 over <= 1.2 m at 0 dBm: strong links, far above -101 dBm noise.
    EXPECT_TRUE(node.hasLink) << node.label;
    EXPECT_LT(node.rssiDbm, -30) << node.label;
    EXPECT_GT(node.rssiDbm, -80) << node.label;
  }
  EXPECT_GE(result.deliveryRatio, 0.99);
  EXPECT_GT(result.kneePairsLeft, 500u);
  EXPECT_GT(result.kneePairsRight, 500u);
  EXPECT_LE(result.kneeRmsErrorLeftDeg, kKneeRmsLimitDeg);
  EXPECT_LE(result.kneeRmsErrorRightDeg, kKneeRmsLimitDeg);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
}

std::string ReadFile(const std::string& aPath) {
  std::ifstream in(aPath, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(BodyNetworkTest, SameSeedSameBytesOtherSeedOtherBytes) {
  const std::string dir = ::testing::TempDir();
  BodyNetworkConfig first = Walk(11, 6.0);
  first.recordPath = dir + "/body_a.bsnrec";
  BodyNetworkConfig second = first;
  second.recordPath = dir + "/body_b.bsnrec";
  const BodyNetworkResult a = RunBodyNetwork(first);
  const BodyNetworkResult b = RunBodyNetwork(second);
  const std::string recordingA = ReadFile(first.recordPath);
  ASSERT_GT(recordingA.size(), 10000u);
  EXPECT_EQ(recordingA, ReadFile(second.recordPath));  // byte-identical recordings
  const BodyNetworkResult c = RunBodyNetwork(Walk(12, 6.0));
  ASSERT_GT(a.hostLinkBytes.size(), 10000u);
  EXPECT_EQ(a.hostLinkBytes, b.hostLinkBytes);
  EXPECT_NE(a.hostLinkBytes, c.hostLinkBytes);
}

}  // namespace
}  // namespace bsn::sim

namespace bsn::sim {
namespace {

// Stepping in uneven chunks gives the same run as the one-shot call: the
// same host-link bytes, handed over in the same batches at the same times.
TEST(BodyNetworkStepTest, SteppedRunEqualsOneShotRun) {
  const BodyNetworkConfig config = Walk(21, 4.0);
  const BodyNetworkResult oneShot = RunBodyNetwork(config);

  BodyNetwork network(config);
  std::vector<uint8_t> handed;
  TimeUs lastTime = -1;
  bool timesIncrease = true;
  network.SetHostLinkHandler([&](TimeUs aTime, ByteView aBytes) {
    timesIncrease = timesIncrease && aTime > lastTime;
    lastTime = aTime;
    handed.insert(handed.end(), aBytes.data, aBytes.data + aBytes.size);
  });
  const TimeUs steps[] = {3000, 17000, 250000, 1, 99999};
  for (size_t i = 0; !network.Done(); ++i) network.RunUntil(network.Now() + steps[i % 5]);
  EXPECT_EQ(network.Now(), network.End());
  const BodyNetworkResult stepped = network.Finish();

  ASSERT_GT(oneShot.hostLinkBytes.size(), 5000u);
  EXPECT_EQ(stepped.hostLinkBytes, oneShot.hostLinkBytes);
  EXPECT_EQ(handed, oneShot.hostLinkBytes);  // the handler saw every byte
  EXPECT_TRUE(timesIncrease);
  EXPECT_EQ(stepped.samplesReceived, oneShot.samplesReceived);
}

// The summary's network keys: frames and samples add up over the nodes,
// latency and channel utilisation are in a plausible range for 7 nodes at
// 50 Hz in 200 ms batches.
TEST(BodyNetworkStepTest, NetworkSummaryAddsUp) {
  const BodyNetworkResult result = RunBodyNetwork(Walk(5, 5.0));
  uint64_t framesSent = 0, samples = 0;
  for (const BodyNodeResult& node : result.nodes) {
    framesSent += node.framesSent;
    samples += node.samplesReceived;
    EXPECT_GT(node.framesSent, 10u) << node.label;
    EXPECT_GT(node.latencyP99Ms, node.latencyP50Ms * 0.99) << node.label;
  }
  EXPECT_EQ(result.framesSent, framesSent);
  EXPECT_EQ(result.samplesReceived, samples);
  EXPECT_GT(result.framesDelivered, framesSent * 95 / 100);
  EXPECT_LE(result.framesDelivered, framesSent);
  // A batch waits up to one batch period (200 ms) before it is sent.
  EXPECT_GT(result.latencyMeanMs, 5.0);
  EXPECT_LT(result.latencyP99Ms, 400.0);
  EXPECT_GT(result.channelUtilisation, 0.005);
  EXPECT_LT(result.channelUtilisation, 0.5);
  EXPECT_GT(result.airFrames, framesSent);  // ACKs and beacons-free joins add frames
  EXPECT_DOUBLE_EQ(result.simSeconds, 5.0);
}

BodyRunOptions OneFault(FaultKind aKind, double aAt, double aDuration, int aNode) {
  BodyRunOptions options;
  FaultConfig fault;
  fault.kind = aKind;
  fault.at = aAt;
  fault.duration = aDuration;
  fault.node = aNode;
  options.faults.push_back(fault);
  return options;
}

// Decodes host-link bytes the way an application does and returns the
// host SDK's per-node summaries, by label.
std::map<std::string, host::NodeSummary> HostCounts(const std::vector<uint8_t>& aBytes) {
  host::HostLinkDecoder decoder([](const host::Event&) {});
  decoder.Feed(0, ByteView(aBytes.data(), aBytes.size()));
  std::map<std::string, host::NodeSummary> byLabel;
  for (const host::NodeSummary& node : decoder.Nodes()) byLabel[node.label] = node;
  return byLabel;
}

// A 2 s link blackout of thigh_l (node 2) from t = 4 s: the host SDK counts
// about 2 s x 50 Hz lost samples for that node (the MAC's retries and queue
// save a few at the edges), and none for the others.
TEST(BodyNetworkFaultTest, BlackoutIsAGapOfItsLengthInTheHostCounts) {
  const BodyNetworkResult result = RunBodyNetwork(Walk(3, 8.0), OneFault(FaultKind::kBlackout, 4.0, 2.0, 2));
  const auto counts = HostCounts(result.hostLinkBytes);
  ASSERT_TRUE(counts.count("thigh_l"));
  const uint64_t lost = counts.at("thigh_l").Primary().loss.samplesLost;
  EXPECT_GE(lost, 85u);
  EXPECT_LE(lost, 105u);
  EXPECT_EQ(result.nodes[1].samplesLost, lost);  // the run's summary agrees with the host SDK
  for (const auto& [label, node] : counts) {
    if (label != "thigh_l") EXPECT_EQ(node.Primary().loss.samplesLost, 0u) << label;
  }
}

// A node reboot (power off 1.5 s at t = 4 s): the node is rebuilt, takes
// no samples while off, joins again (the coordinator reports it) and boots
// its application again (a second NodeInfo reaches the host).
TEST(BodyNetworkFaultTest, RebootedNodeIsSilentWhileOffThenRejoins) {
  const BodyNetworkResult result =
      RunBodyNetwork(Walk(4, 9.0), OneFault(FaultKind::kNodeReboot, 4.0, 1.5, 4));  // shank_l
  const BodyNodeResult& shank = result.nodes[3];
  EXPECT_EQ(shank.reboots, 1u);
  EXPECT_TRUE(shank.joined);
  // 9 s at 50 Hz less the 1.5 s off, the first join and the rejoin (each
  // under 1.3 s: scan, association, key transport, app start).
  EXPECT_LT(shank.samplesExpected, static_cast<uint64_t>((9.0 - 1.5) * 50));
  EXPECT_GT(shank.samplesExpected, static_cast<uint64_t>((9.0 - 1.5 - 2 * 1.3) * 50));
  size_t infos = 0, joins = 0;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* info = std::get_if<host::NodeInfoUpdate>(&aEvent)) {
      if (info->header.shortAddress == shank.shortAddress) ++infos;
    } else if (const auto* event = std::get_if<host::CoordinatorEventUpdate>(&aEvent)) {
      const bool joined = event->kind == host::CoordinatorEventUpdate::Kind::kNodeJoined ||
                          event->kind == host::CoordinatorEventUpdate::Kind::kNodeRejoined;
      if (joined && event->shortAddress == shank.shortAddress) ++joins;
    }
  });
  decoder.Feed(0, ByteView(result.hostLinkBytes.data(), result.hostLinkBytes.size()));
  EXPECT_EQ(infos, 2u);  // one per boot
  EXPECT_EQ(joins, 2u);
  // The other nodes did not notice.
  for (size_t i = 0; i < result.nodes.size(); ++i) {
    if (i != 3) EXPECT_EQ(result.nodes[i].samplesLost, 0u) << result.nodes[i].label;
  }
}

// A coordinator restart (off 1 s at t = 4 s): it comes back on the network
// it saved, the nodes notice the lost parent, are told to rejoin, join again
// by install code, and every one of them streams again within 5 s of the
// coordinator's power-on (issue 10's fault suite bound).
TEST(BodyNetworkFaultTest, CoordinatorRestartAllNodesStreamAgainWithinFiveSeconds) {
  const BodyNetworkResult result =
      RunBodyNetwork(Walk(5, 12.0), OneFault(FaultKind::kCoordinatorRestart, 4.0, 1.0, 0));
  size_t formed = 0;
  int64_t restoredAtUs = 0;
  std::map<uint16_t, uint64_t> ieeeByShort;        // joins after the restart
  std::map<uint64_t, int64_t> rejoinedAtUs;        // by IEEE address
  std::map<uint64_t, uint64_t> samplesAfterRejoin;  // by IEEE address
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* event = std::get_if<host::CoordinatorEventUpdate>(&aEvent)) {
      using Kind = host::CoordinatorEventUpdate::Kind;
      if (event->kind == Kind::kNetworkFormed && ++formed == 2) restoredAtUs = event->networkTimeUs;
      const bool joined = event->kind == Kind::kNodeJoined || event->kind == Kind::kNodeRejoined;
      if (joined && formed == 2) {
        ieeeByShort[event->shortAddress] = event->ieeeAddress;
        rejoinedAtUs.emplace(event->ieeeAddress, event->networkTimeUs);
      }
    } else if (const auto* sample = std::get_if<host::OrientationSample>(&aEvent)) {
      const auto it = ieeeByShort.find(sample->header.shortAddress);
      if (formed == 2 && it != ieeeByShort.end()) ++samplesAfterRejoin[it->second];
    }
  });
  decoder.Feed(0, ByteView(result.hostLinkBytes.data(), result.hostLinkBytes.size()));
  ASSERT_EQ(formed, 2u);  // the first formation and the restored network
  ASSERT_EQ(rejoinedAtUs.size(), result.nodes.size());
  for (const auto& [ieee, atUs] : rejoinedAtUs) {
    EXPECT_LE(atUs - restoredAtUs, 5'000'000) << std::hex << ieee;
    // Back by 10 s at the latest: 2 s of the run left at 50 Hz.
    EXPECT_GE(samplesAfterRejoin[ieee], 90u) << std::hex << ieee;
  }
}

}  // namespace
}  // namespace bsn::sim

namespace bsn::sim {
namespace {

// --pcap for a body run: a classic pcap (magic a1b2c3d4, LINKTYPE 195) with
// one record per frame on the air; every record's length matches its PSDU.
TEST(BodyNetworkCaptureTest, PcapHoldsEveryFrameOnTheAir) {
  BodyRunOptions options;
  options.pcapPath = ::testing::TempDir() + "/body_air.pcap";
  const BodyNetworkResult result = RunBodyNetwork(Walk(8, 3.0), options);
  const std::string pcap = ReadFile(options.pcapPath);
  ASSERT_GE(pcap.size(), 24u);
  auto le32 = [&](size_t aAt) {
    return static_cast<uint32_t>(static_cast<uint8_t>(pcap[aAt])) |
           static_cast<uint32_t>(static_cast<uint8_t>(pcap[aAt + 1])) << 8 |
           static_cast<uint32_t>(static_cast<uint8_t>(pcap[aAt + 2])) << 16 |
           static_cast<uint32_t>(static_cast<uint8_t>(pcap[aAt + 3])) << 24;
  };
  EXPECT_EQ(le32(0), 0xa1b2c3d4u);
  EXPECT_EQ(le32(20), 195u);
  uint64_t records = 0;
  size_t at = 24;
  while (at + 16 <= pcap.size()) {
    const uint32_t included = le32(at + 8);
    EXPECT_EQ(included, le32(at + 12));
    EXPECT_GE(included, 5u);    // an ACK is the shortest frame
    EXPECT_LE(included, 127u);  // aMaxPHYPacketSize
    at += 16 + included;
    ++records;
  }
  EXPECT_EQ(at, pcap.size());  // no torn record
  EXPECT_EQ(records, result.airFrames);
}

// A Wi-Fi source on top of the network's channel (15, 2425 MHz) at 30 %
// duty, switched on once the nodes joined: CSMA-CA defers to its bursts
// (clear channel assessment finds the channel busy), so the samples wait
// longer than on the same seed without it (by about 1 ms at 0 dBm 2 m
// away: the on-body links are 40 dB stronger).
TEST(BodyNetworkCaptureTest, InterferenceSourceActsOnTheRun) {
  const BodyNetworkResult quiet = RunBodyNetwork(Walk(9, 5.0));
  BodyRunOptions options;
  InterferenceConfig wifi;
  wifi.centreMhz = 2425.0;
  wifi.powerDbm = 0.0;
  wifi.dutyCycle = 0.3;
  wifi.position = Vec3{2.0, 0.0, 1.0};
  wifi.start = 2.0;  // after every node joined
  options.interference.push_back(wifi);
  const BodyNetworkResult noisy = RunBodyNetwork(Walk(9, 5.0), options);
  EXPECT_GT(noisy.latencyMeanMs, quiet.latencyMeanMs + 0.3)
      << "quiet " << quiet.latencyMeanMs << " ms, noisy " << noisy.latencyMeanMs << " ms";
  EXPECT_NE(noisy.hostLinkBytes, quiet.hostLinkBytes);
}

}  // namespace
}  // namespace bsn::sim
