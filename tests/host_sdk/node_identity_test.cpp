// Two nodes swap short addresses (a coordinator restart, fresh joins): the
// decoder follows each node by its IEEE address, so each one's loss tracker
// and sample indices continue on its new address and a gap is charged to
// the node that had it, once (docs/host-sdk.md, node identity).
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "bsn/app/samples.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/link_encoder.hpp"

namespace bsn::host {
namespace {

constexpr uint32_t kPeriodUs = 10000;
constexpr uint64_t kIeeeA = 0x00124b00000000a1ULL;
constexpr uint64_t kIeeeB = 0x00124b00000000b2ULL;

void AppendBatch(HostLinkEncoder& aEncoder, std::vector<uint8_t>& aOut, uint16_t aShort, uint32_t aFirstIndex) {
  bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
  batch.first_sample_index = aFirstIndex;
  batch.sample_period_us = kPeriodUs;
  const uint64_t firstTimeUs = 1000000 + uint64_t{aFirstIndex} * kPeriodUs;
  batch.first_sample_time_us = static_cast<uint32_t>(firstTimeUs);
  batch.representation = bsn_Representation_REPRESENTATION_QUATERNION;
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(app::AppendQuaternion(batch, app::Quaternion{1, 0, 0, 0}), Error::kNone);
  }
  NodeFrameMeta meta;
  meta.shortAddress = aShort;  // frames carry no IEEE address: only the events tell who is who
  meta.rxTimeUs = firstTimeUs + 5 * kPeriodUs;
  aEncoder.AppendNodeMessage(meta, batch, aOut);
}

void AppendJoined(HostLinkEncoder& aEncoder, std::vector<uint8_t>& aOut, uint16_t aShort, uint64_t aIeee) {
  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_zero;
  event.time_us = 1000000;
  event.which_event = bsn_CoordinatorEvent_node_joined_tag;
  event.event.node_joined.short_address = aShort;
  event.event.node_joined.ieee_address = aIeee;
  aEncoder.AppendRecord(event, aOut);
}

TEST(NodeIdentity, SwappedShortAddressesKeepEachNodesCounts) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  AppendJoined(encoder, bytes, 0x0010, kIeeeA);
  AppendJoined(encoder, bytes, 0x0011, kIeeeB);
  for (uint32_t b = 0; b < 10; ++b) {  // 0..49 each
    AppendBatch(encoder, bytes, 0x0010, b * 5);
    AppendBatch(encoder, bytes, 0x0011, b * 5);
  }
  // Restart: B joins first and gets A's old address, A gets B's.
  AppendJoined(encoder, bytes, 0x0010, kIeeeB);
  AppendJoined(encoder, bytes, 0x0011, kIeeeA);
  for (uint32_t b = 10; b < 20; ++b) {  // B: 50..99 all; A: 60..99 (its 50..59 were lost)
    AppendBatch(encoder, bytes, 0x0010, b * 5);
    if (b >= 12) AppendBatch(encoder, bytes, 0x0011, b * 5);
  }
  std::map<uint64_t, std::vector<uint64_t>> received, lost;
  HostLinkDecoder decoder([&](const Event& aEvent) {
    if (const auto* s = std::get_if<OrientationSample>(&aEvent)) {
      ((s->header.flags & kSampleLost) ? lost : received)[s->header.ieeeAddress].push_back(s->header.sampleIndex);
    }
  });
  decoder.Feed(0, ByteView(bytes.data(), bytes.size()));

  EXPECT_EQ(received[kIeeeA].size(), 90u);
  EXPECT_EQ(received[kIeeeB].size(), 100u);
  ASSERT_EQ(lost[kIeeeA].size(), 10u);
  EXPECT_EQ(lost[kIeeeA].front(), 50u);
  EXPECT_EQ(lost[kIeeeA].back(), 59u);
  EXPECT_TRUE(lost[kIeeeB].empty()) << "B charged with A's gap";
  EXPECT_EQ(lost.count(0), 0u);
  EXPECT_EQ(received.count(0), 0u) << "samples without an identity";

  const std::vector<NodeSummary> nodes = decoder.Nodes();
  ASSERT_EQ(nodes.size(), 2u);
  for (const NodeSummary& node : nodes) {
    if (node.ieeeAddress == kIeeeA) {
      EXPECT_EQ(node.shortAddress, 0x0011);
      EXPECT_EQ(node.orientation.loss.samplesReceived, 90u);
      EXPECT_EQ(node.orientation.loss.samplesLost, 10u);
    } else {
      EXPECT_EQ(node.ieeeAddress, kIeeeB);
      EXPECT_EQ(node.shortAddress, 0x0010);
      EXPECT_EQ(node.orientation.loss.samplesReceived, 100u);
      EXPECT_EQ(node.orientation.loss.samplesLost, 0u);
    }
  }
}

// A rejoin to another short address (node_rejoined) moves the node's stream.
TEST(NodeIdentity, RejoinToAnotherAddressContinuesTheStream) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  AppendJoined(encoder, bytes, 0x0020, kIeeeA);
  for (uint32_t b = 0; b < 4; ++b) AppendBatch(encoder, bytes, 0x0020, b * 5);  // 0..19
  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_zero;
  event.time_us = 1200000;
  event.which_event = bsn_CoordinatorEvent_node_rejoined_tag;
  event.event.node_rejoined.short_address = 0x0030;
  event.event.node_rejoined.ieee_address = kIeeeA;
  event.event.node_rejoined.previous_short_address = 0x0020;
  encoder.AppendRecord(event, bytes);
  for (uint32_t b = 5; b < 8; ++b) AppendBatch(encoder, bytes, 0x0030, b * 5);  // 25..39, 20..24 lost
  uint64_t received = 0, lost = 0;
  HostLinkDecoder decoder([&](const Event& aEvent) {
    if (const auto* s = std::get_if<OrientationSample>(&aEvent)) {
      EXPECT_EQ(s->header.ieeeAddress, kIeeeA);
      ++((s->header.flags & kSampleLost) ? lost : received);
    }
  });
  decoder.Feed(0, ByteView(bytes.data(), bytes.size()));
  EXPECT_EQ(received, 35u);
  EXPECT_EQ(lost, 5u);
  const std::vector<NodeSummary> nodes = decoder.Nodes();
  ASSERT_EQ(nodes.size(), 1u);
  EXPECT_EQ(nodes[0].shortAddress, 0x0030);
  EXPECT_EQ(nodes[0].orientation.loss.samplesLost, 5u);
}

}  // namespace
}  // namespace bsn::host
