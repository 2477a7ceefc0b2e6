// The node application's orientation samples as BSN slot batches
// (docs/streaming.md, "Slot batches"): NodeApp hands every fused sample
// here (OrientationSampleSink) and BsnStreamDevice asks, at each of the
// node's slots, for a batch of what was acquired (BsnBatchSource). A batch
// is the app profile's OrientationDeltaBatch in slot form (app::
// SlotBatchWriter: no period, no time, flags as a change), with
// first_sample_index only where the coordinator cannot count it: the first
// batch, after a gap in the indices (a skipped sensor read, samples dropped
// from the full buffer) and after the device dropped a batch from its
// ring. Samples that do not fit the slot wait for the next one (overflow
// rule), in order. Portable core: fixed buffers, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/slot_batch_writer.hpp"
#include "bsn/mac/beacon/bsn_stream_device.hpp"
#include "bsn/node/app/node_interfaces.hpp"

namespace bsn::node {

struct SlotBatchSourceCounters {
  uint32_t samples = 0;         // handed in by the application
  uint32_t batches = 0;         // written for a slot
  uint32_t samplesDropped = 0;  // oldest samples pushed out of the full buffer
  uint32_t indexCarried = 0;    // batches that carry first_sample_index
};

class SlotBatchSource final : public OrientationSampleSink, public mac::BsnBatchSource {
 public:
  // Samples held until a slot takes them: 1.28 s at 50 Hz, enough for
  // admission and a few missed slots.
  static constexpr size_t kBufferSamples = 64;

  // The stream's sample period (for the sampling phase of index 0).
  void SetSamplePeriod(uint32_t aPeriodUs) { mPeriodUs = aPeriodUs; }
  // The stream device's count of batches dropped from its full ring
  // (BsnDeviceCounters::overflow): after one, the next batch carries its index.
  void SetRingDropCounter(const uint32_t* aCounter) {
    mRingDrops = aCounter;
    mRingDropsSeen = aCounter != nullptr ? *aCounter : 0;
  }
  // A new stream (admitted, or admitted again after a rejoin): its first
  // batch carries its index; buffered samples stay and go first.
  void StartStream(uint32_t aPeriodUs, const uint32_t* aRingDrops) {
    SetSamplePeriod(aPeriodUs);
    SetRingDropCounter(aRingDrops);
    mWriter = app::SlotBatchWriter{};
    mIndexKnown = false;
  }
  // Network time (mod 2^32) of sample index 0 on the stream's period,
  // from the oldest buffered sample; false when none is buffered.
  bool Sample0TimeUs(uint32_t& aTimeUs) const;
  size_t Buffered() const { return mCount; }
  const SlotBatchSourceCounters& Counters() const { return mCounters; }

  // OrientationSampleSink.
  void HandleOrientationSample(uint32_t aIndex, uint64_t aNetworkTimeUs, float aW, float aX, float aY, float aZ,
                               uint32_t aFlags) override;
  // mac::BsnBatchSource: every buffered sample acquired so far is older
  // than the slot's close time.
  void WriteBatch(TimeUs aCloseTime, MutableByteView aOut, uint8_t& aLength) override;
  bool HasBacklog() const override { return mBacklog; }

 private:
  struct Sample {
    uint32_t index = 0;
    uint32_t timeUs = 0;  // network time mod 2^32
    float q[4] = {};
    uint8_t flags = 0;
  };
  const Sample& At(size_t aOffset) const { return mBuffer[(mHead + aOffset) % kBufferSamples]; }

  Sample mBuffer[kBufferSamples];
  size_t mHead = 0;
  size_t mCount = 0;
  uint32_t mPeriodUs = 0;
  app::SlotBatchWriter mWriter;  // the stream's slot-form state (previous flags, index carried)
  uint32_t mNextIndex = 0;     // what the coordinator counts as next
  bool mIndexKnown = true;     // the coordinator can count the next batch's index
  const uint32_t* mRingDrops = nullptr;
  uint32_t mRingDropsSeen = 0;
  bool mBacklog = false;
  SlotBatchSourceCounters mCounters;
};

}  // namespace bsn::node
