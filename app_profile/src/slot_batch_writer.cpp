// The slot form of an OrientationDeltaBatch (see bsn/app/slot_batch_writer.hpp).
#include "bsn/app/slot_batch_writer.hpp"

#include "bsn/app/delta_batch.hpp"
#include "bsn/stack/protobuf_wire.hpp"

namespace bsn {
namespace app {
namespace {

constexpr uint32_t kComponents = 4;

size_t PackedValuesOctets(const bsn_OrientationDeltaBatch& aBatch) {
  size_t octets = 0;
  for (pb_size_t i = 0; i < aBatch.values_count; ++i) octets += wire::VarintLength(wire::ZigZag(aBatch.values[i]));
  return octets;
}

uint32_t ValuesField(const bsn_OrientationDeltaBatch& aBatch) {
  return kSlotFieldValuesWDropped + aBatch.dropped_component;
}

}  // namespace

size_t SlotBatchWriter::Size(const bsn_OrientationDeltaBatch& aBatch) const {
  const size_t values = PackedValuesOctets(aBatch);
  // The index is written even when 0: a batch that carries it says so.
  const size_t index =
      mCarryIndex ? wire::VarintLength(wire::Tag(kSlotFieldIndex, wire::kWireVarint)) +
                        wire::VarintLength(aBatch.first_sample_index)
                  : 0;
  return index + wire::Uint32FieldLength(kSlotFieldFlagsChange, aBatch.flags ^ ReferenceFlags()) +
         wire::VarintLength(wire::Tag(ValuesField(aBatch), wire::kWireLength)) +
         wire::VarintLength(static_cast<uint32_t>(values)) + values;
}

Error SlotBatchWriter::Write(const bsn_OrientationDeltaBatch& aBatch, MutableByteView aOut, size_t& aLength) {
  aLength = 0;
  if (aBatch.values_count == 0 || aBatch.values_count % kDeltaValuesPerSample != 0 ||
      aBatch.dropped_component >= kComponents) {
    return Error::kInvalidArgs;
  }
  if (Size(aBatch) > aOut.size) return Error::kNoBufs;
  uint8_t* out = aOut.data;
  size_t at = 0;
  if (mCarryIndex) {
    at += wire::WriteVarint(wire::Tag(kSlotFieldIndex, wire::kWireVarint), out + at);
    at += wire::WriteVarint(aBatch.first_sample_index, out + at);
  }
  at += wire::WriteUint32Field(kSlotFieldFlagsChange, aBatch.flags ^ ReferenceFlags(), out + at);
  at += wire::WriteVarint(wire::Tag(ValuesField(aBatch), wire::kWireLength), out + at);
  at += wire::WriteVarint(static_cast<uint32_t>(PackedValuesOctets(aBatch)), out + at);
  for (pb_size_t i = 0; i < aBatch.values_count; ++i) at += wire::WriteVarint(wire::ZigZag(aBatch.values[i]), out + at);
  mPreviousFlags = aBatch.flags;
  mCarryIndex = false;
  aLength = at;
  return Error::kNone;
}

Error SlotBatchWriter::WriteSamples(const Quaternion* aSamples, size_t aCount, uint32_t aFirstSampleIndex,
                                    uint32_t aFlags, MutableByteView aOut, size_t& aLength, size_t& aTaken) {
  aLength = 0;
  aTaken = 0;
  if (aCount == 0) return Error::kInvalidArgs;
  size_t limit = aCount < kMaxDeltaBatchSamples ? aCount : kMaxDeltaBatchSamples;
  // The slot form grows with every sample, so the prefix that fits is found
  // by appending until it does not; then the batch is coded again without
  // the sample that overflowed (the encoder cannot take one back).
  for (;;) {
    DeltaBatchEncoder encoder(limit);
    encoder.Start(aFirstSampleIndex, 0, 0);
    encoder.SetFlags(aFlags);
    size_t fitting = 0;
    bool overflowed = false;
    while (fitting < limit) {
      const Error appended = encoder.Append(aSamples[fitting]);
      if (appended == Error::kInvalidArgs && fitting == 0) return Error::kInvalidArgs;
      if (appended != Error::kNone) break;  // the delta coding starts a new batch here
      if (Size(encoder.GetBatch()) > aOut.size) {
        overflowed = true;
        break;
      }
      ++fitting;
    }
    if (fitting == 0) return Error::kNoBufs;
    if (overflowed) {
      limit = fitting;
      continue;
    }
    BSN_RETURN_IF_ERROR(Write(encoder.GetBatch(), aOut, aLength));
    aTaken = fitting;
    return Error::kNone;
  }
}

}  // namespace app
}  // namespace bsn
