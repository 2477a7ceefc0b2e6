// The decoding pipeline on real host-link bytes (app_profile's framer and
// nanopb encoders): per-node samples, explicit gaps, exact statistics,
// resynchronisation, bad input counted and dropped.
#include "bsn/host/decoder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "bsn/app/samples.hpp"
#include "bsn/host/link_encoder.hpp"
#include "bsn/host/synthetic_stream.hpp"

namespace bsn::host {
namespace {

struct Collected {
  std::vector<OrientationSample> orientation;
  std::vector<RawSample> raw;
  std::vector<Event> other;
};

Collected Decode(const SyntheticStream& aStream, HostLinkDecoder& aDecoder, Collected& aOut) {
  for (const auto& chunk : aStream.chunks) {
    aDecoder.Feed(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
  }
  return aOut;
}

HostLinkDecoder::Sink SinkInto(Collected& aOut) {
  return [&aOut](const Event& aEvent) {
    if (const auto* o = std::get_if<OrientationSample>(&aEvent)) {
      aOut.orientation.push_back(*o);
    } else if (const auto* r = std::get_if<RawSample>(&aEvent)) {
      aOut.raw.push_back(*r);
    } else {
      aOut.other.push_back(aEvent);
    }
  };
}

TEST(DecoderTest, CleanStreamGivesEverySampleWithValuesAndTimes) {
  SyntheticStreamSettings settings;
  settings.nodes = 3;
  settings.seconds = 10;
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  Decode(stream, decoder, out);

  EXPECT_EQ(decoder.Counters().records, stream.records);
  EXPECT_EQ(decoder.Counters().damagedFrames, 0u);
  EXPECT_EQ(out.orientation.size(), 3u * 1000u);
  const auto nodes = decoder.Nodes();
  ASSERT_EQ(nodes.size(), 3u);
  EXPECT_EQ(nodes[0].label, "pelvis");
  EXPECT_EQ(nodes[1].label, "thigh_r");
  EXPECT_EQ(nodes[1].ieeeAddress, 0x00124B0000001001ULL);
  for (const auto& node : nodes) {
    EXPECT_EQ(node.orientation.loss.samplesReceived, 1000u);
    EXPECT_EQ(node.orientation.loss.samplesLost, 0u);
    EXPECT_NEAR(node.RateHz(), 100.0, 1e-9);
    EXPECT_TRUE(node.hasStatus);
    EXPECT_EQ(node.streamRateHz, 100u);
  }
  // Values: the generated motion within the 1/8191 quantisation.
  std::map<uint16_t, uint64_t> nextIndex;
  for (const auto& s : out.orientation) {
    const unsigned node = s.header.shortAddress - 1u;
    EXPECT_EQ(s.header.sampleIndex, nextIndex[s.header.shortAddress]++);
    double roll, pitch, yaw;
    SyntheticOrientation(node, s.header.networkTimeUs, roll, pitch, yaw);
    const EulerAngles euler = s.ToEuler();
    ASSERT_NEAR(euler.roll, roll, 1e-3);
    ASSERT_NEAR(euler.pitch, pitch, 1e-3);
    ASSERT_NEAR(euler.yaw, yaw, 1e-3);
    ASSERT_TRUE(s.header.flags & kSampleCalibrated);
    // No drift or jitter: host time is exactly host start + network time.
    ASSERT_EQ(s.header.hostTimeUs, settings.hostStartUs + s.header.networkTimeUs);
  }
}

TEST(DecoderTest, LossyChannelStatisticsMatchTheTruthExactly) {
  SyntheticStreamSettings settings;
  settings.nodes = 4;
  settings.seconds = 60;
  settings.frameLossProbability = 0.1;
  settings.duplicateProbability = 0.05;
  settings.reorderProbability = 0.05;
  settings.firstSampleIndex = 0xFFFFF000u;  // crosses the 32-bit counter wrap
  settings.seed = 77;
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  Decode(stream, decoder, out);
  const auto nodes = decoder.Nodes();
  ASSERT_EQ(nodes.size(), 4u);
  uint64_t totalOutOfOrder = 0;
  for (size_t n = 0; n < nodes.size(); ++n) {
    const auto& truth = stream.truth[n];
    const auto& loss = nodes[n].orientation.loss;
    EXPECT_EQ(loss.samplesReceived, truth.samplesSent) << n;
    EXPECT_EQ(loss.samplesLost, truth.samplesLost) << n;
    EXPECT_EQ(loss.duplicates, truth.duplicates) << n;
    EXPECT_EQ(loss.late, 0u);
    EXPECT_EQ(nodes[n].orientation.framesReceived, truth.frames);
    totalOutOfOrder += loss.outOfOrder;
    // Every slot of the span appears: received samples plus lost slots still
    // lost; a late arrival appears twice (lost slot, then out-of-order sample).
    uint64_t received = 0, lostSlots = 0, late = 0;
    for (const auto& s : out.orientation) {
      if (s.header.shortAddress != nodes[n].shortAddress) continue;
      if (s.header.flags & kSampleLost) {
        ++lostSlots;
        EXPECT_TRUE(std::isnan(s.quaternion.w));
      } else {
        ++received;
        late += (s.header.flags & kSampleOutOfOrder) ? 1 : 0;
      }
    }
    EXPECT_EQ(received, truth.samplesSent);
    EXPECT_EQ(lostSlots, truth.samplesLost + late);
    EXPECT_EQ(late, loss.outOfOrder);
    // Batches are 5 samples: every burst is a multiple of 5 long.
    for (const auto& [length, count] : nodes[n].orientation.burstHistogram) {
      (void)count;
      EXPECT_EQ(length % 5, 0u) << length;
    }
  }
  EXPECT_GT(totalOutOfOrder, 0u);
}

TEST(DecoderTest, LostSlotsKeepTheirTimestamps) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  for (uint32_t batch : {0u, 1u, 4u}) {  // batches 2 and 3 lost: 6 slots
    bsn_OrientationBatch b = bsn_OrientationBatch_init_zero;
    b.first_sample_index = 100 + batch * 3;
    b.sample_period_us = 20000;
    b.first_sample_time_us = 1000000 + batch * 60000;
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(app::AppendQuaternion(b, app::Quaternion{}), Error::kNone);
    }
    NodeFrameMeta meta;
    meta.shortAddress = 0x0042;
    meta.rxTimeUs = 1000000 + batch * 60000 + 45000;
    encoder.AppendNodeMessage(meta, b, bytes);
  }
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  decoder.Feed(5000000, ByteView(bytes.data(), bytes.size()));
  ASSERT_EQ(out.orientation.size(), 15u);
  for (size_t i = 0; i < 15; ++i) {
    EXPECT_EQ(out.orientation[i].header.sampleIndex, 100 + i);
    EXPECT_EQ(out.orientation[i].header.networkTimeUs, 1000000 + static_cast<int64_t>(i) * 20000);
    EXPECT_EQ((out.orientation[i].header.flags & kSampleLost) != 0, i >= 6 && i < 12) << i;
  }
  EXPECT_EQ(decoder.Nodes()[0].orientation.burstHistogram, (std::map<uint64_t, uint64_t>{{6, 1}}));
}

TEST(DecoderTest, ChunkingDoesNotMatterAndGarbageIsSkipped) {
  SyntheticStreamSettings settings;
  settings.nodes = 2;
  settings.seconds = 3;
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  Collected whole;
  HostLinkDecoder reference(SinkInto(whole));
  Decode(stream, reference, whole);

  Collected bytewise;
  HostLinkDecoder decoder(SinkInto(bytewise));
  const uint8_t garbage[] = {0x13, 0x37, 0x00, 0xFF, 0xFE, 0x42, 0x00, 0x00, 0x99};
  size_t chunkIndex = 0;
  for (const auto& chunk : stream.chunks) {
    if (chunkIndex++ % 7 == 0) {
      decoder.Feed(chunk.hostTimeUs, ByteView(garbage, sizeof(garbage)));
    }
    for (uint8_t b : chunk.bytes) {
      decoder.Feed(chunk.hostTimeUs, ByteView(&b, 1));
    }
  }
  ASSERT_EQ(bytewise.orientation.size(), whole.orientation.size());
  for (size_t i = 0; i < whole.orientation.size(); ++i) {
    ASSERT_EQ(bytewise.orientation[i].header.sampleIndex, whole.orientation[i].header.sampleIndex);
    ASSERT_EQ(bytewise.orientation[i].quaternion.x, whole.orientation[i].quaternion.x);
  }
  EXPECT_GT(decoder.Counters().damagedFrames, 0u);
  EXPECT_EQ(decoder.Counters().records, reference.Counters().records);
}

TEST(DecoderTest, MalformedPayloadAndUnknownClusterAreCountedAndDropped) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  bsn_NodeFrame frame = bsn_NodeFrame_init_zero;
  frame.short_address = 7;
  frame.cluster_id = static_cast<uint16_t>(app::ClusterId::kOrientationBatch);
  frame.payload.size = 4;
  frame.payload.bytes[0] = 0xFF;  // not a valid protobuf field
  frame.payload.bytes[1] = 0xFF;
  frame.payload.bytes[2] = 0xFF;
  frame.payload.bytes[3] = 0xFF;
  encoder.AppendRecord(frame, bytes);
  frame.cluster_id = 0x7777;
  encoder.AppendRecord(frame, bytes);
  const uint8_t junkBody[] = {0x0A, 0xFF};
  encoder.AppendFrame(app::RecordType::kNodeFrame, ByteView(junkBody, sizeof(junkBody)), bytes);
  encoder.AppendFrame(static_cast<app::RecordType>(0x55), ByteView(junkBody, sizeof(junkBody)), bytes);
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  decoder.Feed(1, ByteView(bytes.data(), bytes.size()));
  EXPECT_EQ(decoder.Counters().records, 4u);
  EXPECT_EQ(decoder.Counters().malformedPayloads, 1u);
  EXPECT_EQ(decoder.Counters().unknownClusters, 1u);
  EXPECT_EQ(decoder.Counters().malformedRecords, 1u);
  EXPECT_EQ(decoder.Counters().unknownRecordTypes, 1u);
  EXPECT_TRUE(out.orientation.empty());
}

