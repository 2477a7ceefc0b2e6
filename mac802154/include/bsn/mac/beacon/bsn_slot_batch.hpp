// Slot-frame batches (docs/streaming.md, "Slot batches"): in a BSN schedule
// slot the node sends its OrientationDeltaBatch in slot form
// (bsn/app/slot_batch_writer.hpp writes it): without sample_period_us (2),
// which the stream's admitted rate gives, and first_sample_time_us (3),
// which the stream's sampling phase in network time and the index give;
// first_sample_index (1) only in a batch that carries it (the stream's
// first, and the first after the node dropped a batch), otherwise the
// coordinator counts the samples it has handed up once and in order; the
// flags (4) as their change against the stream's previous batch; and the
// dropped component (5) in the field number of the packed values (6 + the
// component, fields 6-9). The coordinator rebuilds the full, standard
// message before forwarding it to the host, byte for byte what nanopb
// writes for it (fields in number order, zero scalars left out, the
// residuals copied unchanged). Wire-format arithmetic only: no protobuf
// library in the MAC.
#pragma once

#include <cstdint>

#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::mac {

// The most a rebuilt batch is longer than its slot form: fields 1-3
// (3 tags + 3 varints of <= 5) and the flags (tag + varint of <= 5), the
// dropped component (tag + 1); the values' tag keeps its length.
constexpr uint8_t kBsnSlotBatchRestoredOctets = 26;

struct BsnSlotBatchHeader {
  uint32_t firstSampleIndex = 0;
  uint32_t samplePeriodUs = 0;
  uint32_t firstSampleTimeUs = 0;  // network time mod 2^32
  uint32_t flags = 0;
  uint8_t droppedComponent = 0;
  uint8_t samples = 0;
  bool indexCarried = false;  // the frame had field 1 (a resynchronisation point)
};

// One stream's reconstruction state on the coordinator: the next sample
// index and the previous batch's flags. Restore the stream's batches in the
// order the coordinator delivers them (once, in sequence order).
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
  // kParse: not a slot batch (a field other than 1, 4 and one of 6-9, a
  // field twice, no values, an unknown wire type, values not a whole
  // number of samples, cut varints); kNotFound: not synced; kNoBufs: aOut
  // too small. Nothing changes on an error.
  [[nodiscard]] Error Restore(ByteView aSlotMsdu, MutableByteView aOut, uint16_t& aLength,
                              BsnSlotBatchHeader& aHeader);

 private:
  uint32_t mPeriodUs = 0;
  uint32_t mSample0TimeUs = 0;
  uint32_t mNextIndex = 0;
  uint32_t mPreviousFlags = 0;  // reference of the next batch's flag change
  bool mSynced = true;          // a stream starts at index 0
};

}  // namespace bsn::mac
