// The compact orientation stream end to end: a NodeApp in
// REPRESENTATION_QUATERNION_DELTA sends OrientationDeltaBatch messages that
// the host decoder turns back into every sample, matching (within the
// stated quantisation) a twin node streaming smallest-three quaternions,
// in fewer octets per sample.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "../node_app/node_app_fixture.hpp"
#include "bsn/app/delta_batch.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/link_encoder.hpp"

namespace bsn::node::test {
namespace {

struct TumblingNode : NodeAppTest {
  TumblingNode() : NodeAppTest(Tumbling) {}
  void TestBody() override {}
  using NodeAppTest::mApp;
  using NodeAppTest::mScheduler;
  using NodeAppTest::mUplink;
};

double AngleDeg(const host::Quaternion& aA, const app::Quaternion& aB) {
  const double dot = std::fabs(aA.w * aB.w + aA.x * aB.x + aA.y * aB.y + aA.z * aB.z);
  return 2.0 * std::acos(std::fmin(1.0, dot)) * 180.0 / 3.14159265358979323846;
}

TEST(NodeDeltaStream, HostDecodesEverySampleOfTheCompactStream) {
  TumblingNode delta;
  TumblingNode reference;
  NodeAppSettings settings;
  settings.representation = bsn_Representation_REPRESENTATION_QUATERNION_DELTA;
  ASSERT_EQ(delta.mApp.SetSettings(settings), Error::kNone);
  delta.mApp.Start();
  reference.mApp.Start();
  delta.mScheduler.RunFor(10 * kSecond);
  reference.mScheduler.RunFor(10 * kSecond);

  const auto batches = delta.mUplink.Decode<bsn_OrientationDeltaBatch>();
  const auto quaternions = reference.mUplink.Decode<bsn_OrientationBatch>();
  ASSERT_FALSE(batches.empty());
  EXPECT_TRUE(delta.mUplink.Decode<bsn_OrientationBatch>().empty());  // one message type per mode
  std::vector<app::Quaternion> expected;  // the twin's samples, by index
  for (const bsn_OrientationBatch& batch : quaternions) {
    for (size_t i = 0; i < app::GetSampleCount(batch); ++i) {
      app::Quaternion q;
      ASSERT_EQ(app::GetQuaternion(batch, i, q), Error::kNone);
      expected.push_back(q);
    }
  }

  // Through the host link into the decoder.
  std::vector<uint8_t> stream;
  host::HostLinkEncoder encoder;
  size_t payloadOctets = 0;
  size_t samples = 0;
  for (const bsn_OrientationDeltaBatch& batch : batches) {
    host::NodeFrameMeta meta;
    meta.shortAddress = 0x0101;
    meta.rxTimeUs = batch.first_sample_time_us + 200000;
    encoder.AppendNodeMessage(meta, batch, stream);
    payloadOctets += app::CalculateDeltaBatchSize(batch);
    samples += batch.values_count / 3;
  }
  std::vector<host::OrientationSample> decoded;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* sample = std::get_if<host::OrientationSample>(&aEvent)) decoded.push_back(*sample);
  });
  decoder.Feed(0, ByteView(stream.data(), stream.size()));
  EXPECT_EQ(decoder.Counters().malformedPayloads, 0u);
  ASSERT_EQ(decoded.size(), samples);
  EXPECT_GE(samples, 990u);  // 100 Hz for 10 s, the last partial batch still open
  double worst = 0;
  for (size_t k = 0; k < decoded.size(); ++k) {
    EXPECT_EQ(decoded[k].header.sampleIndex, k);
    EXPECT_EQ(decoded[k].header.flags & host::kSampleLost, 0u);
    ASSERT_LT(k, expected.size());
    worst = std::fmax(worst, AngleDeg(decoded[k].quaternion, expected[k]));
  }
  // 0.05 degrees of delta quantisation plus 0.02 of smallest-three.
  EXPECT_LT(worst, 0.07);
  // Smaller than smallest-three's 6 octets per sample plus its header.
  const double perSample = static_cast<double>(payloadOctets) / static_cast<double>(samples);
  EXPECT_LT(perSample, 5.0) << perSample;
}

}  // namespace
}  // namespace bsn::node::test
