// Delta-coded quaternion batches: exact rebuild of the integers through
// nanopb, the quantisation bound, the encoder's batch-splitting rules and
// the worst-case size function other benches rely on.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "bsn/app/delta_batch.hpp"
#include "bsn/stack/random.hpp"

namespace bsn {
namespace app {
namespace {

// Rotation angle between two unit quaternions, degrees (double).
double AngleDeg(const Quaternion& aA, const Quaternion& aB) {
  const double dot = std::fabs(double{aA.w} * aB.w + double{aA.x} * aB.x + double{aA.y} * aB.y + double{aA.z} * aB.z);
  const double na = std::sqrt(double{aA.w} * aA.w + double{aA.x} * aA.x + double{aA.y} * aA.y + double{aA.z} * aA.z);
  const double nb = std::sqrt(double{aB.w} * aB.w + double{aB.x} * aB.x + double{aB.y} * aB.y + double{aB.z} * aB.z);
  const double c = std::fmin(1.0, dot / (na * nb));
  return 2.0 * std::acos(c) * 180.0 / 3.14159265358979323846;
}

Quaternion RandomQuaternion(Rng& aRng) {
  Quaternion q;
  float n = 0;
  do {
    q = Quaternion{static_cast<float>(aRng.NextDouble()) * 2 - 1, static_cast<float>(aRng.NextDouble()) * 2 - 1, static_cast<float>(aRng.NextDouble()) * 2 - 1,
                   static_cast<float>(aRng.NextDouble()) * 2 - 1};
    n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  } while (n < 0.1f || n > 1.0f);
  return Quaternion{q.w / n, q.x / n, q.y / n, q.z / n};
}

// q * exp(omega dt / 2) about a fixed axis: smooth motion.
Quaternion Rotate(const Quaternion& aQ, float aAngle, float aAx, float aAy, float aAz) {
  const float s = std::sin(aAngle / 2), c = std::cos(aAngle / 2);
  const Quaternion r{c, aAx * s, aAy * s, aAz * s};
  return Quaternion{aQ.w * r.w - aQ.x * r.x - aQ.y * r.y - aQ.z * r.z, aQ.w * r.x + aQ.x * r.w + aQ.y * r.z - aQ.z * r.y,
                    aQ.w * r.y - aQ.x * r.z + aQ.y * r.w + aQ.z * r.x, aQ.w * r.z + aQ.x * r.y - aQ.y * r.x + aQ.z * r.w};
}

// Encodes aSamples into as many batches as the encoder needs.
std::vector<bsn_OrientationDeltaBatch> EncodeAll(const std::vector<Quaternion>& aSamples, size_t aMaxSamples = 0) {
  std::vector<bsn_OrientationDeltaBatch> batches;
  DeltaBatchEncoder encoder(aMaxSamples);
  uint32_t index = 0;
  for (const Quaternion& q : aSamples) {
    if (encoder.IsEmpty()) encoder.Start(index, 10000, index * 10000);
    if (encoder.Append(q) == Error::kNoBufs) {
      batches.push_back(encoder.GetBatch());
      encoder.Start(index, 10000, index * 10000);
      EXPECT_EQ(encoder.Append(q), Error::kNone);
    }
    ++index;
  }
  if (!encoder.IsEmpty()) batches.push_back(encoder.GetBatch());
  return batches;
}

TEST(DeltaBatch, SmoothMotionRebuildsExactlyThroughNanopb) {
  Quaternion q{1, 0, 0, 0};
  std::vector<Quaternion> samples;
  for (int k = 0; k < 500; ++k) {
    q = Rotate(q, 0.03f + 0.02f * std::sin(k * 0.05f), 0.6f, 0.0f, 0.8f);  // ~3 rad/s at 100 Hz
    samples.push_back(q);
  }
  const std::vector<bsn_OrientationDeltaBatch> batches = EncodeAll(samples);
  size_t k = 0;
  double worst = 0;
  for (const bsn_OrientationDeltaBatch& batch : batches) {
    uint8_t bytes[kMaxAppPayload];
    size_t length = 0;
    ASSERT_EQ(WriteMessage(batch, MutableByteView(bytes, sizeof(bytes)), length), Error::kNone);
    EXPECT_EQ(length, CalculateDeltaBatchSize(batch));
    EXPECT_LE(length, kMaxAppPayload);
    bsn_OrientationDeltaBatch parsed = bsn_OrientationDeltaBatch_init_zero;
    ASSERT_EQ(ParseMessage(ByteView(bytes, length), parsed), Error::kNone);
    EXPECT_EQ(parsed.first_sample_index, k);
    DeltaSample rebuilt[kMaxDeltaBatchSamples];
    DeltaSample direct[kMaxDeltaBatchSamples];
    size_t count = 0, directCount = 0;
    ASSERT_EQ(ReadDeltaBatch(parsed, rebuilt, kMaxDeltaBatchSamples, count), Error::kNone);
    ASSERT_EQ(ReadDeltaBatch(batch, direct, kMaxDeltaBatchSamples, directCount), Error::kNone);
    ASSERT_EQ(count, directCount);
    for (size_t i = 0; i < count; ++i, ++k) {
      for (size_t j = 0; j < 3; ++j) EXPECT_EQ(rebuilt[i].v[j], direct[i].v[j]);
      worst = std::fmax(worst, AngleDeg(DeltaSampleToQuaternion(rebuilt[i], parsed.dropped_component), samples[k]));
    }
  }
  EXPECT_EQ(k, samples.size());  // every sample in exactly one batch
  EXPECT_LT(worst, 0.05);
  // Smooth motion: far fewer octets than the 6 per sample of smallest-three.
  EXPECT_GE(samples.size() / batches.size(), 20u);
}

TEST(DeltaBatch, AnyAttitudeWithinQuantisationBound) {
  Rng rng(7);
  double worst = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Quaternion q = RandomQuaternion(rng);
    DeltaBatchEncoder encoder;
    encoder.Start(0, 10000, 0);
    ASSERT_EQ(encoder.Append(q), Error::kNone);
    DeltaSample s[1];
    size_t count = 0;
    ASSERT_EQ(ReadDeltaBatch(encoder.GetBatch(), s, 1, count), Error::kNone);
    worst = std::fmax(worst, AngleDeg(DeltaSampleToQuaternion(s[0], encoder.GetBatch().dropped_component), q));
  }
  EXPECT_LT(worst, 0.05);
}

TEST(DeltaBatch, RandomJumpsSplitBatchesAndStayWithinWorstCase) {
  Rng rng(11);
  std::vector<Quaternion> samples;
  for (int k = 0; k < 300; ++k) samples.push_back(RandomQuaternion(rng));
  const std::vector<bsn_OrientationDeltaBatch> batches = EncodeAll(samples);
  size_t total = 0;
  double worst = 0;
  for (const bsn_OrientationDeltaBatch& batch : batches) {
    const size_t n = batch.values_count / 3;
    total += n;
    EXPECT_LE(CalculateDeltaBatchSize(batch), CalculateDeltaBatchMaxSize(n));
    EXPECT_LE(CalculateDeltaBatchSize(batch), kMaxAppPayload);
    DeltaSample s[kMaxDeltaBatchSamples];
    size_t count = 0;
    ASSERT_EQ(ReadDeltaBatch(batch, s, kMaxDeltaBatchSamples, count), Error::kNone);
    for (size_t i = 0; i < count; ++i) {
      worst = std::fmax(worst, AngleDeg(DeltaSampleToQuaternion(s[i], batch.dropped_component),
                                        samples[batch.first_sample_index + i]));
    }
  }
  EXPECT_EQ(total, samples.size());
  EXPECT_LT(worst, 0.05);
}

TEST(DeltaBatch, SampleLimitAndSizeFunctions) {
  EXPECT_EQ(EncodeAll(std::vector<Quaternion>(25, Quaternion{1, 0, 0, 0}), 10).size(), 3u);
  EXPECT_EQ(CalculateDeltaBatchMaxSize(0), 20u);
  EXPECT_EQ(CalculateDeltaBatchMaxSize(11), 20u + 1u + 1u + 66u);
  EXPECT_EQ(CalculateDeltaBatchMaxSamples(kMaxAppPayload), 11u);
  EXPECT_EQ(CalculateDeltaBatchMaxSamples(10), 0u);
  // The worst case is reachable: a header at its longest plus 2-octet values.
  bsn_OrientationDeltaBatch batch = bsn_OrientationDeltaBatch_init_zero;
  batch.first_sample_index = 0xFFFFFFFF;
  batch.first_sample_time_us = 0xFFFFFFFF;
  batch.sample_period_us = kMaxSamplePeriodUs;
  batch.flags = 7;
  batch.dropped_component = 3;
  batch.values_count = 33;
  for (int i = 0; i < 33; ++i) batch.values[i] = static_cast<int16_t>(i % 2 ? 8191 : -8191);
  for (int i = 3; i < 33; ++i) batch.values[i] = static_cast<int16_t>(i % 2 ? 64 : -65);  // residuals, rebuilt in range
  uint8_t bytes[128];
  size_t length = 0;
  ASSERT_EQ(WriteMessage(batch, MutableByteView(bytes, sizeof(bytes)), length), Error::kNone);
  EXPECT_EQ(length, CalculateDeltaBatchMaxSize(11));
}

TEST(DeltaBatch, MalformedBatchesAreRejected) {
  bsn_OrientationDeltaBatch batch = bsn_OrientationDeltaBatch_init_zero;
  batch.sample_period_us = 10000;
  batch.values_count = 4;  // not whole samples
  EXPECT_EQ(ValidateOrientationDeltaBatch(batch), Error::kInvalidArgs);
  batch.values_count = 6;
  batch.values[0] = 8000;
  batch.values[3] = 500;  // rebuilt 8500 > 8191
  EXPECT_EQ(ValidateOrientationDeltaBatch(batch), Error::kInvalidArgs);
  batch.values[3] = 100;
  EXPECT_EQ(ValidateOrientationDeltaBatch(batch), Error::kNone);
  batch.dropped_component = 4;
  EXPECT_EQ(ValidateOrientationDeltaBatch(batch), Error::kInvalidArgs);
  batch.dropped_component = 0;
  batch.sample_period_us = 1000;
  EXPECT_EQ(ValidateOrientationDeltaBatch(batch), Error::kInvalidArgs);
  DeltaBatchEncoder encoder;
  encoder.Start(0, 10000, 0);
  EXPECT_EQ(encoder.Append(Quaternion{0, 0, 0, 0}), Error::kInvalidArgs);
  EXPECT_EQ(encoder.Append(Quaternion{NAN, 0, 0, 1}), Error::kInvalidArgs);
  EXPECT_TRUE(encoder.IsEmpty());
}

}  // namespace
}  // namespace app
}  // namespace bsn
