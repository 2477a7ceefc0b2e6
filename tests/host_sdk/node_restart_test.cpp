// A node that reboots starts its sample counter at 0 again while network
// time goes on: the decoder starts a new sequence for it instead of taking
// the new samples for duplicates of the old ones, and the loss counts add up
// over both runs. A true duplicate (same index, same time) stays one.
#include <gtest/gtest.h>

#include <vector>

#include "bsn/app/samples.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/link_encoder.hpp"

namespace bsn::host {
namespace {

constexpr uint32_t kPeriodUs = 10000;

bsn_OrientationBatch Batch(uint32_t aFirstIndex, uint64_t aFirstTimeUs) {
  bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
  batch.first_sample_index = aFirstIndex;
  batch.sample_period_us = kPeriodUs;
  batch.first_sample_time_us = static_cast<uint32_t>(aFirstTimeUs);
  batch.representation = bsn_Representation_REPRESENTATION_QUATERNION;
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(app::AppendQuaternion(batch, app::Quaternion{1, 0, 0, 0}), Error::kNone);
  }
  return batch;
}

void Append(HostLinkEncoder& aEncoder, std::vector<uint8_t>& aOut, uint32_t aFirstIndex, uint64_t aFirstTimeUs) {
  NodeFrameMeta meta;
  meta.shortAddress = 0x0042;
  meta.rxTimeUs = aFirstTimeUs + 5 * kPeriodUs;
  aEncoder.AppendNodeMessage(meta, Batch(aFirstIndex, aFirstTimeUs), aOut);
}

TEST(NodeRestart, CounterBackToZeroStartsANewSequence) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  const uint64_t t0 = 5000000;
  for (uint32_t b = 0; b < 40; ++b) Append(encoder, bytes, b * 5, t0 + b * 5 * kPeriodUs);    // run 1: 0..199
  const uint64_t t1 = t0 + 200 * kPeriodUs + 3000000;  // rebooted, joined again 3 s later
  for (uint32_t b = 0; b < 20; ++b) {
    if (b == 7) continue;                                                                     // one batch lost
    Append(encoder, bytes, b * 5, t1 + b * 5 * kPeriodUs);                                    // run 2: 0..99
  }
  Append(encoder, bytes, 50, t1 + 50 * kPeriodUs);  // a retransmission of run 2's batch 10: duplicates
  uint64_t samples = 0, lost = 0;
  std::vector<uint64_t> indices;
  HostLinkDecoder decoder([&](const Event& aEvent) {
    if (const auto* s = std::get_if<OrientationSample>(&aEvent)) {
      if (s->header.flags & kSampleLost) {
        ++lost;
      } else {
        ++samples;
        indices.push_back(s->header.sampleIndex);
      }
    }
  });
  decoder.Feed(0, ByteView(bytes.data(), bytes.size()));
  const std::vector<NodeSummary> nodes = decoder.Nodes();
  ASSERT_EQ(nodes.size(), 1u);
  const NodeStats& stats = nodes[0].orientation;
  EXPECT_EQ(stats.sequenceRestarts, 1u);
  EXPECT_EQ(stats.loss.samplesReceived, 200u + 95u);
  EXPECT_EQ(stats.loss.samplesLost, 5u);  // only run 2's lost batch
  EXPECT_EQ(stats.loss.duplicates, 5u);
  EXPECT_EQ(stats.burstHistogram.at(5), 1u);
  EXPECT_EQ(samples, 295u);
  EXPECT_EQ(lost, 5u);
  ASSERT_EQ(indices.size(), 295u);
  EXPECT_EQ(indices[199], 199u);
  EXPECT_EQ(indices[200], 0u);  // the new run's indices
  EXPECT_EQ(indices.back(), 99u);
}

TEST(NodeRestart, ReorderedAndDuplicatedSamplesAreNoRestart) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  Append(encoder, bytes, 0, 1000000);
  Append(encoder, bytes, 10, 1000000 + 10 * kPeriodUs);
  Append(encoder, bytes, 5, 1000000 + 5 * kPeriodUs);  // late, earlier time: out of order
  Append(encoder, bytes, 10, 1000000 + 10 * kPeriodUs);  // same index, same time: duplicate
  HostLinkDecoder decoder([](const Event&) {});
  decoder.Feed(0, ByteView(bytes.data(), bytes.size()));
  const NodeStats stats = decoder.Nodes().at(0).orientation;
  EXPECT_EQ(stats.sequenceRestarts, 0u);
  EXPECT_EQ(stats.loss.samplesReceived, 15u);
  EXPECT_EQ(stats.loss.duplicates, 5u);
  EXPECT_EQ(stats.loss.outOfOrder, 5u);
  EXPECT_EQ(stats.loss.samplesLost, 0u);
}

}  // namespace
}  // namespace bsn::host
