#include "bsn/mac/beacon/bsn_slot_batch.hpp"

#include <cstring>

namespace bsn::mac {
namespace {

// Protobuf wire format: field numbers of OrientationDeltaBatch
// (app_profile/proto/bsn_profile.proto) and wire types.
constexpr uint32_t kFieldIndex = 1;
constexpr uint32_t kFieldPeriod = 2;
constexpr uint32_t kFieldTime = 3;
constexpr uint32_t kFieldValues = 6;
constexpr uint32_t kWireVarint = 0;
constexpr uint32_t kWireLength = 2;
constexpr uint8_t kValuesPerSample = 3;

bool ReadVarint(ByteView aIn, size_t& aOffset, uint32_t& aValue) {
  aValue = 0;
  for (uint8_t shift = 0; shift < 35; shift = static_cast<uint8_t>(shift + 7)) {
    if (aOffset >= aIn.size) return false;
    const uint8_t octet = aIn.data[aOffset++];
    aValue |= static_cast<uint32_t>(octet & 0x7f) << shift;
    if ((octet & 0x80) == 0) return true;
  }
  return false;
}

size_t WriteVarint(uint32_t aValue, uint8_t* aOut) {
  size_t n = 0;
  while (aValue >= 0x80) {
    aOut[n++] = static_cast<uint8_t>(aValue | 0x80);
    aValue >>= 7;
  }
  aOut[n++] = static_cast<uint8_t>(aValue);
  return n;
}

size_t WriteField(uint32_t aField, uint32_t aValue, uint8_t* aOut) {
  if (aValue == 0) return 0;  // proto3: a zero scalar is not written
  const size_t n = WriteVarint(aField << 3 | kWireVarint, aOut);
  return n + WriteVarint(aValue, aOut + n);
}

}  // namespace

void BsnSlotBatchRestorer::Configure(uint32_t aSamplePeriodUs, uint32_t aSample0TimeUs) {
  mPeriodUs = aSamplePeriodUs;
  mSample0TimeUs = aSample0TimeUs;
  mNextIndex = 0;
  mSynced = true;
}

Error BsnSlotBatchRestorer::Restore(ByteView aSlotMsdu, MutableByteView aOut, uint16_t& aLength,
                                    BsnSlotBatchHeader& aHeader) {
  BsnSlotBatchHeader header;
  uint32_t values = 0;
  size_t indexStart = 0;
  size_t indexEnd = 0;
  size_t offset = 0;
  while (offset < aSlotMsdu.size) {
    const size_t fieldStart = offset;
    uint32_t tag = 0;
    if (!ReadVarint(aSlotMsdu, offset, tag)) return Error::kParse;
    const uint32_t field = tag >> 3;
    const uint32_t wire = tag & 7u;
    if (field == kFieldPeriod || field == kFieldTime || field == 0) return Error::kParse;
    if (wire == kWireVarint) {
      uint32_t value = 0;
      if (!ReadVarint(aSlotMsdu, offset, value)) return Error::kParse;
      if (field == kFieldIndex) {
        header.indexCarried = true;
        header.firstSampleIndex = value;
        indexStart = fieldStart;
        indexEnd = offset;
      }
    } else if (wire == kWireLength) {
      uint32_t length = 0;
      if (!ReadVarint(aSlotMsdu, offset, length) || length > aSlotMsdu.size - offset) return Error::kParse;
      if (field == kFieldValues) {
        // Packed sint32: one varint per value.
        const ByteView packed = aSlotMsdu.Subview(offset, length);
        size_t at = 0;
        while (at < packed.size) {
          uint32_t ignored = 0;
          if (!ReadVarint(packed, at, ignored)) return Error::kParse;
          ++values;
        }
      }
      offset += length;
    } else {
      return Error::kParse;
    }
  }
  if (values % kValuesPerSample != 0 || values / kValuesPerSample > 255) return Error::kParse;
  if (!header.indexCarried) {
    if (!mSynced) return Error::kNotFound;
    header.firstSampleIndex = mNextIndex;
  }
  header.samples = static_cast<uint8_t>(values / kValuesPerSample);
  header.samplePeriodUs = mPeriodUs;
  // Sampling on a fixed period in network time: t(k) = t(0) + k * period, mod 2^32.
  header.firstSampleTimeUs = mSample0TimeUs + header.firstSampleIndex * mPeriodUs;

  uint8_t prefix[kBsnSlotBatchRestoredOctets];
  size_t prefixLength = WriteField(kFieldIndex, header.firstSampleIndex, prefix);
  prefixLength += WriteField(kFieldPeriod, header.samplePeriodUs, prefix + prefixLength);
  prefixLength += WriteField(kFieldTime, header.firstSampleTimeUs, prefix + prefixLength);
  const size_t rest = aSlotMsdu.size - (indexEnd - indexStart);
  if (prefixLength + rest > aOut.size || prefixLength + rest > 0xffff) return Error::kNoBufs;
  std::memcpy(aOut.data, prefix, prefixLength);
  // The frame's own field 1, when carried, is replaced by the prefix's.
  std::memcpy(aOut.data + prefixLength, aSlotMsdu.data, indexStart);
  std::memcpy(aOut.data + prefixLength + indexStart, aSlotMsdu.data + indexEnd, aSlotMsdu.size - indexEnd);
  aLength = static_cast<uint16_t>(prefixLength + rest);
  aHeader = header;
  mNextIndex = header.firstSampleIndex + header.samples;
  mSynced = true;
  return Error::kNone;
}

}  // namespace bsn::mac
