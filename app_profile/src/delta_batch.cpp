// Delta coding of quaternion batches (see bsn/app/delta_batch.hpp).
#include "bsn/app/delta_batch.hpp"

#include <cmath>

#include "varint.hpp"

namespace bsn {
namespace app {

namespace {

constexpr size_t kTagLength = 1;  // Field numbers below 16.
constexpr size_t kComponents = 4;

constexpr size_t kMaxValueOctets = 2;
static_assert(VarintLength(ZigZag(-kDeltaMaxResidual)) == kMaxValueOctets, "");
static_assert(VarintLength(ZigZag(kDeltaMaxResidual)) == kMaxValueOctets, "");

// A uint32 field as proto3 writes it (nothing when 0).
constexpr size_t Uint32FieldLength(uint32_t aValue) { return aValue == 0 ? 0 : kTagLength + VarintLength(aValue); }

// The packed values field holding aOctets octets (nothing when empty).
constexpr size_t ValuesFieldLength(size_t aOctets) {
  return aOctets == 0 ? 0 : kTagLength + VarintLength(static_cast<uint32_t>(aOctets)) + aOctets;
}

// Every header field at its longest: index and time 5-octet varints, the
// period up to kMaxSamplePeriodUs, flags (known bits) and dropped_component
// one octet each.
constexpr size_t kHeaderMax = (kTagLength + 5) + (kTagLength + VarintLength(kMaxSamplePeriodUs)) +
                              (kTagLength + 5) + (kTagLength + 1) + (kTagLength + 1);
// Room the encoder keeps for flags, set only when the batch is sent.
constexpr size_t kFlagsReserve = kTagLength + 1;

constexpr size_t MaxSize(size_t aSamples) {
  return kHeaderMax + ValuesFieldLength(aSamples * kDeltaValuesPerSample * kMaxValueOctets);
}

bool InRange(int32_t aValue, int32_t aBound) { return aValue >= -aBound && aValue <= aBound; }

int32_t Quantise(float aValue) {
  const long scaled = std::lround(aValue * static_cast<float>(kDeltaScale));
  return static_cast<int32_t>(scaled > kDeltaScale ? kDeltaScale : (scaled < -kDeltaScale ? -kDeltaScale : scaled));
}

// Prediction of sample aIndex from the two before it.
int32_t Predict(size_t aIndex, int32_t aPrevious, int32_t aBeforePrevious) {
  return aIndex == 1 ? aPrevious : 2 * aPrevious - aBeforePrevious;
}

}  // namespace

size_t CalculateDeltaBatchMaxSize(size_t aSamples) { return MaxSize(aSamples); }

size_t CalculateDeltaBatchMaxSamples(size_t aPayloadOctets) {
  size_t samples = 0;
  while (samples < kMaxDeltaBatchSamples && MaxSize(samples + 1) <= aPayloadOctets) {
    ++samples;
  }
  return samples;
}

size_t CalculateDeltaBatchSize(const bsn_OrientationDeltaBatch& aBatch) {
  size_t octets = 0;
  for (pb_size_t i = 0; i < aBatch.values_count; ++i) {
    octets += VarintLength(ZigZag(aBatch.values[i]));
  }
  return Uint32FieldLength(aBatch.first_sample_index) + Uint32FieldLength(aBatch.sample_period_us) +
         Uint32FieldLength(aBatch.first_sample_time_us) + Uint32FieldLength(aBatch.flags) +
         Uint32FieldLength(aBatch.dropped_component) + ValuesFieldLength(octets);
}

DeltaBatchEncoder::DeltaBatchEncoder(size_t aMaxSamples, size_t aMaxOctets)
    : mMaxSamples(aMaxSamples == 0 || aMaxSamples > kMaxDeltaBatchSamples ? kMaxDeltaBatchSamples : aMaxSamples),
      mMaxOctets(aMaxOctets == 0 || aMaxOctets > kMaxAppPayload ? kMaxAppPayload : aMaxOctets) {}

void DeltaBatchEncoder::Start(uint32_t aFirstSampleIndex, uint32_t aSamplePeriodUs, uint32_t aFirstSampleTimeUs) {
  mBatch = bsn_OrientationDeltaBatch_init_zero;
  mBatch.first_sample_index = aFirstSampleIndex;
  mBatch.sample_period_us = aSamplePeriodUs;
  mBatch.first_sample_time_us = aFirstSampleTimeUs;
  mCount = 0;
  mValuesOctets = 0;
}

Error DeltaBatchEncoder::Append(const Quaternion& aQuaternion) {
  const float q[kComponents] = {aQuaternion.w, aQuaternion.x, aQuaternion.y, aQuaternion.z};
  const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0.0f) || !std::isfinite(norm)) {
    return Error::kInvalidArgs;
  }
  if (mCount >= mMaxSamples) {
    return Error::kNoBufs;
  }
  uint32_t dropped = mBatch.dropped_component;
  if (mCount == 0) {
    dropped = 0;
    for (uint32_t i = 1; i < kComponents; ++i) {
      if (std::fabs(q[i]) > std::fabs(q[dropped])) {
        dropped = i;
      }
    }
  }
  // The largest component of a unit quaternion is at least 0.5, so the
  // first sample always passes.
  const float droppedValue = q[dropped] / norm;
  if (std::fabs(droppedValue) < kDeltaMinDroppedComponent) {
    return Error::kNoBufs;
  }
  const float scale = (droppedValue < 0.0f ? -1.0f : 1.0f) / norm;
  int32_t v[kDeltaValuesPerSample];
  int32_t residual[kDeltaValuesPerSample];
  size_t octets = 0;
  for (uint32_t i = 0, j = 0; i < kComponents; ++i) {
    if (i == dropped) {
      continue;
    }
    v[j] = Quantise(q[i] * scale);
    residual[j] = mCount == 0 ? v[j] : v[j] - Predict(mCount, mPrevious[0][j], mPrevious[1][j]);
    if (!InRange(residual[j], kDeltaMaxResidual)) {
      return Error::kNoBufs;
    }
    octets += VarintLength(ZigZag(residual[j]));
    ++j;
  }
  const size_t header = Uint32FieldLength(mBatch.first_sample_index) + Uint32FieldLength(mBatch.sample_period_us) +
                        Uint32FieldLength(mBatch.first_sample_time_us) + kFlagsReserve + Uint32FieldLength(dropped);
  if (header + ValuesFieldLength(mValuesOctets + octets) > mMaxOctets) {
    return Error::kNoBufs;
  }
  mBatch.dropped_component = static_cast<uint8_t>(dropped);
  for (size_t j = 0; j < kDeltaValuesPerSample; ++j) {
    mBatch.values[mBatch.values_count++] = static_cast<int16_t>(residual[j]);
    mPrevious[1][j] = mPrevious[0][j];
    mPrevious[0][j] = v[j];
  }
  mValuesOctets += octets;
  ++mCount;
  return Error::kNone;
}

