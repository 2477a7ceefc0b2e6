// The frames of a network-key rotation against values computed outside
// this project: the key-transport key (ZigBee 05-3474 4.5.3: keyed hash
// B.1.4 of the link key over 0x00) and an APS-secured Transport-Key
// (4.4.1.1, auxiliary header 4.5.1, nonce 4.5.2.2) were computed with
// python3-cryptography's AES and AES-CCM (tag length 4), the keyed hash
// implementation first checked against the spec's C.6.1 vector
// (key 40..4F, message C0 -> 4512807B F94CB340 0F0E2C25 FB76E999).
#include <gtest/gtest.h>

#include <cstring>

#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/crypto/software_aes_engine.hpp"

namespace bsn::coordinator::test {
namespace {

// The link key of the published example install code (key_transport_test).
constexpr uint8_t kLinkKey[16] = {0x66, 0xb6, 0x90, 0x09, 0x81, 0xe1, 0xee, 0x3c,
                                  0xa4, 0x20, 0x6b, 0x6b, 0x86, 0x1c, 0x02, 0xbb};
constexpr uint8_t kKeyTransportKey[16] = {0x3c, 0x6c, 0xca, 0x89, 0x77, 0xeb, 0x18, 0x9e,
                                          0xfd, 0x16, 0x14, 0xc3, 0xe7, 0xf7, 0x59, 0x89};

// Key-transport key 00..0f, key a0..af, sequence 1, to 00124b0000a10001
// from 00124b0000c0ffee, APS counter 0x42, frame counter 0x01020304.
constexpr uint8_t kSecuredFrame[] = {
    0x21, 0x42, 0x35, 0x04, 0x03, 0x02, 0x01, 0xee, 0xff, 0xc0, 0x00, 0x00, 0x4b, 0x12, 0x00, 0x4a, 0x6f, 0x5f,
    0x27, 0x99, 0xce, 0x04, 0x91, 0x83, 0xeb, 0x66, 0xea, 0x0b, 0xbb, 0xea, 0x20, 0xa7, 0xd0, 0x56, 0x8d, 0x2d,
    0xc0, 0xe1, 0x7e, 0x69, 0xef, 0x7a, 0x63, 0xd2, 0x3c, 0xd6, 0x7c, 0xb3, 0xb4, 0xa0, 0xba, 0x9c, 0xa1, 0xb8};

TransportKey ExampleKey() {
  TransportKey key;
  for (uint8_t i = 0; i < 16; ++i) key.key[i] = static_cast<uint8_t>(0xa0 + i);
  key.sequenceNumber = 1;
  key.destinationIeee = 0x00124b0000a10001ULL;
  key.sourceIeee = 0x00124b0000c0ffeeULL;
  return key;
}

void Counting(uint8_t aOut[16]) {
  for (uint8_t i = 0; i < 16; ++i) aOut[i] = i;
}

TEST(KeyRotationFramesTest, KeyTransportKeyIsTheKeyedHashOfTheLinkKeyOverZero) {
  crypto::SoftwareAesEngine aes;
  uint8_t key[16] = {};
  ASSERT_EQ(DeriveKeyTransportKey(aes, kLinkKey, key), Error::kNone);
  EXPECT_EQ(std::memcmp(key, kKeyTransportKey, sizeof(key)), 0);
}

TEST(KeyRotationFramesTest, SecuredTransportKeyMatchesAesCcmAndNeverCarriesTheKeyInClear) {
  crypto::SoftwareAesEngine aes;
  uint8_t ktk[16];
  Counting(ktk);
  uint8_t buffer[kSecuredTransportKeyFrameLength + 4] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteSecuredTransportKeyFrame(aes, ktk, ExampleKey(), 0x42, 0x01020304, writer), Error::kNone);
  ASSERT_EQ(writer.Length(), sizeof(kSecuredFrame));
  ASSERT_EQ(writer.Length(), kSecuredTransportKeyFrameLength);
  EXPECT_EQ(std::memcmp(buffer, kSecuredFrame, sizeof(kSecuredFrame)), 0);
  const TransportKey expected = ExampleKey();
  for (size_t i = 0; i + 4 <= writer.Length(); ++i) {
    EXPECT_NE(std::memcmp(buffer + i, expected.key, 4), 0) << "key octets in clear at " << i;
  }

