// lower-body-7 with mac_mode bsn (docs/streaming.md, "Wiring into the body
// network"): a beacon-enabled PAN, nodes joining in the CAP, every node's
// orientation samples in its BSN slots, rebuilt by the coordinator into
// standard batches and decoded by the host SDK as in the nonbeacon run;
// same seed, same bytes; a stream the superframe cannot carry is refused
// with the schedule's status and sends nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "bsn/host/decoder.hpp"
#include "bsn/sim/body_network.hpp"
#include "bsn/sim/node_device.hpp"

namespace bsn::sim {
namespace {

constexpr double kKneeRmsLimitDeg = 3.0;

// The body stands 6 s (every node joins and is admitted while it stands,
// as the nonbeacon run's nodes are by 1 s), then walks.
BodyNetworkConfig BsnWalk(uint64_t aSeed, double aSeconds) {
  BodyNetworkConfig config = LowerBody7Preset();
  config.macMode = BodyMacMode::kBsn;
  config.seed = aSeed;
  config.seconds = aSeconds;
  config.standSeconds = 6.0;
  config.kneeFromSeconds = 8.0;
  return config;
}

// Per node, the sample indices the host decoded (lost slots flagged apart).
struct HostView {
  std::map<uint16_t, std::vector<uint64_t>> indices;
  std::map<uint16_t, uint64_t> lost;
  std::map<uint16_t, int> slotStream;  // the last NodeStatus's bsn.StreamStatus
};

HostView Decode(const std::vector<uint8_t>& aBytes) {
  HostView view;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* sample = std::get_if<host::OrientationSample>(&aEvent)) {
      if (sample->header.flags & host::kSampleLost) {
        ++view.lost[sample->header.shortAddress];
      } else {
        view.indices[sample->header.shortAddress].push_back(sample->header.sampleIndex);
      }
    }
    if (const auto* status = std::get_if<host::NodeStatusUpdate>(&aEvent)) {
      view.slotStream[status->header.shortAddress] = status->slotStream;
    }
  });
  decoder.Feed(0, ByteView(aBytes.data(), aBytes.size()));
  return view;
}

TEST(BodyBsnTest, LowerBody7WalkingStreamsEverySampleInSlots) {
  const BodyNetworkConfig config = BsnWalk(7, 16.0);
  const BodyNetworkResult result = RunBodyNetwork(config);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
  ASSERT_EQ(result.nodes.size(), 7u);
  EXPECT_EQ(result.macMode, "bsn");
  const HostView host = Decode(result.hostLinkBytes);
  // One beacon interval of samples may still be on its way at the end.
  const uint64_t inFlight = static_cast<uint64_t>(std::ceil(config.rateHz * 0.06144)) + 1;
  uint64_t taken = 0, delivered = 0;
  std::set<int> streams;
  for (const BodyNodeResult& node : result.nodes) {
    EXPECT_TRUE(node.joined) << node.label;
    EXPECT_EQ(node.stream, "admitted") << node.label;
    streams.insert(node.bsnStream);
    EXPECT_GT(node.slotFrames, 100u) << node.label;  // the samples came in slots, not by APS
    EXPECT_EQ(node.samplesLost, 0u) << node.label;
    const std::vector<uint64_t>& indices = host.indices.at(node.shortAddress);
    ASSERT_FALSE(indices.empty()) << node.label;
    // Every sample from the node's first on, once and in order.
    EXPECT_EQ(indices.front(), 0u) << node.label;
    for (size_t i = 1; i < indices.size(); ++i) ASSERT_EQ(indices[i], indices[i - 1] + 1) << node.label;
    EXPECT_GE(node.samplesReceived + inFlight, node.samplesExpected) << node.label;
    EXPECT_GT(node.samplesExpected, 10u * config.rateHz) << node.label;  // streaming since before 6 s
    taken += node.samplesExpected - std::min<uint64_t>(inFlight, node.samplesExpected);
    delivered += std::min<uint64_t>(node.samplesReceived, node.samplesExpected - inFlight);
    // The schedule's latency: a batch waits at most one beacon interval
    // for its slot. The samples taken while the node asked for its stream
    // (request and answer in the CAP: 110-430 ms here, a second request
    // after 250 ms when the first went unanswered) wait for the first slot
    // and drain through spare slots: they make the p99.
    EXPECT_LT(node.latencyP50Ms, 61.44) << node.label;
    EXPECT_LT(node.latencyP99Ms, 500.0) << node.label;
    EXPECT_TRUE(node.hasLink) << node.label;
  }
  EXPECT_EQ(streams.size(), 7u);  // seven different slots
  // Every slot frame secured under the network key from the join, with the
  // MAC's frame counter, and verified by the coordinator before use.
  EXPECT_TRUE(result.bsnSecured);
  EXPECT_GT(result.bsnSlotFrames, 7u * 100u);
  EXPECT_EQ(result.bsnSecurityFailures, 0u);
  EXPECT_EQ(result.bsnReplayed, 0u);
  EXPECT_GE(static_cast<double>(delivered) / static_cast<double>(taken), 0.999);
  EXPECT_GT(result.kneePairsLeft, 300u);
  EXPECT_GT(result.kneePairsRight, 300u);
  EXPECT_LE(result.kneeRmsErrorLeftDeg, kKneeRmsLimitDeg);
  EXPECT_LE(result.kneeRmsErrorRightDeg, kKneeRmsLimitDeg);
}

