#include "bsn/mac/beacon/bsn_slot_batch.hpp"

#include <cstring>

#include "bsn/stack/protobuf_wire.hpp"

namespace bsn::mac {
namespace {

// Field numbers of OrientationDeltaBatch (app_profile/proto/bsn_profile.proto)
// and of its slot form (bsn/app/slot_batch_writer.hpp; the MAC does not
// depend on the app profile, the slot batch tests check both agree).
constexpr uint32_t kFieldIndex = 1;
constexpr uint32_t kFieldPeriod = 2;
constexpr uint32_t kFieldTime = 3;
constexpr uint32_t kFieldFlags = 4;    // slot form: the change against the reference
constexpr uint32_t kFieldDropped = 5;  // slot form: in the values' field number
constexpr uint32_t kFieldValues = 6;   // slot form: 6 + dropped component
constexpr uint32_t kComponents = 4;
constexpr uint8_t kValuesPerSample = 3;

// What one pass over a slot batch finds.
struct SlotFields {
  bool indexCarried = false;
  uint32_t index = 0;
  bool flagsSeen = false;
  uint32_t flagsChange = 0;
  bool valuesSeen = false;
  uint8_t dropped = 0;
  ByteView packed;
  uint32_t values = 0;
};

bool ScanPacked(ByteView aPacked, uint32_t& aValues) {
  aValues = 0;
  size_t at = 0;
  while (at < aPacked.size) {
    uint32_t ignored = 0;
    if (!wire::ReadVarint(aPacked, at, ignored)) return false;
    ++aValues;
  }
  return true;
}

bool ScanSlotBatch(ByteView aMsdu, SlotFields& aFields) {
  size_t offset = 0;
  while (offset < aMsdu.size) {
    uint32_t tag = 0;
    if (!wire::ReadVarint(aMsdu, offset, tag)) return false;
    const uint32_t field = tag >> 3;
    const uint32_t type = tag & 7u;
    if (type == wire::kWireVarint && (field == kFieldIndex || field == kFieldFlags)) {
      bool& seen = field == kFieldIndex ? aFields.indexCarried : aFields.flagsSeen;
      uint32_t& value = field == kFieldIndex ? aFields.index : aFields.flagsChange;
      if (seen || !wire::ReadVarint(aMsdu, offset, value)) return false;
      seen = true;
    } else if (type == wire::kWireLength && field >= kFieldValues && field < kFieldValues + kComponents) {
      uint32_t length = 0;
      if (aFields.valuesSeen || !wire::ReadVarint(aMsdu, offset, length) || length > aMsdu.size - offset) return false;
      aFields.valuesSeen = true;
      aFields.dropped = static_cast<uint8_t>(field - kFieldValues);
      aFields.packed = aMsdu.Subview(offset, length);
      if (!ScanPacked(aFields.packed, aFields.values)) return false;
      offset += length;
    } else {
      return false;  // fields 2, 3 and 5 have no place in the slot form, nor any other
    }
  }
  return aFields.valuesSeen && aFields.values > 0 && aFields.values % kValuesPerSample == 0 &&
         aFields.values / kValuesPerSample <= 255;
}

}  // namespace

void BsnSlotBatchRestorer::Configure(uint32_t aSamplePeriodUs, uint32_t aSample0TimeUs) {
  mPeriodUs = aSamplePeriodUs;
  mSample0TimeUs = aSample0TimeUs;
  mNextIndex = 0;
  mPreviousFlags = 0;
  mSynced = true;
}

Error BsnSlotBatchRestorer::Restore(ByteView aSlotMsdu, MutableByteView aOut, uint16_t& aLength,
                                    BsnSlotBatchHeader& aHeader) {
  SlotFields fields;
  if (!ScanSlotBatch(aSlotMsdu, fields)) return Error::kParse;
  if (!fields.indexCarried && !mSynced) return Error::kNotFound;

  BsnSlotBatchHeader header;
  header.indexCarried = fields.indexCarried;
  header.firstSampleIndex = fields.indexCarried ? fields.index : mNextIndex;
  header.samplePeriodUs = mPeriodUs;
  // Sampling on a fixed period in network time: t(k) = t(0) + k * period, mod 2^32.
  header.firstSampleTimeUs = mSample0TimeUs + header.firstSampleIndex * mPeriodUs;
  // A batch carrying its index codes its flags against 0 (the coordinator
  // may have lost the one before it), every other against the previous.
  header.flags = fields.flagsChange ^ (fields.indexCarried ? 0u : mPreviousFlags);
  header.droppedComponent = fields.dropped;
  header.samples = static_cast<uint8_t>(fields.values / kValuesPerSample);

  // Fields in number order, zero scalars left out: what nanopb writes.
  uint8_t head[kBsnSlotBatchRestoredOctets + 2 * wire::kMaxVarint32];
  size_t headLength = wire::WriteUint32Field(kFieldIndex, header.firstSampleIndex, head);
  headLength += wire::WriteUint32Field(kFieldPeriod, header.samplePeriodUs, head + headLength);
  headLength += wire::WriteUint32Field(kFieldTime, header.firstSampleTimeUs, head + headLength);
  headLength += wire::WriteUint32Field(kFieldFlags, header.flags, head + headLength);
  headLength += wire::WriteUint32Field(kFieldDropped, header.droppedComponent, head + headLength);
  headLength += wire::WriteVarint(wire::Tag(kFieldValues, wire::kWireLength), head + headLength);
  headLength += wire::WriteVarint(static_cast<uint32_t>(fields.packed.size), head + headLength);
  const size_t length = headLength + fields.packed.size;
  if (length > aOut.size || length > 0xffff) return Error::kNoBufs;
  std::memcpy(aOut.data, head, headLength);
  std::memcpy(aOut.data + headLength, fields.packed.data, fields.packed.size);
  aLength = static_cast<uint16_t>(length);
  aHeader = header;
  mNextIndex = header.firstSampleIndex + header.samples;
  mPreviousFlags = header.flags;
  mSynced = true;
  return Error::kNone;
}

}  // namespace bsn::mac
