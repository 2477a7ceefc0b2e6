// Compact orientation streams: quaternions delta-coded inside one
// OrientationDeltaBatch (bsn_profile.proto states the layout; the
// quantisation and the measured sizes are in docs/app-profile.md).
// DeltaBatchEncoder fills a batch on the node and refuses a sample that
// would break a bound (frame budget, residual range, dropped component too
// small), so the caller sends the batch and starts the next one with it.
// ReadDeltaBatch rebuilds the integers exactly on the coordinator or host.
// Portable: no heap, float arithmetic only on the encoder side.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/app/messages.hpp"
#include "bsn/app/samples.hpp"

namespace bsn {
namespace app {

// Scale of the three sent components: v = round(c * 8191), c in [-1, 1].
constexpr int32_t kDeltaScale = kUnitScale;
// Residuals of the linear prediction are kept within +/-8191 (2 octets).
constexpr int32_t kDeltaMaxResidual = kUnitScale;
// The left-out component stays at least this large in every sample, which
// bounds the error of restoring it from the other three (0.05 degrees).
constexpr float kDeltaMinDroppedComponent = 0.25f;
constexpr size_t kDeltaValuesPerSample = 3;
constexpr size_t kMaxDeltaBatchSamples =
    sizeof(bsn_OrientationDeltaBatch{}.values) / sizeof(int16_t) / kDeltaValuesPerSample;
static_assert(kMaxDeltaBatchSamples == 32, "bsn_profile.options: OrientationDeltaBatch.values max_count 96");

// The most samples one orientation batch holds in aRepresentation (an
// OrientationDeltaBatch for REPRESENTATION_QUATERNION_DELTA, else an
// OrientationBatch); 0 for an unknown representation.
constexpr size_t MaxOrientationSamples(int32_t aRepresentation) {
  return aRepresentation == bsn_Representation_REPRESENTATION_QUATERNION_DELTA ? kMaxDeltaBatchSamples
         : ComponentsPerSample(aRepresentation) == 0 ? 0
                                                     : kMaxOrientationValues / ComponentsPerSample(aRepresentation);
}

// Worst-case encoded size, in octets, of a batch of aSamples samples: every
// header field at its longest varint and every value at 2 octets (the
// encoder never writes a longer one). Typical body motion needs about half.
size_t CalculateDeltaBatchMaxSize(size_t aSamples);
// The largest sample count whose worst case fits aPayloadOctets (0 if none).
size_t CalculateDeltaBatchMaxSamples(size_t aPayloadOctets = kMaxAppPayload);
// The exact encoded size of aBatch (what WriteMessage produces).
size_t CalculateDeltaBatchSize(const bsn_OrientationDeltaBatch& aBatch);

class DeltaBatchEncoder {
 public:
  // aMaxSamples (<= kMaxDeltaBatchSamples) and aMaxOctets (<= kMaxAppPayload)
  // bound the batch; 0 means the largest.
  explicit DeltaBatchEncoder(size_t aMaxSamples = 0, size_t aMaxOctets = 0);

  // Empties the batch and sets the header of its first sample.
  void Start(uint32_t aFirstSampleIndex, uint32_t aSamplePeriodUs, uint32_t aFirstSampleTimeUs);

  // Appends the next sample (normalised here). kNoBufs when it does not fit
  // this batch (full, octet budget, residual out of range, or the left-out
  // component would fall below kDeltaMinDroppedComponent): send the batch,
  // Start a new one and append it there, where it always fits.
  // kInvalidArgs for a zero or non-finite quaternion.
  [[nodiscard]] Error Append(const Quaternion& aQuaternion);

  // Empties the batch (the next sample needs a Start first).
  void Clear() {
    mCount = 0;
    mBatch.values_count = 0;
  }
  void SetFlags(uint32_t aFlags) { mBatch.flags = static_cast<uint8_t>(aFlags); }
  size_t GetSampleCount() const { return mCount; }
  bool IsEmpty() const { return mCount == 0; }
  // Encoded size of the batch as it stands (flags included).
  size_t GetEncodedSize() const { return CalculateDeltaBatchSize(mBatch); }
  const bsn_OrientationDeltaBatch& GetBatch() const { return mBatch; }

 private:
  size_t mMaxSamples;
  size_t mMaxOctets;
  bsn_OrientationDeltaBatch mBatch = bsn_OrientationDeltaBatch_init_zero;
  size_t mCount = 0;
  int32_t mPrevious[2][kDeltaValuesPerSample] = {};  // v[k-1], v[k-2]
  size_t mValuesOctets = 0;  // Packed length of values so far.
};

// The integers of one sample of a batch, rebuilt: the three sent
// components scaled by kDeltaScale, in w, x, y, z order without the
// dropped one.
struct DeltaSample {
  int16_t v[kDeltaValuesPerSample] = {0, 0, 0};
};

// Rebuilds the samples of a batch into aOut (room for aCapacity);
// aCount is the sample count. kInvalidArgs if the batch breaks a rule of
// the layout (values not a multiple of 3, dropped_component > 3, a rebuilt
// integer or residual outside +/-8191), kNoBufs if aCapacity is short.
[[nodiscard]] Error ReadDeltaBatch(const bsn_OrientationDeltaBatch& aBatch, DeltaSample* aOut, size_t aCapacity,
                                   size_t& aCount);

// The unit quaternion of one rebuilt sample (the dropped component restored
// as sqrt(1 - sum of squares), positive).
Quaternion DeltaSampleToQuaternion(const DeltaSample& aSample, uint32_t aDroppedComponent);

}  // namespace app
}  // namespace bsn