// Network time (issue 9 item 3): nodes whose crystals run 40 ppm fast or
// slow sample on the clock they discipline to the beacons, so the
// coordinator's rebuilt times (t(0) + index x period) are the instants the
// samples were truly taken. On their own crystals the stamps would drift
// 40 us per second from the first batch on (over 200 us by the end here).
TEST(BodyBsnTest, SamplesOnNetworkTimeDespiteCrystalError) {
  BodyNetworkConfig config = BsnWalk(5, 10.0);
  for (size_t i = 0; i < config.nodes.size(); ++i) config.nodes[i].crystalPpm = i % 2 == 0 ? 40.0 : -40.0;
  const BodyNetworkResult result = RunBodyNetwork(config);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
  const HostView host = Decode(result.hostLinkBytes);
  for (const BodyNodeResult& node : result.nodes) {
    ASSERT_EQ(node.stream, "admitted") << node.label;
    const std::vector<uint64_t>& indices = host.indices.at(node.shortAddress);
    ASSERT_GT(indices.size(), 3u * config.rateHz) << node.label;  // seconds of samples to drift over
    EXPECT_EQ(indices.front(), 0u) << node.label;
    for (size_t i = 1; i < indices.size(); ++i) ASSERT_EQ(indices[i], indices[i - 1] + 1) << node.label;
    std::printf("%s %+.0f ppm: clock error p50 %.1f us, p99 %.1f us, max %.1f us\n", node.label.c_str(),
                node.crystalPpm, node.clockErrorP50Us, node.clockErrorP99Us, node.clockErrorMaxUs);
    EXPECT_LE(node.clockErrorP99Us, 10.0) << node.label;  // the target
    EXPECT_LE(node.clockErrorMaxUs, 20.0) << node.label;
  }
}

TEST(BodyBsnTest, SameSeedSameBytesOtherSeedOtherBytes) {
  const BodyNetworkResult a = RunBodyNetwork(BsnWalk(11, 7.0));
  const BodyNetworkResult b = RunBodyNetwork(BsnWalk(11, 7.0));
  const BodyNetworkResult c = RunBodyNetwork(BsnWalk(12, 7.0));
  ASSERT_GT(a.hostLinkBytes.size(), 10000u);
  EXPECT_EQ(a.hostLinkBytes, b.hostLinkBytes);
  EXPECT_NE(a.hostLinkBytes, c.hostLinkBytes);
}

// Admission over the air (StreamRequest / StreamResponse in the CAP).
// 200 Hz: the stated model's 13-sample batch (6 + 6 + 4 * 12 = 60 octets),
// secured (9 octets more), needs a 2 912 us slot; after the 15.36 ms CAP
// the slot area holds 15 of them, 10 reserved for retransmissions, so 5
// data slots: the 6th and 7th nodes to ask are refused (superframe_full)
// and send nothing in slots.
TEST(BodyBsnTest, StreamTheSuperframeCannotCarryIsRefused) {
  BodyNetworkConfig config = BsnWalk(3, 5.5);
  config.rateHz = 200;
  config.bsnSchedule.retxSlots = 10;
  const BodyNetworkResult result = RunBodyNetwork(config);
  std::printf("%s", FormatBodyNetworkText(result).c_str());
  const HostView host = Decode(result.hostLinkBytes);
  size_t admitted = 0, refused = 0;
  for (const BodyNodeResult& node : result.nodes) {
    ASSERT_TRUE(node.joined) << node.label;
    if (node.stream == "admitted") {
      ++admitted;
      EXPECT_GT(node.samplesReceived, 0u) << node.label;
    } else {
      ++refused;
      EXPECT_EQ(node.stream, "superframe_full") << node.label;
      EXPECT_EQ(node.slotFrames, 0u) << node.label;
      EXPECT_EQ(node.samplesReceived, 0u) << node.label;
      // The host sees why: the node's NodeStatus, sent when the refusal came.
      ASSERT_TRUE(host.slotStream.count(node.shortAddress)) << node.label;
      EXPECT_EQ(host.slotStream.at(node.shortAddress), bsn_StreamStatus_STREAM_STATUS_SUPERFRAME_FULL) << node.label;
    }
  }
  EXPECT_EQ(admitted, 5u);
  EXPECT_EQ(refused, 2u);
  EXPECT_NE(FormatBodyNetworkText(result).find("superframe_full"), std::string::npos);  // the user sees why
}

}  // namespace
}  // namespace bsn::sim
