// Admission pieces checked against published values: the ZigBee install
// code CRC (CRC-16/X-25) and link key derivation (AES-MMO of the install
// code with its CRC) with the well-known example install code
// 83FE D340 7A93 9723 A5C6 39B2 6916 D505 C3B5 -> link key
// 66B6 9009 81E1 EE3C A420 6B6B 861C 02BB; the APS Transport-Key command
// layout of ZigBee 05-3474 4.4.9.2 (Figure 4-8 standard network key).
#include <gtest/gtest.h>

#include <vector>

#include "bsn/coordinator/key_transport.hpp"
#include "bsn/crypto/software_aes_engine.hpp"

namespace bsn::coordinator::test {
namespace {

constexpr uint8_t kInstallCode[kInstallCodeLength] = {0x83, 0xfe, 0xd3, 0x40, 0x7a, 0x93, 0x97, 0x23, 0xa5,
                                                      0xc6, 0x39, 0xb2, 0x69, 0x16, 0xd5, 0x05, 0xc3, 0xb5};
constexpr uint8_t kLinkKey[16] = {0x66, 0xb6, 0x90, 0x09, 0x81, 0xe1, 0xee, 0x3c,
                                  0xa4, 0x20, 0x6b, 0x6b, 0x86, 0x1c, 0x02, 0xbb};

TEST(InstallCodeTest, CrcIsX25StoredLeastSignificantOctetFirst) {
  EXPECT_EQ(CalculateInstallCodeCrc(ByteView(kInstallCode, 16)), 0xb5c3);
  // CRC-16/X-25 check value ("123456789").
  const uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(CalculateInstallCodeCrc(ByteView(check, sizeof(check))), 0x906e);
}

TEST(InstallCodeTest, LinkKeyIsTheAesMmoHashOfTheCodeWithItsCrc) {
  crypto::SoftwareAesEngine aes;
  uint8_t key[16] = {};
  ASSERT_EQ(DeriveLinkKey(aes, ByteView(kInstallCode, sizeof(kInstallCode)), key), Error::kNone);
  EXPECT_EQ(std::vector<uint8_t>(key, key + 16), std::vector<uint8_t>(kLinkKey, kLinkKey + 16));
}

TEST(InstallCodeTest, BadCrcOrLengthIsRefused) {
  crypto::SoftwareAesEngine aes;
  uint8_t key[16] = {};
  uint8_t code[kInstallCodeLength];
  for (size_t i = 0; i < sizeof(code); ++i) {
    std::copy(kInstallCode, kInstallCode + sizeof(code), code);
    code[i] ^= 0x01;  // Any single bit, code or CRC.
    EXPECT_EQ(DeriveLinkKey(aes, ByteView(code, sizeof(code)), key), Error::kInvalidArgs) << i;
  }
  EXPECT_EQ(DeriveLinkKey(aes, ByteView(kInstallCode, 16), key), Error::kInvalidArgs);
}

TEST(InstallCodeTest, TheShorterZigbeeLengthsAreAccepted) {
  crypto::SoftwareAesEngine aes;
  uint8_t key[16] = {};
  for (size_t length : {6u, 8u, 12u}) {
    uint8_t code[14] = {};
    std::copy(kInstallCode, kInstallCode + length, code);
    const uint16_t crc = CalculateInstallCodeCrc(ByteView(code, length));
    code[length] = static_cast<uint8_t>(crc);
    code[length + 1] = static_cast<uint8_t>(crc >> 8);
    EXPECT_EQ(DeriveLinkKey(aes, ByteView(code, length + 2), key), Error::kNone) << length;
    code[length] ^= 1;
    EXPECT_EQ(DeriveLinkKey(aes, ByteView(code, length + 2), key), Error::kInvalidArgs) << length;
  }
  for (size_t length : {5u, 9u, 11u, 17u, 19u}) EXPECT_FALSE(IsInstallCodeLength(length)) << length;
}

TEST(TransportKeyTest, WritesTheZigbeeLayoutAndParsesItBack) {
  TransportKey key;
  for (size_t i = 0; i < 16; ++i) key.key[i] = static_cast<uint8_t>(0xa0 + i);
  key.sequenceNumber = 1;
  key.destinationIeee = 0x00124b0000a10001ULL;
  key.sourceIeee = 0x00124b0000c0ffeeULL;
  uint8_t buffer[64] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteTransportKeyFrame(key, 0x42, writer), Error::kNone);
  ASSERT_EQ(writer.Length(), kTransportKeyFrameLength);
  // APS frame control: command frame, unicast, no security, no ack; counter.
  EXPECT_EQ(buffer[0], 0x01);
  EXPECT_EQ(buffer[1], 0x42);
  EXPECT_EQ(buffer[2], kApsCommandTransportKey);
  EXPECT_EQ(buffer[3], kKeyTypeStandardNetworkKey);
  EXPECT_EQ(buffer[4], 0xa0);
  EXPECT_EQ(buffer[19], 0xaf);
  EXPECT_EQ(buffer[20], 1);                          // Key sequence number.
  EXPECT_EQ(buffer[21], 0x01);                       // Destination, least significant octet first.
  EXPECT_EQ(buffer[28], 0x00);
  EXPECT_EQ(buffer[29], 0xee);                       // Source.
  TransportKey parsed;
  ASSERT_EQ(ParseTransportKeyFrame(writer.Written(), parsed), Error::kNone);
  EXPECT_EQ(std::vector<uint8_t>(parsed.key, parsed.key + 16), std::vector<uint8_t>(key.key, key.key + 16));
  EXPECT_EQ(parsed.sequenceNumber, 1);
  EXPECT_EQ(parsed.destinationIeee, key.destinationIeee);
  EXPECT_EQ(parsed.sourceIeee, key.sourceIeee);

  // Truncated, another key type, trailing octets: refused.
  EXPECT_NE(ParseTransportKeyFrame(ByteView(buffer, writer.Length() - 1), parsed), Error::kNone);
  buffer[3] = 0x04;  // Trust-center link key.
  EXPECT_EQ(ParseTransportKeyFrame(writer.Written(), parsed), Error::kParse);
  buffer[3] = kKeyTypeStandardNetworkKey;
  EXPECT_EQ(ParseTransportKeyFrame(ByteView(buffer, writer.Length() + 1), parsed), Error::kParse);
  // Not a Transport-Key: an APS data frame, another command.
  const uint8_t data[] = {0x40, 0x01, 0x01, 0x00, 0x34, 0x12, 0x01, 0x07, 0xaa};
  EXPECT_EQ(ParseTransportKeyFrame(ByteView(data, sizeof(data)), parsed), Error::kNotFound);
  buffer[2] = 0x07;  // Remove-Device.
  EXPECT_EQ(ParseTransportKeyFrame(writer.Written(), parsed), Error::kNotFound);
}

}  // namespace
}  // namespace bsn::coordinator::test
