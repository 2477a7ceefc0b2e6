// CRC check values from the reveng CRC catalogue ("Catalogue of parametrised
// CRC algorithms", G. Ewing): CRC-16/KERMIT check=0x2189, CRC-16/IBM-3740
// (CCITT-FALSE) check=0x29b1, both over ASCII "123456789".
#include <gtest/gtest.h>

#include <cstring>

#include "bsn/stack/crc16.hpp"

namespace bsn {
namespace {

const uint8_t kCheckInput[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

TEST(Crc16, KermitCheckValue) { EXPECT_EQ(Crc16Itu(kCheckInput, sizeof(kCheckInput)), 0x2189); }

TEST(Crc16, CcittFalseCheckValue) { EXPECT_EQ(Crc16CcittFalse(kCheckInput, sizeof(kCheckInput)), 0x29b1); }

// 802.15.4-2006 7.2.1.9: the FCS is appended LSB first, so running the same
// CRC over frame plus FCS leaves a zero register (the receiver's check).
TEST(Crc16, Ieee802154AckExample) {
  const uint8_t ack[] = {0x02, 0x00, 0x56};
  const uint16_t fcs = Crc16Itu(ack, sizeof(ack));
  // Appending the FCS LSB first gives a residue of zero over the whole frame.
  const uint8_t withFcs[] = {0x02, 0x00, 0x56, static_cast<uint8_t>(fcs), static_cast<uint8_t>(fcs >> 8)};
  EXPECT_EQ(Crc16Itu(withFcs, sizeof(withFcs)), 0x0000);
}

TEST(Crc16, IncrementalEqualsWhole) {
  const uint16_t part = Crc16Itu(kCheckInput, 4);
  EXPECT_EQ(Crc16Itu(kCheckInput + 4, 5, part), 0x2189);
}

// The sliced (host) and nibble (ARM) loops against the definition, one bit
// at a time (reflected 0x1021), for every length a PSDU can have and every
// split of the head into aligned and unaligned octets.
uint16_t BitwiseKermit(const uint8_t* aData, size_t aLength, uint16_t aCrc) {
  for (size_t i = 0; i < aLength; ++i) {
    aCrc ^= aData[i];
    for (int bit = 0; bit < 8; ++bit) aCrc = (aCrc & 1u) ? static_cast<uint16_t>((aCrc >> 1) ^ 0x8408u) : aCrc >> 1;
  }
  return aCrc;
}

TEST(Crc16, EveryLengthMatchesTheBitwiseDefinition) {
  uint8_t data[131];
  uint32_t state = 0x12345678u;
  for (uint8_t& octet : data) {
    state = state * 1664525u + 1013904223u;
    octet = static_cast<uint8_t>(state >> 24);
  }
  for (size_t offset = 0; offset < 4; ++offset) {
    for (size_t length = 0; offset + length <= sizeof(data); ++length) {
      ASSERT_EQ(Crc16Itu(data + offset, length), BitwiseKermit(data + offset, length, 0)) << offset << "+" << length;
      ASSERT_EQ(Crc16Itu(data + offset, length, 0xbeef), BitwiseKermit(data + offset, length, 0xbeef));
    }
  }
}

}  // namespace
}  // namespace bsn
