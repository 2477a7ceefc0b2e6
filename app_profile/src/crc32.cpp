// CRC-32/ISO-HDLC, slicing-by-4: four 256-entry tables (4 KiB of const data,
// in flash on the coordinator) let the loop fold four octets per step, about
// five times fewer instructions than the 4-bit table this replaced; the
// host decoder runs it over every record.
#include "crc32.hpp"

namespace bsn {
namespace app {

namespace {

constexpr uint32_t kReflectedPolynomial = 0xEDB88320;

struct Tables {
  uint32_t t[4][256];
};

// t[0][n] is the reflected CRC of the octet n; t[k][n] that of n followed
// by k zero octets.
constexpr Tables MakeTables() {
  Tables tables{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t crc = n;
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1) ? (crc >> 1) ^ kReflectedPolynomial : crc >> 1;
    }
    tables.t[0][n] = crc;
  }
  for (uint32_t n = 0; n < 256; ++n) {
    for (int k = 1; k < 4; ++k) {
      const uint32_t previous = tables.t[k - 1][n];
      tables.t[k][n] = (previous >> 8) ^ tables.t[0][previous & 0xFF];
    }
  }
  return tables;
}

constexpr Tables kTables = MakeTables();
static_assert(kTables.t[0][1] == 0x77073096, "first entry of the standard CRC-32 table");
static_assert(kTables.t[0][255] == 0x2D02EF8D, "last entry of the standard CRC-32 table");

}  // namespace

uint32_t Crc32IsoHdlc(const uint8_t* aData, size_t aLength, uint32_t aCrc) {
  uint32_t crc = ~aCrc;
  const auto& t = kTables.t;
  while (aLength >= 4) {
    crc ^= static_cast<uint32_t>(aData[0]) | (static_cast<uint32_t>(aData[1]) << 8) |
           (static_cast<uint32_t>(aData[2]) << 16) | (static_cast<uint32_t>(aData[3]) << 24);
    crc = t[3][crc & 0xFF] ^ t[2][(crc >> 8) & 0xFF] ^ t[1][(crc >> 16) & 0xFF] ^ t[0][crc >> 24];
    aData += 4;
    aLength -= 4;
  }
  while (aLength-- > 0) {
    crc = (crc >> 8) ^ t[0][(crc ^ *aData++) & 0xFF];
  }
  return ~crc;
}

}  // namespace app
}  // namespace bsn
