// Sample packing for the batch messages (see bsn/app/samples.hpp).
#include "bsn/app/samples.hpp"

#include <cmath>

#include "bsn/app/smallest_three.hpp"

namespace bsn {
namespace app {

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kScale = static_cast<float>(kUnitScale);
// Float, not double: the ARM7TDMI has no FPU and soft doubles cost twice.
constexpr float kQuaternionScaleF = static_cast<float>(kQuaternionScale);

// Rounds a value in [-1, 1] (clamped) to the scaled integer.
int16_t ScaleUnit(float aValue) {
  const float clamped = aValue > 1.0f ? 1.0f : (aValue < -1.0f ? -1.0f : aValue);
  return static_cast<int16_t>(std::lround(clamped * kScale));
}

float UnscaleUnit(int16_t aValue) { return static_cast<float>(aValue) / kScale; }

// Smallest-three component in [-1/sqrt(2), 1/sqrt(2)] to [-8191, 8191].
int16_t ScaleQuaternionComponent(float aValue) {
  const long scaled = std::lround(aValue * kQuaternionScaleF);
  return static_cast<int16_t>(scaled > kUnitScale ? kUnitScale : (scaled < -kUnitScale ? -kUnitScale : scaled));
}

// Wraps an angle to [-pi, pi].
float WrapAngle(float aAngle) {
  float wrapped = std::fmod(aAngle + kPi, 2.0f * kPi);
  if (wrapped < 0.0f) {
    wrapped += 2.0f * kPi;
  }
  return wrapped - kPi;
}

Error Reserve(bsn_OrientationBatch& aBatch, bsn_Representation aRepresentation, size_t aComponents,
              int16_t*& aOut) {
  if (EnumValue(aBatch.representation) != aRepresentation) {
    return Error::kInvalidState;
  }
  if (aBatch.samples_count + aComponents > kMaxOrientationValues) {
    return Error::kNoBufs;
  }
  aOut = &aBatch.samples[aBatch.samples_count];
  aBatch.samples_count = static_cast<pb_size_t>(aBatch.samples_count + aComponents);
  return Error::kNone;
}

Error Locate(const bsn_OrientationBatch& aBatch, bsn_Representation aRepresentation, size_t aIndex,
             const int16_t*& aIn) {
  if (EnumValue(aBatch.representation) != aRepresentation) {
    return Error::kInvalidState;
  }
  if (aIndex >= GetSampleCount(aBatch)) {
    return Error::kNotFound;
  }
  aIn = &aBatch.samples[aIndex * ComponentsPerSample(aRepresentation)];
  return Error::kNone;
}

}  // namespace

size_t GetSampleCount(const bsn_OrientationBatch& aBatch) {
  const size_t components = ComponentsPerSample(EnumValue(aBatch.representation));
  return components == 0 ? 0 : aBatch.samples_count / components;
}

size_t GetSampleCount(const bsn_RawBatch& aBatch) { return aBatch.counts_count / kRawAxes; }

Error AppendQuaternion(bsn_OrientationBatch& aBatch, const Quaternion& aQuaternion) {
  const float q[4] = {aQuaternion.w, aQuaternion.x, aQuaternion.y, aQuaternion.z};
  const float norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(norm > 0.0f) || !std::isfinite(norm)) {
    return Error::kInvalidArgs;
  }
  size_t largest = 0;
  for (size_t i = 1; i < 4; ++i) {
    if (std::fabs(q[i]) > std::fabs(q[largest])) {
      largest = i;
    }
  }
  // q and -q are the same rotation: make the left-out component positive.
  const float factor = (q[largest] < 0.0f ? -1.0f : 1.0f) / norm;
  const size_t sample = GetSampleCount(aBatch);
  int16_t* out = nullptr;
  BSN_RETURN_IF_ERROR(Reserve(aBatch, bsn_Representation_REPRESENTATION_QUATERNION, 3, out));
  size_t next = 0;
  for (size_t i = 0; i < 4; ++i) {
    if (i != largest) {
      out[next++] = ScaleQuaternionComponent(q[i] * factor);
    }
  }
  const uint32_t shift = static_cast<uint32_t>(sample * kDroppedComponentBits);
  aBatch.dropped_components = (aBatch.dropped_components & ~(3u << shift)) | (static_cast<uint32_t>(largest) << shift);
  return Error::kNone;
}

Error AppendDcm(bsn_OrientationBatch& aBatch, const Dcm& aDcm) {
  int16_t* out = nullptr;
  BSN_RETURN_IF_ERROR(Reserve(aBatch, bsn_Representation_REPRESENTATION_DCM, 9, out));
  for (size_t r = 0; r < 3; ++r) {
    for (size_t c = 0; c < 3; ++c) {
      out[r * 3 + c] = ScaleUnit(aDcm.m[r][c]);
    }
  }
  return Error::kNone;
}

