// CRC-16 routines. On the ARM target the FCS uses a 16-entry (nibble)
// table: 32 bytes of flash instead of a byte table's 512 on the MC13224, and
// a quarter of the bitwise loop's steps. Hosts (the simulator, which checks
// the FCS of every frame on the air) slice by 4: four byte tables (2 KB)
// take four octets a step, a third of the byte loop's instructions. All
// give the same CRC.
#include "bsn/stack/crc16.hpp"

#include <array>

namespace bsn {

namespace {

// Reflected form of the ITU-T generator 0x1021.
constexpr uint16_t kItuReflected = 0x8408u;

// Table[i]: the register after shifting the kBits low bits of i through it.
template <int kBits>
constexpr std::array<uint16_t, (1u << kBits)> MakeTable() {
  std::array<uint16_t, (1u << kBits)> table{};
  for (uint16_t i = 0; i < (1u << kBits); ++i) {
    uint16_t crc = i;
    for (int bit = 0; bit < kBits; ++bit) {
      crc = (crc & 1u) ? static_cast<uint16_t>((crc >> 1) ^ kItuReflected) : static_cast<uint16_t>(crc >> 1);
    }
    table[i] = crc;
  }
  return table;
}

#if defined(__arm__) || defined(__thumb__)

constexpr std::array<uint16_t, 16> kNibble = MakeTable<4>();

}  // namespace

uint16_t Crc16Itu(const uint8_t* aData, size_t aLength, uint16_t aCrc) {
  uint16_t crc = aCrc;
  for (size_t i = 0; i < aLength; ++i) {
    // Low nibble first: the bits go LSB first.
    crc = static_cast<uint16_t>((crc >> 4) ^ kNibble[(crc ^ aData[i]) & 0x0Fu]);
    crc = static_cast<uint16_t>((crc >> 4) ^ kNibble[(crc ^ (aData[i] >> 4)) & 0x0Fu]);
  }
  return crc;
}

#else

// kSlices[k][x]: the register after octet x and then k zero octets, from
// zero. The CRC is linear, so four octets fold into four lookups: the
// register's two octets meet the first two data octets, and the last two
// go in alone.
using ByteTable = std::array<uint16_t, 256>;
constexpr std::array<ByteTable, 4> MakeSlices() {
  std::array<ByteTable, 4> slices{};
  slices[0] = MakeTable<8>();
  for (size_t k = 1; k < slices.size(); ++k) {
    for (size_t x = 0; x < 256; ++x) {
      const uint16_t previous = slices[k - 1][x];
      slices[k][x] = static_cast<uint16_t>((previous >> 8) ^ slices[0][previous & 0xFFu]);
    }
  }
  return slices;
}
constexpr std::array<ByteTable, 4> kSlices = MakeSlices();

}  // namespace

uint16_t Crc16Itu(const uint8_t* aData, size_t aLength, uint16_t aCrc) {
  uint16_t crc = aCrc;
  size_t i = 0;
  for (; i + 4 <= aLength; i += 4) {
    crc = static_cast<uint16_t>(kSlices[3][(crc ^ aData[i]) & 0xFFu] ^ kSlices[2][((crc >> 8) ^ aData[i + 1]) & 0xFFu] ^
                                kSlices[1][aData[i + 2]] ^ kSlices[0][aData[i + 3]]);
  }
  for (; i < aLength; ++i) {
    crc = static_cast<uint16_t>((crc >> 8) ^ kSlices[0][(crc ^ aData[i]) & 0xFFu]);
  }
  return crc;
}

#endif

uint16_t Crc16CcittFalse(const uint8_t* aData, size_t aLength, uint16_t aCrc) {
  uint16_t crc = aCrc;
  for (size_t i = 0; i < aLength; ++i) {
    crc ^= static_cast<uint16_t>(aData[i] << 8);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 0x8000u) ? static_cast<uint16_t>((crc << 1) ^ 0x1021u) : static_cast<uint16_t>(crc << 1);
    }
  }
  return crc;
}

}  // namespace bsn
