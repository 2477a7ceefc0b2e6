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

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/node_command.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/mac/security/network_security.hpp"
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


// The network key as a node's MAC holds it.
std::vector<uint8_t> CurrentNetworkKey(NodeDevice& aNode) {
  mac::MacSecurity& security = aNode.Security().Security();
  const mac::KeyDescriptor* key = security.Tables().LookupKey(
      mac::MakeIndexLookup(mac::KeyIdMode::kIndex, security.GetDefaultKeySource(), mac::kNetworkKeyIndex));
  return key != nullptr ? std::vector<uint8_t>(key->key, key->key + sizeof(key->key)) : std::vector<uint8_t>{};
}

// A removal rotates the network key (docs/security.md "Key rotation"):
// the schedule follows it (docs/streaming.md "Security of slot frames"),
// the remaining nodes stream on under the new key, and the removed node,
// which still holds the old one, cannot speak in another node's name.
TEST(BodyBsnTest, KeyRotationReachesTheScheduleAndLocksOutTheRemovedNode) {
  const BodyNetworkConfig config = BsnWalk(11, 14.0);
  BodyNetwork network(config);
  std::vector<uint8_t> bytes;
  network.SetHostLinkHandler([&](TimeUs, ByteView aBytes) { bytes.insert(bytes.end(), aBytes.data, aBytes.data + aBytes.size); });
  constexpr TimeUs kRemoveAt = 8000000;
  network.RunUntil(kRemoveAt);
  NodeDevice& removed = network.Node(6);
  NodeDevice& victim = network.Node(1);
  ASSERT_TRUE(removed.SlotLink().IsStreaming());
  ASSERT_TRUE(victim.SlotLink().IsStreaming());
  const std::vector<uint8_t> oldKey = CurrentNetworkKey(removed);
  ASSERT_EQ(oldKey.size(), crypto::kAesKeySize);
  const uint8_t channel = victim.Radio().GetChannel();
  const uint16_t victimShort = victim.ShortAddress();
  const uint64_t victimIeee = victim.Mac().GetExtendedAddress();
  // Per node, the last sample index the host had before the removal.
  const HostView beforeRemoval = Decode(bytes);

  host::NodeCommand remove;
  remove.kind = host::NodeCommand::Kind::kRemove;
  remove.ieee = removed.Mac().GetExtendedAddress();
  const std::vector<uint8_t> command = host::EncodeNodeCommand(remove, 1);
  network.InjectHostBytes(ByteView(command.data(), command.size()));
  // The removed node forges a batch in the victim's name: the victim's
  // short address and nonce (its EUI-64), a frame counter far above any
  // the victim used, under the old key. It has left and looks for no
  // network (its radio may still be busy or elsewhere): sent at the next
  // free moment, on the network's channel, in the inactive part of a
  // superframe: one colliding with a slot frame would test nothing.
  crypto::SoftwareAesEngine aes;
  auto forge = [&](uint8_t aSequence) {
    const mac::SuperframeSync& sync = victim.Mac().TrackedSync();
    ASSERT_TRUE(sync.valid);
    const TimeUs interval = sync.timing.BeaconIntervalUs();
    TimeUs quiet = sync.SuperframeStartAt(network.Now()) + (sync.timing.SuperframeDurationUs() + interval) / 2;
    while (quiet < network.Now()) quiet += interval;
    network.RunUntil(quiet);
    mac::Frame frame;
    frame.type = static_cast<uint8_t>(mac::FrameType::kData);
    frame.sequence = aSequence;
    frame.dst = mac::MacAddress::None();
    frame.srcPanId = victim.Mac().Pib().panId;
    frame.src = mac::MacAddress::Short(victimShort);
    const uint8_t forgedBatch[24] = {0x01, 0x02, 0x03, 0x04};
    frame.payload = ByteView(forgedBatch, sizeof(forgedBatch));
    frame.securityEnabled = true;
    frame.version = mac::FrameVersion::k2006;
    frame.security.level = mac::SecurityLevel::kEncMic32;
    frame.security.keyIdMode = mac::KeyIdMode::kImplicit;
    frame.security.frameCounter = 0x7fffffffu;
    uint8_t psdu[phy::kMaxPsduLength];
    size_t length = 0;
    ASSERT_EQ(mac::WriteSecuredFrame(aes, oldKey.data(), victimIeee, frame, MutableByteView(psdu, sizeof(psdu)), length),
              Error::kNone);
    Error sent = Error::kBusy;
    for (int i = 0; i < 200 && sent != Error::kNone; ++i) {
      sent = removed.Radio().SetChannel(channel);
      if (sent == Error::kNone) sent = removed.Radio().Transmit(psdu, static_cast<uint8_t>(length));
      if (sent != Error::kNone) network.RunUntil(network.Now() + 1000);
    }
    ASSERT_EQ(sent, Error::kNone);
  };

  // The rotation: two rounds of Transport-Key, the Switch-Key, and each
  // node's switch (by the broadcast, or by itself 1 s after its key; that
  // the broadcast does it is checked below).
  auto allSwitched = [&] {
    for (size_t i = 0; i < 6; ++i) {
      if (network.Node(i).Security().Counters().keySwitches == 0) return false;
    }
    return true;
  };
  while (!allSwitched() && network.Now() < kRemoveAt + 2000000) network.RunUntil(network.Now() + 10000);
  ASSERT_TRUE(allSwitched());
  // Switched by the Switch-Key broadcast, not by the fallback: sooner than
  // any self-switch (its next key arrived after the removal, its timer runs
  // 1 s from then), and no node refused the command. Before, the MAC queue
  // still full of Transport-Keys refused the broadcast (kNoBufs) and every
  // node self-switched at +1.34 s.
  EXPECT_LT(network.Now(), kRemoveAt + static_cast<TimeUs>(coordinator::kNextKeySelfSwitchDelayUs));
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(network.Node(i).Security().Counters().switchesRefused, 0u) << i;
  for (size_t i = 0; i < 6; ++i) EXPECT_NE(CurrentNetworkKey(network.Node(i)), oldKey) << i;
  EXPECT_EQ(CurrentNetworkKey(removed), oldKey);  // it never got the new one
  std::printf("every node switched %.2f s after the removal\n", (network.Now() - kRemoveAt) / 1e6);
  // Every copy of every node's next key went out before the switch, none
  // dropped for want of room in the coordinator's MAC queue: here the
  // Transport-Keys drain only through the CAP, so a refused one waits for
  // room and is sent again. Before, the last two of round 2 were refused
  // (kNoBufs) and skipped.
  const coordinator::CoordinatorSecurityCounters& rotation = network.Coordinator().Security()->Counters();
  std::printf("rotation: %u next keys sent, %u waited for room, %u failed\n", rotation.nextKeysSent,
              rotation.nextKeySendsDeferred, rotation.nextKeySendFailures);
  EXPECT_EQ(rotation.keySwitches, 1u);
  EXPECT_EQ(rotation.nextKeySendFailures, 0u);
  EXPECT_EQ(rotation.nextKeysSent, 6u * coordinator::kKeyRotationRounds);

  // Forged while the coordinator still accepts the old key from nodes that
  // have not switched (its grace ends at least 2 s after its own switch),
  // but after the victim sent its slot frames under the new key: refused.
  network.RunUntil(network.Now() + 200000);  // three beacon intervals: the victim's slots under the new key
  ASSERT_LT(network.Now(), kRemoveAt + 2000000);
  forge(200);
  // Forged after the grace: the old key verifies nothing any more.
  network.RunUntil(kRemoveAt + 3000000);
  forge(201);
  network.RunUntil(network.End());
  const BodyNetworkResult result = network.Finish();
  std::printf("%s", FormatBodyNetworkText(result).c_str());
  const HostView host = Decode(result.hostLinkBytes);

  // Both refused at the MIC (and the slot frames of the others all passed,
  // under the old key before their switch and the new one after).
  EXPECT_EQ(result.bsnSecurityFailures, 2u);
  EXPECT_EQ(result.bsnReplayed, 0u);
  // The removed node left and streams no more (the coordinator released
  // its stream when the leave was confirmed, Coordinator::HandleChildLeft).
  ASSERT_EQ(result.nodes.size(), 7u);
  EXPECT_FALSE(result.nodes[6].joined);
  EXPECT_NE(result.nodes[6].stream, "admitted");
  EXPECT_FALSE(removed.SlotLink().IsStreaming());
  // Each node held both copies of its next key, and before its switch: a
  // copy arriving after it is refused as stale (nextKeysRefused).
  for (size_t i = 0; i < 6; ++i) {
    const coordinator::JoinerCounters& joiner = network.Node(i).Security().Counters();
    EXPECT_EQ(joiner.nextKeysHeld, coordinator::kKeyRotationRounds) << i;
    EXPECT_EQ(joiner.nextKeysRefused, 0u) << i;
  }
  // The others streamed on through the switch: every sample once, in order
  // (the forged batch added none to the victim), and at least 99 % of the
  // samples taken after the removal reached the host (but the last beacon
  // interval's, still on their way).
  const uint64_t inFlight = static_cast<uint64_t>(std::ceil(config.rateHz * 0.06144)) + 1;
  for (size_t i = 0; i < 6; ++i) {
    const uint16_t address = network.Node(i).ShortAddress();
    const std::vector<uint64_t>& indices = host.indices.at(address);
    for (size_t k = 1; k < indices.size(); ++k) ASSERT_EQ(indices[k], indices[k - 1] + 1) << i;
    const uint64_t lastBefore = beforeRemoval.indices.at(address).back();
    uint64_t receivedAfter = 0;
    for (uint64_t index : indices) receivedAfter += index > lastBefore ? 1 : 0;
    const BodyNodeResult* node = nullptr;
    for (const BodyNodeResult& candidate : result.nodes) {
      if (candidate.shortAddress == address) node = &candidate;
    }
    ASSERT_NE(node, nullptr) << i;
    const uint64_t takenAfter = node->samplesExpected - (lastBefore + 1) - inFlight;
    std::printf("node %zu: %llu of %llu samples taken after the removal\n", i,
                static_cast<unsigned long long>(receivedAfter), static_cast<unsigned long long>(takenAfter));
    EXPECT_GE(static_cast<double>(receivedAfter), 0.99 * static_cast<double>(takenAfter)) << i;
  }
}

}  // namespace
}  // namespace bsn::sim
