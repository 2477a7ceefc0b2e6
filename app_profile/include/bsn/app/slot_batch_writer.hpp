// The slot form of an OrientationDeltaBatch: what a node sends in its BSN
// schedule slot (docs/streaming.md, "Slot batches"). Protobuf wire format,
// as if the message were
//
//   message OrientationSlotBatch {
//     uint32 first_sample_index = 1;   // only in a batch that carries it
//     uint32 flags_change = 4;         // flags XOR the reference flags
//     repeated sint32 values_w_dropped = 6;  // exactly one of 6-9, packed:
//     repeated sint32 values_x_dropped = 7;  // the field number is
//     repeated sint32 values_y_dropped = 8;  // 6 + dropped_component
//     repeated sint32 values_z_dropped = 9;
//   }
//
// Left out, because the schedule implies them: the period (the admitted
// rate), the first sample's time (the stream's sampling phase) and, except
// in a batch that carries it, the index (the coordinator counts the samples
// it hands up in order). The flags rarely change, so the slot form sends
// only their change against the previous batch of the stream (reference 0
// in a batch carrying the index: after a loss the coordinator no longer
// knows the previous batch); the dropped component rides in the values'
// field number. The coordinator's bsn::mac::BsnSlotBatchRestorer rebuilds
// the standard message byte for byte. The writer keeps the stream's state
// (previous flags, whether the next batch carries the index), so every
// batch of a stream is written once, in order; resends reuse its bytes.
// Portable: no heap, no nanopb call.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/app/messages.hpp"
#include "bsn/app/samples.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn {
namespace app {

// Field numbers of the slot form (the restorer in mac802154 mirrors them).
constexpr uint32_t kSlotFieldIndex = 1;
constexpr uint32_t kSlotFieldFlagsChange = 4;
constexpr uint32_t kSlotFieldValuesWDropped = 6;  // + dropped_component (0-3)

class SlotBatchWriter {
 public:
  // The next batch carries first_sample_index: call it when the node
  // dropped a batch the coordinator never received (its ring was full), so
  // the coordinator's count of samples no longer holds. A new writer
  // starts so (a stream's first batch carries its index).
  void CarryIndexNext() { mCarryIndex = true; }
  bool CarriesIndexNext() const { return mCarryIndex; }

  // Octets of aBatch written as the stream's next batch (nothing changes).
  size_t Size(const bsn_OrientationDeltaBatch& aBatch) const;

  // Writes aBatch (its index, flags, dropped component and values; period
  // and time are ignored) as the stream's next batch and advances the
  // stream. kInvalidArgs: no samples, values not whole samples, dropped
  // component > 3; kNoBufs: aOut too short. aLength is 0 on failure and
  // nothing changes.
  [[nodiscard]] Error Write(const bsn_OrientationDeltaBatch& aBatch, MutableByteView aOut, size_t& aLength);

  // Delta-codes the longest prefix of aSamples (aSamples[0] has index
  // aFirstSampleIndex) whose slot form fits aOut, the slot's room, and
  // writes it as the stream's next batch; aTaken samples were used, the
  // rest wait for the next batch (overflow rule). A prefix also ends where
  // the delta coding needs a new batch (DeltaBatchEncoder::Append). kNoBufs
  // (aTaken 0) when not even one sample fits; kInvalidArgs for a zero or
  // non-finite first sample or aCount 0.
  [[nodiscard]] Error WriteSamples(const Quaternion* aSamples, size_t aCount, uint32_t aFirstSampleIndex,
                                   uint32_t aFlags, MutableByteView aOut, size_t& aLength, size_t& aTaken);

 private:
  uint32_t ReferenceFlags() const { return mCarryIndex ? 0 : mPreviousFlags; }

  uint32_t mPreviousFlags = 0;
  bool mCarryIndex = true;
};

}  // namespace app
}  // namespace bsn
