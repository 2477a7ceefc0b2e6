// Slot-frame batch header (docs/streaming.md, "Slot batches"): in a BSN
// schedule slot the node sends its OrientationDeltaBatch without the fields
// the schedule already implies: sample_period_us (2) comes from the
// stream's admitted rate, first_sample_time_us (3) from the stream's
// sampling phase in network time and the sample index, and
// first_sample_index (1) from the count of samples delivered so far (the
// coordinator hands batches up once and in order). The node includes field 1
// only in its first batch and after it dropped a batch; the node itself is
// the slot owner / MAC source. The coordinator rebuilds the full, standard
// protobuf message before forwarding it to the host: it prefixes fields 1-3
// (protobuf merges the fields of concatenated messages), so the samples
// stay byte for byte what the node encoded. Wire-format arithmetic only: no
// protobuf library in the MAC.
#pragma once

#include <cstdint>

#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::mac {

// Fields 1-3 as the coordinator prefixes them: 3 tags + 3 varints of <= 5.
constexpr uint8_t kBsnSlotBatchRestoredOctets = 18;

struct BsnSlotBatchHeader {
  uint32_t firstSampleIndex = 0;
  uint32_t samplePeriodUs = 0;
  uint32_t firstSampleTimeUs = 0;  // network time mod 2^32
  uint8_t samples = 0;
  bool indexCarried = false;  // the frame had field 1 (a resynchronisation point)
};

// One stream's reconstruction state on the coordinator.
class BsnSlotBatchRestorer {
 public:
  // aSample0TimeUs: network time (mod 2^32) of sample index 0, the node's
  // sampling phase as stated with its stream request.
  void Configure(uint32_t aSamplePeriodUs, uint32_t aSample0TimeUs);
  // After batches were reported lost the count is unknown: batches are
  // refused (kNotFound) until one carries first_sample_index again.
  void MarkLost() { mSynced = false; }
  bool IsSynced() const { return mSynced; }
  uint32_t NextIndex() const { return mNextIndex; }

  // Rebuilds the full OrientationDeltaBatch of aSlotMsdu into aOut.
  // kParse: not a slot batch (a field 2 or 3 present, an unknown wire type,
  // values not a whole number of samples, cut varints); kNotFound: not
  // synced; kNoBufs: aOut too small. Nothing changes on an error.
  [[nodiscard]] Error Restore(ByteView aSlotMsdu, MutableByteView aOut, uint16_t& aLength,
                              BsnSlotBatchHeader& aHeader);

 private:
  uint32_t mPeriodUs = 0;
  uint32_t mSample0TimeUs = 0;
  uint32_t mNextIndex = 0;
  bool mSynced = true;  // a stream starts at index 0
};

}  // namespace bsn::mac
