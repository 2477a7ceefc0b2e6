// Protobuf wire-format arithmetic for code that writes or scans a message
// by hand instead of through nanopb: the BSN slot-form batch, written on
// the node (app_profile) and rebuilt on the coordinator inside the MAC
// (mac802154), which has no protobuf library. Varints of up to 32 bits.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/stack/bytes.hpp"

namespace bsn {
namespace wire {

constexpr uint32_t kWireVarint = 0;
constexpr uint32_t kWireLength = 2;  // length-delimited: bytes, messages, packed repeated fields
// The longest varint of a uint32, and of a tag plus such a varint.
constexpr size_t kMaxVarint32 = 5;

constexpr size_t VarintLength(uint64_t aValue) {
  size_t length = 1;
  while (aValue >= 0x80) {
    aValue >>= 7;
    ++length;
  }
  return length;
}

// sint32's zig-zag mapping: 0, -1, 1, -2 ... to 0, 1, 2, 3 ...
constexpr uint32_t ZigZag(int32_t aValue) {
  return (static_cast<uint32_t>(aValue) << 1) ^ static_cast<uint32_t>(aValue >> 31);
}

constexpr uint32_t Tag(uint32_t aField, uint32_t aWireType) { return aField << 3 | aWireType; }

// Writes the minimal varint of aValue at aOut (room for kMaxVarint32).
inline size_t WriteVarint(uint32_t aValue, uint8_t* aOut) {
  size_t n = 0;
  while (aValue >= 0x80) {
    aOut[n++] = static_cast<uint8_t>(aValue | 0x80);
    aValue >>= 7;
  }
  aOut[n++] = static_cast<uint8_t>(aValue);
  return n;
}

// A uint32 field as proto3 writes it: nothing when 0.
constexpr size_t Uint32FieldLength(uint32_t aField, uint32_t aValue) {
  return aValue == 0 ? 0 : VarintLength(Tag(aField, kWireVarint)) + VarintLength(aValue);
}
inline size_t WriteUint32Field(uint32_t aField, uint32_t aValue, uint8_t* aOut) {
  if (aValue == 0) return 0;
  const size_t n = WriteVarint(Tag(aField, kWireVarint), aOut);
  return n + WriteVarint(aValue, aOut + n);
}

// Reads a varint of at most 32 bits at aOffset (advanced past it); false
// if it is cut short or longer than 5 octets.
inline bool ReadVarint(ByteView aIn, size_t& aOffset, uint32_t& aValue) {
  aValue = 0;
  for (uint8_t shift = 0; shift < 35; shift = static_cast<uint8_t>(shift + 7)) {
    if (aOffset >= aIn.size) return false;
    const uint8_t octet = aIn.data[aOffset++];
    aValue |= static_cast<uint32_t>(octet & 0x7f) << shift;
    if ((octet & 0x80) == 0) return true;
  }
  return false;
}

}  // namespace wire
}  // namespace bsn
