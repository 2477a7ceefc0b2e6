// Internal: protobuf varint arithmetic for the size models of the batch
// messages (messages.cpp, delta_batch.cpp).
#pragma once

#include <cstddef>
#include <cstdint>

namespace bsn {
namespace app {

// Octets of a varint holding aValue (protobuf encoding).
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

}  // namespace app
}  // namespace bsn
