// SlotBatchSource: fused samples into slot-form OrientationDeltaBatches.
#include "bsn/node/app/slot_batch_source.hpp"

#include "bsn/app/frame_budget.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"

namespace bsn::node {
namespace {

// The coordinator prefixes up to kBsnSlotBatchRestoredOctets of header to
// a slot batch; the rebuilt message must fit a NodeFrame (one APS payload).
constexpr size_t kMaxSlotBatchOctets = app::kMaxAppPayload - mac::kBsnSlotBatchRestoredOctets;

}  // namespace

bool SlotBatchSource::Sample0TimeUs(uint32_t& aTimeUs) const {
  if (mCount == 0) return false;
  const Sample& oldest = At(0);
  aTimeUs = oldest.timeUs - oldest.index * mPeriodUs;  // mod 2^32, as the batches carry it
  return true;
}

void SlotBatchSource::HandleOrientationSample(uint32_t aIndex, uint64_t aNetworkTimeUs, float aW, float aX, float aY,
                                              float aZ, uint32_t aFlags) {
  ++mCounters.samples;
  if (mCount == kBufferSamples) {
    // Full (no slot for a long time): the oldest goes; the gap it leaves
    // makes the next batch carry its index.
    mHead = (mHead + 1) % kBufferSamples;
    --mCount;
    ++mCounters.samplesDropped;
  }
  Sample& sample = mBuffer[(mHead + mCount) % kBufferSamples];
  sample.index = aIndex;
  sample.timeUs = static_cast<uint32_t>(aNetworkTimeUs);
  sample.q[0] = aW;
  sample.q[1] = aX;
  sample.q[2] = aY;
  sample.q[3] = aZ;
  sample.flags = static_cast<uint8_t>(aFlags);
  ++mCount;
}

void SlotBatchSource::WriteBatch(TimeUs, MutableByteView aOut, uint8_t& aLength) {
  aLength = 0;
  mBacklog = false;
  if (mCount == 0) return;
  if (mRingDrops != nullptr && *mRingDrops != mRingDropsSeen) {
    mRingDropsSeen = *mRingDrops;
    mIndexKnown = false;  // The coordinator lost a batch for good: tell it where we are.
  }
  const uint32_t first = At(0).index;
  if (!mIndexKnown || first != mNextIndex) mWriter.CarryIndexNext();
  const bool carried = mWriter.CarriesIndexNext();
  // The consecutive samples from the oldest on (a batch holds consecutive
  // samples only); CALIBRATED if every one was, the warnings if any had them.
  app::Quaternion samples[app::kMaxDeltaBatchSamples];
  size_t count = 0;
  uint32_t allFlags = 0xff;
  uint32_t anyFlags = 0;
  while (count < mCount && count < app::kMaxDeltaBatchSamples && At(count).index == first + count) {
    const Sample& sample = At(count);
    samples[count] = app::Quaternion{sample.q[0], sample.q[1], sample.q[2], sample.q[3]};
    allFlags &= sample.flags;
    anyFlags |= sample.flags;
    ++count;
  }
  const uint32_t calibrated = bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED;
  const uint32_t flags = (allFlags & calibrated) | (anyFlags & ~calibrated);
  const size_t room = aOut.size < kMaxSlotBatchOctets ? aOut.size : kMaxSlotBatchOctets;
  size_t length = 0;
  size_t taken = 0;
  if (mWriter.WriteSamples(samples, count, first, flags, MutableByteView(aOut.data, room), length, taken) !=
          Error::kNone ||
      taken == 0) {
    // Not even one sample fits the slot, or the filter gave a non-finite
    // quaternion: that sample is dropped so the stream goes on.
    mHead = (mHead + 1) % kBufferSamples;
    --mCount;
    ++mCounters.samplesDropped;
    mIndexKnown = false;
    mBacklog = mCount > 0;
    return;
  }
  aLength = static_cast<uint8_t>(length);
  ++mCounters.batches;
  if (carried) ++mCounters.indexCarried;
  mHead = (mHead + taken) % kBufferSamples;
  mCount -= taken;
  mNextIndex = first + static_cast<uint32_t>(taken);
  mIndexKnown = true;
  mBacklog = mCount > 0;
}

}  // namespace bsn::node