TEST(DecoderTest, SampleTimeAcrossThe32BitWrapIsRestored) {
  HostLinkEncoder encoder;
  std::vector<uint8_t> bytes;
  bsn_OrientationBatch b = bsn_OrientationBatch_init_zero;
  b.sample_period_us = 10000;
  const uint64_t firstTime = (uint64_t{1} << 32) - 15000;  // 71.6 min, just before the wrap
  b.first_sample_time_us = static_cast<uint32_t>(firstTime);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(app::AppendQuaternion(b, app::Quaternion{}), Error::kNone);
  }
  NodeFrameMeta meta;
  meta.shortAddress = 1;
  meta.rxTimeUs = (uint64_t{1} << 32) + 20000;  // received after the wrap
  encoder.AppendNodeMessage(meta, b, bytes);
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  decoder.Feed(1, ByteView(bytes.data(), bytes.size()));
  ASSERT_EQ(out.orientation.size(), 3u);
  EXPECT_EQ(out.orientation[0].header.networkTimeUs, static_cast<int64_t>(firstTime));
  EXPECT_EQ(out.orientation[2].header.networkTimeUs, static_cast<int64_t>(firstTime) + 20000);
}

TEST(DecoderTest, RawSamplesInSiUnitsAndRecordsDecoded) {
  SyntheticStreamSettings settings;
  settings.nodes = 1;
  settings.seconds = 2;
  settings.raw = true;
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  Collected out;
  HostLinkDecoder decoder(SinkInto(out));
  Decode(stream, decoder, out);
  ASSERT_FALSE(out.raw.empty());
  const RawSample& r = out.raw.front();
  EXPECT_NEAR(r.accelMps2[2], 256 * 0.0039 * 9.80665, 1e-4);  // ~1 g
  EXPECT_NEAR(r.gyroRadps[0], 144 / 14.375 * 3.14159265358979 / 180.0, 1e-5);
  EXPECT_NEAR(r.magUt[0], 46 * 100.0 / 230.0, 1e-4);
  EXPECT_EQ(r.counts[2], 256);
  EXPECT_FALSE(r.header.flags & kSampleDefaultScales);
  bool sawFormed = false, sawInfo = false, sawStatus = false;
  for (const auto& e : out.other) {
    if (const auto* c = std::get_if<CoordinatorEventUpdate>(&e)) {
      sawFormed = c->kind == CoordinatorEventUpdate::Kind::kNetworkFormed && c->channel == 15 && c->panId == 0x1A2B;
    }
    if (const auto* i = std::get_if<NodeInfoUpdate>(&e)) {
      sawInfo = i->label == "pelvis" && i->accelModel == "ADXL345";
    }
    if (const auto* s = std::get_if<NodeStatusUpdate>(&e)) {
      sawStatus = s->batteryMv == 3700 && s->streaming;
    }
  }
  EXPECT_TRUE(sawFormed);
  EXPECT_TRUE(sawInfo);
  EXPECT_TRUE(sawStatus);
}

TEST(DecoderTest, ReferenceFrameMakesTheCaptureStartAtZero) {
  SyntheticStreamSettings settings;
  settings.nodes = 1;
  settings.seconds = 5;
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  DecoderSettings decoderSettings;
  decoderSettings.referenceSamples = 1;  // the very first sample is the reference
  Collected out;
  HostLinkDecoder decoder(SinkInto(out), decoderSettings);
  Decode(stream, decoder, out);
  ASSERT_GT(out.orientation.size(), 10u);
  EXPECT_FALSE(out.orientation[0].header.flags & kSampleRelative);
  EXPECT_TRUE(out.orientation[1].header.flags & kSampleRelative);
  // Sample 1 is 10 ms after the reference: almost identity.
  EXPECT_NEAR(out.orientation[1].quaternion.w, 1.0, 1e-4);
  EXPECT_TRUE(decoder.Nodes()[0].referenceReady);
}

}  // namespace
}  // namespace bsn::host