Error AppendEuler(bsn_OrientationBatch& aBatch, const EulerAngles& aAngles) {
  if (!std::isfinite(aAngles.roll) || !std::isfinite(aAngles.pitch) || !std::isfinite(aAngles.yaw)) {
    return Error::kInvalidArgs;
  }
  int16_t* out = nullptr;
  BSN_RETURN_IF_ERROR(Reserve(aBatch, bsn_Representation_REPRESENTATION_EULER, 3, out));
  const float halfPi = kPi / 2.0f;
  const float pitch = aAngles.pitch > halfPi ? halfPi : (aAngles.pitch < -halfPi ? -halfPi : aAngles.pitch);
  out[0] = ScaleUnit(WrapAngle(aAngles.roll) / kPi);
  out[1] = ScaleUnit(pitch / kPi);
  out[2] = ScaleUnit(WrapAngle(aAngles.yaw) / kPi);
  return Error::kNone;
}

Error AppendRawSample(bsn_RawBatch& aBatch, const RawSample& aSample) {
  for (size_t i = 0; i < 3; ++i) {
    if (aSample.accel[i] < -kMaxNarrowCount || aSample.accel[i] > kMaxNarrowCount ||
        aSample.mag[i] < -kMaxNarrowCount || aSample.mag[i] > kMaxNarrowCount) {
      return Error::kInvalidArgs;
    }
  }
  if (aBatch.counts_count + kRawAxes > kMaxRawSamples * kRawAxes) {
    return Error::kNoBufs;
  }
  int16_t* out = &aBatch.counts[aBatch.counts_count];
  for (size_t i = 0; i < 3; ++i) {
    out[i] = aSample.accel[i];
    out[3 + i] = aSample.gyro[i];
    out[6 + i] = aSample.mag[i];
  }
  aBatch.counts_count = static_cast<pb_size_t>(aBatch.counts_count + kRawAxes);
  return Error::kNone;
}

Error GetQuaternion(const bsn_OrientationBatch& aBatch, size_t aIndex, Quaternion& aQuaternion) {
  const int16_t* in = nullptr;
  BSN_RETURN_IF_ERROR(Locate(aBatch, bsn_Representation_REPRESENTATION_QUATERNION, aIndex, in));
  const uint32_t dropped = (aBatch.dropped_components >> (aIndex * kDroppedComponentBits)) & 3u;
  float q[4];
  (void)RestoreSmallestThree(in, dropped, 1.0f / kQuaternionScaleF, q);  // past 1 the left-out component stays 0
  aQuaternion.w = q[0];
  aQuaternion.x = q[1];
  aQuaternion.y = q[2];
  aQuaternion.z = q[3];
  return Error::kNone;
}

Error GetDcm(const bsn_OrientationBatch& aBatch, size_t aIndex, Dcm& aDcm) {
  const int16_t* in = nullptr;
  BSN_RETURN_IF_ERROR(Locate(aBatch, bsn_Representation_REPRESENTATION_DCM, aIndex, in));
  for (size_t r = 0; r < 3; ++r) {
    for (size_t c = 0; c < 3; ++c) {
      aDcm.m[r][c] = UnscaleUnit(in[r * 3 + c]);
    }
  }
  return Error::kNone;
}

Error GetEuler(const bsn_OrientationBatch& aBatch, size_t aIndex, EulerAngles& aAngles) {
  const int16_t* in = nullptr;
  BSN_RETURN_IF_ERROR(Locate(aBatch, bsn_Representation_REPRESENTATION_EULER, aIndex, in));
  aAngles.roll = UnscaleUnit(in[0]) * kPi;
  aAngles.pitch = UnscaleUnit(in[1]) * kPi;
  aAngles.yaw = UnscaleUnit(in[2]) * kPi;
  return Error::kNone;
}

Error GetRawSample(const bsn_RawBatch& aBatch, size_t aIndex, RawSample& aSample) {
  if (aIndex >= GetSampleCount(aBatch)) {
    return Error::kNotFound;
  }
  const int16_t* in = &aBatch.counts[aIndex * kRawAxes];
  for (size_t i = 0; i < 3; ++i) {
    aSample.accel[i] = in[i];
    aSample.gyro[i] = in[3 + i];
    aSample.mag[i] = in[6 + i];
  }
  return Error::kNone;
}

}  // namespace app
}  // namespace bsn