  TransportKey parsed;
  uint32_t counter = 0;
  ASSERT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, ByteView(kSecuredFrame, sizeof(kSecuredFrame)), parsed, counter),
            Error::kNone);
  EXPECT_EQ(std::memcmp(parsed.key, expected.key, 16), 0);
  EXPECT_EQ(parsed.sequenceNumber, 1);
  EXPECT_EQ(parsed.destinationIeee, expected.destinationIeee);
  EXPECT_EQ(parsed.sourceIeee, expected.sourceIeee);
  EXPECT_EQ(counter, 0x01020304u);
}

TEST(KeyRotationFramesTest, WrongKeyTamperingAndMalformedFramesAreRefused) {
  crypto::SoftwareAesEngine aes;
  uint8_t ktk[16];
  Counting(ktk);
  TransportKey parsed;
  uint32_t counter = 0;
  uint8_t frame[sizeof(kSecuredFrame) + 1];
  std::memcpy(frame, kSecuredFrame, sizeof(kSecuredFrame));
  // Another node's key-transport key (a removed node knows only its own).
  ASSERT_EQ(ParseSecuredTransportKeyFrame(aes, kKeyTransportKey, ByteView(frame, sizeof(kSecuredFrame)), parsed,
                                          counter),
            Error::kSecurity);
  // Every octet after the frame control, flipped, fails (MIC or layout).
  for (size_t i = 1; i < sizeof(kSecuredFrame); ++i) {
    frame[i] ^= 0x01;
    EXPECT_NE(ParseSecuredTransportKeyFrame(aes, ktk, ByteView(frame, sizeof(kSecuredFrame)), parsed, counter),
              Error::kNone)
        << "octet " << i;
    frame[i] ^= 0x01;
  }
  EXPECT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, ByteView(frame, sizeof(kSecuredFrame) - 1), parsed, counter),
            Error::kParse);
  frame[sizeof(kSecuredFrame)] = 0;
  EXPECT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, ByteView(frame, sizeof(kSecuredFrame) + 1), parsed, counter),
            Error::kParse);
  // Not APS-secured commands: passed on.
  uint8_t plain[kTransportKeyFrameLength];
  ByteWriter writer(plain, sizeof(plain));
  ASSERT_EQ(WriteTransportKeyFrame(ExampleKey(), 1, writer), Error::kNone);
  EXPECT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, writer.Written(), parsed, counter), Error::kNotFound);
  const uint8_t data[] = {0x40, 0x01, 0x01, 0x00, 0x34, 0x12, 0x01, 0x07, 0xaa};
  EXPECT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, ByteView(data, sizeof(data)), parsed, counter), Error::kNotFound);
  // And the secured one is not an unsecured Transport-Key either.
  EXPECT_EQ(ParseTransportKeyFrame(ByteView(kSecuredFrame, sizeof(kSecuredFrame)), parsed), Error::kNotFound);
}

TEST(KeyRotationFramesTest, SwitchKeyIsCommandNineWithTheSequenceNumber) {
  uint8_t buffer[8] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteSwitchKeyFrame(7, 0x10, writer), Error::kNone);
  ASSERT_EQ(writer.Length(), kSwitchKeyFrameLength);
  // APS frame control: command, unicast, no security; counter; 0x09; sequence.
  const uint8_t expected[] = {0x01, 0x10, 0x09, 0x07};
  EXPECT_EQ(std::memcmp(buffer, expected, sizeof(expected)), 0);
  uint8_t sequence = 0;
  ASSERT_EQ(ParseSwitchKeyFrame(writer.Written(), sequence), Error::kNone);
  EXPECT_EQ(sequence, 7);
  EXPECT_EQ(ParseSwitchKeyFrame(ByteView(buffer, 3), sequence), Error::kParse);
  const uint8_t other[] = {0x01, 0x10, 0x05, 0x01};
  EXPECT_EQ(ParseSwitchKeyFrame(ByteView(other, sizeof(other)), sequence), Error::kNotFound);
}

}  // namespace
}  // namespace bsn::coordinator::test
