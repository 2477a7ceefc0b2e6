// CRC-16 routines. The FCS uses a 16-entry (nibble) table: 32 bytes of
// flash instead of a byte table's 512 on the MC13224, and a quarter of the
// bitwise loop's steps, which the simulator feels (every receiver checks
// the FCS of every frame it hears).
#include "bsn/stack/crc16.hpp"

#include <array>

namespace bsn {

namespace {

// Reflected form of the ITU-T generator 0x1021.
constexpr uint16_t kItuReflected = 0x8408u;

// kNibble[i]: the register after shifting the 4 bits of i through it.
constexpr std::array<uint16_t, 16> MakeNibbleTable() {
  std::array<uint16_t, 16> table{};
  for (uint16_t i = 0; i < 16; ++i) {
    uint16_t crc = i;
    for (int bit = 0; bit < 4; ++bit) {
      crc = (crc & 1u) ? static_cast<uint16_t>((crc >> 1) ^ kItuReflected) : static_cast<uint16_t>(crc >> 1);
    }
    table[i] = crc;
  }
  return table;
}

constexpr std::array<uint16_t, 16> kNibble = MakeNibbleTable();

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