Error ReadDeltaBatch(const bsn_OrientationDeltaBatch& aBatch, DeltaSample* aOut, size_t aCapacity, size_t& aCount) {
  aCount = 0;
  if (aBatch.values_count % kDeltaValuesPerSample != 0 || aBatch.dropped_component >= kComponents) {
    return Error::kInvalidArgs;
  }
  const size_t count = aBatch.values_count / kDeltaValuesPerSample;
  if (count > aCapacity) {
    return Error::kNoBufs;
  }
  int32_t previous[2][kDeltaValuesPerSample] = {};
  for (size_t k = 0; k < count; ++k) {
    for (size_t j = 0; j < kDeltaValuesPerSample; ++j) {
      const int32_t residual = aBatch.values[k * kDeltaValuesPerSample + j];
      const int32_t v = k == 0 ? residual : residual + Predict(k, previous[0][j], previous[1][j]);
      if (!InRange(residual, kDeltaMaxResidual) || !InRange(v, kDeltaScale)) {
        return Error::kInvalidArgs;
      }
      aOut[k].v[j] = static_cast<int16_t>(v);
      previous[1][j] = previous[0][j];
      previous[0][j] = v;
    }
  }
  aCount = count;
  return Error::kNone;
}

Quaternion DeltaSampleToQuaternion(const DeltaSample& aSample, uint32_t aDroppedComponent) {
  float c[kComponents];
  float sum = 0.0f;
  for (uint32_t i = 0, j = 0; i < kComponents; ++i) {
    if (i == aDroppedComponent) {
      continue;
    }
    c[i] = static_cast<float>(aSample.v[j++]) / static_cast<float>(kDeltaScale);
    sum += c[i] * c[i];
  }
  c[aDroppedComponent & 3u] = sum < 1.0f ? std::sqrt(1.0f - sum) : 0.0f;
  return Quaternion{c[0], c[1], c[2], c[3]};
}

Error ValidateOrientationDeltaBatch(const bsn_OrientationDeltaBatch& aBatch) {
  if (aBatch.sample_period_us < kMinSamplePeriodUs || aBatch.sample_period_us > kMaxSamplePeriodUs) {
    return Error::kInvalidArgs;
  }
  constexpr uint32_t kKnownFlags = bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED |
                                   bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE |
                                   bsn_OrientationFlag_ORIENTATION_FLAG_ACCELEROMETER_SATURATED;
  if ((aBatch.flags & ~kKnownFlags) != 0) {
    return Error::kInvalidArgs;
  }
  DeltaSample samples[kMaxDeltaBatchSamples];
  size_t count = 0;
  return ReadDeltaBatch(aBatch, samples, kMaxDeltaBatchSamples, count);
}

}  // namespace app
}  // namespace bsn
