// The APS commands of admission through a router (ZigBee 05-3474 4.4.9.3
// Update-Device, 4.4.9.4 Remove-Device, 4.4.9.8 Tunnel): the octets on the
// wire as the spec lays them out (APS frame control 0x01: command frame,
// unicast, no APS security; then the APS counter, the command identifier
// and the fields, addresses least significant octet first), parse of what
// we write, and the malformed cases the trust centre and routers meet.
#include <gtest/gtest.h>

#include <vector>

#include "bsn/coordinator/trust_centre_frames.hpp"
#include "bsn/crypto/software_aes_engine.hpp"

namespace bsn::coordinator::test {
namespace {

constexpr uint64_t kDevice = 0x00124b0000a10001ULL;

std::vector<uint8_t> Bytes(const ByteWriter& aWriter) {
  return std::vector<uint8_t>(aWriter.Written().data, aWriter.Written().data + aWriter.Length());
}

TEST(TrustCentreFramesTest, UpdateDeviceOctetsAndParse) {
  uint8_t buffer[kUpdateDeviceFrameLength] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  UpdateDevice update;
  update.deviceIeee = kDevice;
  update.deviceShort = 0x0237;
  update.status = UpdateDeviceStatus::kUnsecuredJoin;
  ASSERT_EQ(WriteUpdateDeviceFrame(update, 0x42, writer), Error::kNone);
  const std::vector<uint8_t> expected = {0x01, 0x42, 0x06, 0x01, 0x00, 0xa1, 0x00, 0x00,
                                         0x4b, 0x12, 0x00, 0x37, 0x02, 0x01};
  EXPECT_EQ(Bytes(writer), expected);
  UpdateDevice parsed;
  ASSERT_EQ(ParseUpdateDeviceFrame(writer.Written(), parsed), Error::kNone);
  EXPECT_EQ(parsed.deviceIeee, kDevice);
  EXPECT_EQ(parsed.deviceShort, 0x0237);
  EXPECT_EQ(parsed.status, UpdateDeviceStatus::kUnsecuredJoin);
  // One octet short, one too many, a reserved status.
  EXPECT_NE(ParseUpdateDeviceFrame(ByteView(buffer, sizeof(buffer) - 1), parsed), Error::kNone);
  std::vector<uint8_t> longer = expected;
  longer.push_back(0);
  EXPECT_EQ(ParseUpdateDeviceFrame(ByteView(longer.data(), longer.size()), parsed), Error::kParse);
  std::vector<uint8_t> reserved = expected;
  reserved.back() = 0x04;
  EXPECT_EQ(ParseUpdateDeviceFrame(ByteView(reserved.data(), reserved.size()), parsed), Error::kParse);
  // Another command, or APS-secured: not an Update-Device for us.
  std::vector<uint8_t> other = expected;
  other[2] = 0x07;
  EXPECT_EQ(ParseUpdateDeviceFrame(ByteView(other.data(), other.size()), parsed), Error::kNotFound);
  std::vector<uint8_t> secured = expected;
  secured[0] |= 0x20;
  EXPECT_EQ(ParseUpdateDeviceFrame(ByteView(secured.data(), secured.size()), parsed), Error::kNotFound);
}

TEST(TrustCentreFramesTest, RemoveDeviceOctetsAndParse) {
  uint8_t buffer[kRemoveDeviceFrameLength] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteRemoveDeviceFrame(kDevice, 7, writer), Error::kNone);
  const std::vector<uint8_t> expected = {0x01, 0x07, 0x07, 0x01, 0x00, 0xa1, 0x00, 0x00, 0x4b, 0x12, 0x00};
  EXPECT_EQ(Bytes(writer), expected);
  uint64_t target = 0;
  ASSERT_EQ(ParseRemoveDeviceFrame(writer.Written(), target), Error::kNone);
  EXPECT_EQ(target, kDevice);
  EXPECT_NE(ParseRemoveDeviceFrame(ByteView(buffer, sizeof(buffer) - 1), target), Error::kNone);
  UpdateDevice update;
  EXPECT_EQ(ParseUpdateDeviceFrame(writer.Written(), update), Error::kNotFound);
}

TEST(TrustCentreFramesTest, TunnelCarriesTheSecuredTransportKeyUnchanged) {
  crypto::SoftwareAesEngine aes;
  uint8_t ktk[16];
  for (uint8_t i = 0; i < 16; ++i) ktk[i] = i;
  TransportKey key;
  for (uint8_t i = 0; i < 16; ++i) key.key[i] = static_cast<uint8_t>(0xa0 + i);
  key.destinationIeee = kDevice;
  key.sourceIeee = 0x00124b0000c0ffeeULL;
  uint8_t inner[kSecuredTransportKeyFrameLength] = {};
  ByteWriter innerWriter(inner, sizeof(inner));
  ASSERT_EQ(WriteSecuredTransportKeyFrame(aes, ktk, key, 0x11, 0x01020304, innerWriter), Error::kNone);
  uint8_t buffer[kTunnelledTransportKeyFrameLength] = {};
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteTunnelFrame(kDevice, innerWriter.Written(), 0x22, writer), Error::kNone);
  ASSERT_EQ(writer.Length(), kTunnelledTransportKeyFrameLength);  // 65 octets
  const std::vector<uint8_t> header = {0x01, 0x22, 0x0e, 0x01, 0x00, 0xa1, 0x00, 0x00, 0x4b, 0x12, 0x00};
  EXPECT_EQ(std::vector<uint8_t>(buffer, buffer + header.size()), header);
  uint64_t destination = 0;
  ByteView tunneled;
  ASSERT_EQ(ParseTunnelFrame(writer.Written(), destination, tunneled), Error::kNone);
  EXPECT_EQ(destination, kDevice);
  ASSERT_EQ(tunneled.size, innerWriter.Length());
  EXPECT_EQ(std::vector<uint8_t>(tunneled.data, tunneled.data + tunneled.size),
            std::vector<uint8_t>(inner, inner + innerWriter.Length()));
  // The child (and only it) reads the key out of the relayed inner frame.
  TransportKey out;
  uint32_t counter = 0;
  ASSERT_EQ(ParseSecuredTransportKeyFrame(aes, ktk, tunneled, out, counter), Error::kNone);
  EXPECT_EQ(out.key[0], 0xa0);
  EXPECT_EQ(counter, 0x01020304u);
  uint8_t otherKtk[16] = {};
  EXPECT_EQ(ParseSecuredTransportKeyFrame(aes, otherKtk, tunneled, out, counter), Error::kSecurity);
  // Nothing tunneled; too much to tunnel.
  EXPECT_EQ(ParseTunnelFrame(ByteView(buffer, header.size()), destination, tunneled), Error::kParse);
  uint8_t big[kSecuredTransportKeyFrameLength + 1] = {};
  ByteWriter bigWriter(buffer, sizeof(buffer));
  EXPECT_EQ(WriteTunnelFrame(kDevice, ByteView(big, sizeof(big)), 0, bigWriter), Error::kInvalidArgs);
}

}  // namespace
}  // namespace bsn::coordinator::test
