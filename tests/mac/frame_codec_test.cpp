// Frame codec tests: round trips of every example, golden bytes annotated by
// field, and one test per malformation the parser names.
#include <gtest/gtest.h>

#include "bsn/stack/crc16.hpp"
#include "frame_test_util.hpp"

namespace bsn::mac::test {
namespace {

std::vector<uint8_t> WithFcs(std::vector<uint8_t> aBody) {
  const uint16_t fcs = Crc16Itu(aBody.data(), aBody.size());
  aBody.push_back(static_cast<uint8_t>(fcs));
  aBody.push_back(static_cast<uint8_t>(fcs >> 8));
  return aBody;
}

Error Parse(const std::vector<uint8_t>& aBytes, Frame& aFrame) {
  return ParseFrame(ByteView(aBytes.data(), aBytes.size()), aFrame);
}

TEST(FrameCodec, EveryExampleRoundTrips) {
  const std::vector<Example> examples = AllExamples();
  ASSERT_GE(examples.size(), 30u);
  for (const Example& example : examples) {
    SCOPED_TRACE(example.name);
    const std::vector<uint8_t> bytes = Write(example.frame);
    ASSERT_FALSE(bytes.empty());
    EXPECT_EQ(bytes.size(), CalculateFrameLength(example.frame));
    Frame parsed;
    ASSERT_EQ(Parse(bytes, parsed), Error::kNone) << FrameFaultToString(parsed.fault);
    EXPECT_TRUE(parsed.fcsOk);
    EXPECT_EQ(parsed.headerLength, CalculateHeaderLength(example.frame));
    EXPECT_TRUE(FramesEqual(example.frame, parsed));
    EXPECT_EQ(Write(parsed), bytes);
  }
}

// Data frame, 2006, ack request, PAN ID compression, short to short.
TEST(FrameCodec, GoldenDataFrame) {
  const std::vector<uint8_t> bytes = WithFcs(Hex(
      "61 98"   // FC: data, ack request, PAN ID compression; dst short, version 1, src short
      "42"      // sequence
      "cd ab"   // dst PAN 0xabcd
      "00 00"   // dst 0x0000
      "34 12"   // src 0x1234 (src PAN compressed)
      "68 69")); // payload "hi"
  Frame frame;
  ASSERT_EQ(Parse(bytes, frame), Error::kNone);
  EXPECT_TRUE(frame.IsData());
  EXPECT_TRUE(frame.ackRequest);
  EXPECT_TRUE(frame.panIdCompression);
  EXPECT_FALSE(frame.hasSrcPanId);
  EXPECT_EQ(frame.EffectiveSrcPanId(), 0xabcd);
  EXPECT_EQ(frame.version, FrameVersion::k2006);
  EXPECT_EQ(frame.sequence, 0x42);
  EXPECT_EQ(frame.dst, MacAddress::Short(0x0000));
  EXPECT_EQ(frame.src, MacAddress::Short(0x1234));
  ASSERT_EQ(frame.payload.size, 2u);
  EXPECT_EQ(frame.payload[0], 'h');
  EXPECT_EQ(frame.headerLength, 9);
}

// Extended addresses go least significant octet first (7.2.1.4).
TEST(FrameCodec, ExtendedAddressByteOrder) {
  const std::vector<uint8_t> bytes = WithFcs(Hex(
      "41 cc"                     // data, compression, dst ext, version 0, src ext
      "01"                        // sequence
      "ff ff"                     // dst PAN
      "0d 0c 0b 0a 00 4b 12 00"   // dst 00:12:4b:00:0a:0b:0c:0d
      "01 02 03 04 05 06 07 08")); // src 08:07:06:05:04:03:02:01
  Frame frame;
  ASSERT_EQ(Parse(bytes, frame), Error::kNone);
  EXPECT_EQ(frame.version, FrameVersion::k2003);
  EXPECT_EQ(frame.dst.extendedAddress, 0x00124b000a0b0c0dULL);
  EXPECT_EQ(frame.src.extendedAddress, 0x0807060504030201ULL);
}

TEST(FrameCodec, GoldenBeaconWithGtsAndPending) {
  const std::vector<uint8_t> bytes = WithFcs(Hex(
      "00 80"   // beacon, src short, version 0
      "07"      // sequence
      "62 1a"   // src PAN 0x1a62
      "00 00"   // src 0x0000
      "46 db"   // superframe: BO 6, SO 4, final CAP slot 11, BLE, PAN coordinator, association permit
      "81"      // GTS spec: 1 descriptor, permit
      "01"      // directions: descriptor 0 receive-only
      "01 01 2c"  // GTS 0x0101, start slot 12, length 2
      "12"      // pending: 2 short, 1 extended
      "01 02 02 02"            // 0x0201 0x0202
      "04 03 02 01 00 4b 12 00"  // 00:12:4b:00:01:02:03:04
      "aa"));   // beacon payload
  Frame frame;
  ASSERT_EQ(Parse(bytes, frame), Error::kNone);
  ASSERT_TRUE(frame.IsBeacon());
  const BeaconFields& b = frame.beacon;
  EXPECT_EQ(b.superframe.beaconOrder, 6);
  EXPECT_EQ(b.superframe.superframeOrder, 4);
  EXPECT_EQ(b.superframe.finalCapSlot, 11);
  EXPECT_TRUE(b.superframe.batteryLifeExtension);
  EXPECT_TRUE(b.superframe.panCoordinator);
  EXPECT_TRUE(b.superframe.associationPermit);
  EXPECT_TRUE(b.gtsPermit);
  ASSERT_EQ(b.gtsCount, 1);
  EXPECT_EQ(b.gts[0].shortAddress, 0x0101);
  EXPECT_EQ(b.gts[0].startSlot, 12);
  EXPECT_EQ(b.gts[0].length, 2);
  EXPECT_TRUE(b.gts[0].receiveOnly);
  ASSERT_EQ(b.pendingShortCount, 2);
  EXPECT_EQ(b.pendingShort[1], 0x0202);
  ASSERT_EQ(b.pendingExtendedCount, 1);
  EXPECT_EQ(b.pendingExtended[0], 0x00124b0001020304ULL);
  ASSERT_EQ(frame.payload.size, 1u);
  EXPECT_EQ(frame.payload[0], 0xaa);
}

TEST(FrameCodec, GoldenSecuredDataKeySource8) {
  const std::vector<uint8_t> bytes = WithFcs(Hex(
      "69 98 10 cd ab 00 00 34 12"  // data, security, ack req, compression, short/short, v1
      "1d"                          // security control: level 5 (ENC-MIC-32), key id mode 3
      "04 03 02 01"                 // frame counter 0x01020304
      "b8 b7 b6 b5 b4 b3 b2 b1 07"  // key source, key index 7
      "55 66"                       // ciphertext
      "aa bb cc dd"));              // MIC-32
  Frame frame;
  ASSERT_EQ(Parse(bytes, frame), Error::kNone);
  EXPECT_EQ(frame.security.level, SecurityLevel::kEncMic32);
  EXPECT_EQ(frame.security.keyIdMode, KeyIdMode::kSource8);
  EXPECT_EQ(frame.security.frameCounter, 0x01020304u);
  EXPECT_EQ(frame.security.keySource, 0xb1b2b3b4b5b6b7b8ULL);
  EXPECT_EQ(frame.security.keyIndex, 7);
  EXPECT_EQ(frame.headerLength, 9 + 14);
  EXPECT_EQ(frame.payload.size, 2u);
  ASSERT_EQ(frame.mic.size, 4u);
  EXPECT_EQ(frame.mic[0], 0xaa);
  EXPECT_EQ(frame.macPayload.size, 6u);
}

struct FaultCase {
  const char* name;
  std::string hexBody;  // without FCS
  FrameFault fault;
  Error error;
};

TEST(FrameCodec, EachMalformationHasItsReason) {
  const FaultCase cases[] = {
      {"reserved dst mode", "41 04 01 cd ab", FrameFault::kReservedAddressingMode, Error::kParse},
      {"reserved src mode", "01 48 01 cd ab 00 00", FrameFault::kReservedAddressingMode, Error::kParse},
      {"reserved frame type", "04 88 01 cd ab 00 00 01 00", FrameFault::kReservedFrameType, Error::kParse},
      {"reserved frame version", "41 b8 01 cd ab 00 00 01 00", FrameFault::kReservedFrameVersion, Error::kParse},
      {"compression with one address", "41 08 01 cd ab 00 00", FrameFault::kInvalidPanIdCompression, Error::kParse},
      {"address cut", "41 88 01 cd ab 00 00 01", FrameFault::kTruncatedHeader, Error::kTruncated},
      {"no sequence", "41 88", FrameFault::kTooShort, Error::kTruncated},
      {"security header cut", "49 98 01 cd ab 00 00 01 00 0d 01 02", FrameFault::kTruncatedSecurityHeader,
       Error::kTruncated},
      {"mic cut", "49 98 01 cd ab 00 00 01 00 05 01 00 00 00 01 02", FrameFault::kTruncatedMic, Error::kTruncated},
      {"beacon cut", "00 80 01 cd ab 00 00 ff cf", FrameFault::kTruncatedBeacon, Error::kTruncated},
      {"beacon gts list cut", "00 80 01 cd ab 00 00 ff cf 82 00 01 01 2c", FrameFault::kTruncatedBeacon,
       Error::kTruncated},
      {"command without id", "43 88 01 cd ab 00 00 01 00", FrameFault::kTruncatedCommand, Error::kTruncated},
      {"unknown command", "43 88 01 cd ab 00 00 01 00 0a", FrameFault::kUnknownCommand, Error::kParse},
      {"association response cut", "43 cc 01 cd ab 01 02 03 04 05 06 07 08 11 12 13 14 15 16 17 18 02 01 3f",
       FrameFault::kTruncatedCommand, Error::kTruncated},
      {"data request too long", "43 88 01 cd ab 00 00 01 00 04 00", FrameFault::kLengthInconsistent, Error::kParse},
      {"ack with payload", "02 00 01 00", FrameFault::kLengthInconsistent, Error::kParse},
      {"2003 security", "49 88 01 cd ab 00 00 01 00 00", FrameFault::kSecurity2003, Error::kUnsupported},
      {"2015 frame", "41 a8 01 cd ab 00 00 01 00 77", FrameFault::kFrameVersion2015, Error::kUnsupported},
  };
  for (const FaultCase& c : cases) {
    SCOPED_TRACE(c.name);
    Frame frame;
    EXPECT_EQ(Parse(WithFcs(Hex(c.hexBody)), frame), c.error);
    EXPECT_EQ(frame.fault, c.fault) << FrameFaultToString(frame.fault);
  }
}

TEST(FrameCodec, BadFcsIsReportedAfterDecoding) {
  std::vector<uint8_t> bytes = WithFcs(Hex("41 88 42 cd ab 00 00 34 12 68 69"));
  bytes.back() ^= 0x01;
  Frame frame;
  EXPECT_EQ(Parse(bytes, frame), Error::kBadFcs);
  EXPECT_EQ(frame.fault, FrameFault::kBadFcs);
  EXPECT_FALSE(frame.fcsOk);
  EXPECT_EQ(frame.sequence, 0x42);  // the fields are still there to print
  EXPECT_EQ(frame.src, MacAddress::Short(0x1234));
}

// The MAC's path for a frame the radio's hardware CRC passed: the same
// decode for every example, and the CRC really is left to the radio (a
// corrupt FCS it did not see is taken as it says).
TEST(FrameCodec, CheckedFcsParseDecodesTheSameWithoutTheCrc) {
  for (const Example& example : AllExamples()) {
    SCOPED_TRACE(example.name);
    const std::vector<uint8_t> bytes = Write(example.frame);
    Frame full;
    Frame checked;
    ASSERT_EQ(Parse(bytes, full), Error::kNone);
    ASSERT_EQ(ParseFrameWithCheckedFcs(ByteView(bytes.data(), bytes.size()), checked), Error::kNone);
    EXPECT_TRUE(FramesEqual(full, checked));
    EXPECT_EQ(checked.fcs, full.fcs);
    EXPECT_EQ(Write(checked), bytes);
  }
  std::vector<uint8_t> bytes = WithFcs(Hex("41 88 42 cd ab 00 00 34 12 68 69"));
  bytes.back() ^= 0x01;
  Frame frame;
  EXPECT_EQ(ParseFrameWithCheckedFcs(ByteView(bytes.data(), bytes.size()), frame), Error::kNone);
  EXPECT_TRUE(frame.fcsOk);
}

TEST(FrameCodec, TooShortAndTooLong) {
  Frame frame;
  EXPECT_EQ(Parse(Hex("41 88 01"), frame), Error::kTruncated);
  EXPECT_EQ(frame.fault, FrameFault::kTooShort);
  std::vector<uint8_t> big(128, 0);
  EXPECT_EQ(Parse(big, frame), Error::kParse);
  EXPECT_EQ(frame.fault, FrameFault::kTooLong);
}

// 2015 frames: header decoded under the 2015 PAN ID compression table,
// then rejected rather than misread.
TEST(FrameCodec, Version2015HeaderDecodedThenRejected) {
  // dst ext, src ext, compression 1 -> no PAN ID at all (2015 Table 7-2).
  const std::vector<uint8_t> bytes =
      WithFcs(Hex("41 ec 05 0d 0c 0b 0a 00 4b 12 00 01 02 03 04 05 06 07 08 99"));
  Frame frame;
  EXPECT_EQ(Parse(bytes, frame), Error::kUnsupported);
  EXPECT_EQ(frame.fault, FrameFault::kFrameVersion2015);
  EXPECT_EQ(frame.version, FrameVersion::k2015);
  EXPECT_FALSE(frame.hasDstPanId);
  EXPECT_EQ(frame.dst.extendedAddress, 0x00124b000a0b0c0dULL);
  EXPECT_EQ(frame.src.extendedAddress, 0x0807060504030201ULL);
  EXPECT_EQ(frame.macPayload.size, 1u);
  // Sequence number suppression (bit 8) removes the sequence octet.
  const std::vector<uint8_t> suppressed = WithFcs(Hex("41 a9 cd ab 00 00 01 00"));
  EXPECT_EQ(Parse(suppressed, frame), Error::kUnsupported);
  EXPECT_TRUE(frame.sequenceSuppressed);
  EXPECT_EQ(frame.dstPanId, 0xabcd);
  EXPECT_EQ(frame.src, MacAddress::Short(0x0001));
}

TEST(FrameCodec, PanIdCompressionTable2006) {
  struct Row {
    AddressMode dst, src;
    bool comp, valid, dstPan, srcPan;
  };
  const Row rows[] = {
      {AddressMode::kNone, AddressMode::kNone, false, true, false, false},
      {AddressMode::kNone, AddressMode::kNone, true, false, false, false},
      {AddressMode::kShort, AddressMode::kNone, false, true, true, false},
      {AddressMode::kShort, AddressMode::kNone, true, false, false, false},
      {AddressMode::kNone, AddressMode::kExtended, false, true, false, true},
      {AddressMode::kNone, AddressMode::kExtended, true, false, false, false},
      {AddressMode::kShort, AddressMode::kExtended, false, true, true, true},
      {AddressMode::kExtended, AddressMode::kShort, true, true, true, false},
  };
  for (const Row& r : rows) {
    const PanIdPresence p = LookupPanIdPresence(FrameVersion::k2006, r.dst, r.src, r.comp);
    EXPECT_EQ(p.valid, r.valid);
    if (p.valid) {
      EXPECT_EQ(p.dstPanId, r.dstPan);
      EXPECT_EQ(p.srcPanId, r.srcPan);
    }
  }
}

TEST(FrameCodec, WriterFailsCleanlyOver127Octets) {
  uint8_t payload[kMaxPsduLength] = {};
  Frame frame;
  frame.dst = MacAddress::Short(1);
  frame.src = MacAddress::Short(2);
  frame.panIdCompression = true;
  frame.payload = ByteView(payload, 127 - 9 - 2);  // exactly 127 with a 9-octet MHR
  uint8_t buffer[200];
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(writer.WriteUint8(0xee), Error::kNone);  // something the caller wrote before
  ASSERT_EQ(WriteFrame(frame, writer), Error::kNone);
  EXPECT_EQ(writer.Length(), 1u + 127u);
  frame.payload.size += 1;
  writer.Rewind(1);
  EXPECT_EQ(WriteFrame(frame, writer), Error::kNoBufs);
  EXPECT_EQ(writer.Length(), 1u);  // nothing half written
  // A small writer: kNoBufs, untouched.
  frame.payload.size = 10;
  ByteWriter small(buffer, 12);
  EXPECT_EQ(WriteFrame(frame, small), Error::kNoBufs);
  EXPECT_EQ(small.Length(), 0u);
}

TEST(FrameCodec, WriterRejectsInconsistentFrames) {
  Frame frame;
  frame.dst = MacAddress::Short(1);
  frame.panIdCompression = true;  // only one address
  uint8_t buffer[127];
  ByteWriter writer(buffer, sizeof(buffer));
  EXPECT_EQ(WriteFrame(frame, writer), Error::kInvalidArgs);
  frame.panIdCompression = false;
  frame.securityEnabled = true;
  frame.security.level = SecurityLevel::kMic32;  // but no MIC given
  EXPECT_EQ(WriteFrame(frame, writer), Error::kInvalidArgs);
  frame.securityEnabled = false;
  frame.version = FrameVersion::k2015;
  EXPECT_EQ(WriteFrame(frame, writer), Error::kUnsupported);
  EXPECT_EQ(writer.Length(), 0u);
}

TEST(FrameCodec, AckIsFiveOctets) {
  uint8_t buffer[127];
  ByteWriter writer(buffer, sizeof(buffer));
  ASSERT_EQ(WriteAck(0x33, true, writer), Error::kNone);
  ASSERT_EQ(writer.Length(), kAckPsduLength);
  EXPECT_EQ(buffer[0], 0x12);  // ACK, frame pending
  EXPECT_EQ(buffer[1], 0x00);
  EXPECT_EQ(buffer[2], 0x33);
}

TEST(FrameCodec, EveryTruncationOfEveryExampleFailsWithoutMisreading) {
  for (const Example& example : AllExamples()) {
    SCOPED_TRACE(example.name);
    const std::vector<uint8_t> bytes = Write(example.frame);
    const size_t bodyLength = bytes.size() - kFcsLength;
    for (size_t cut = 0; cut < bodyLength; ++cut) {
      // Re-append a valid FCS so the structural checks, not the FCS, are exercised.
      const std::vector<uint8_t> body(bytes.begin(), bytes.begin() + static_cast<long>(cut));
      Frame frame;
      const Error error = Parse(WithFcs(body), frame);
      if (error == Error::kNone) {
        // Only a variable-length tail may be cut and still parse: a data or
        // beacon payload, an encrypted command's private payload, or the
        // optional channel page of a coordinator realignment (7.3.8.6).
        const bool optionalPage = example.frame.IsCommand() && example.frame.command.hasChannelPage &&
                                  frame.IsCommand() && !frame.command.hasChannelPage;
        EXPECT_TRUE(frame.IsData() || frame.IsBeacon() || frame.commandEncrypted || optionalPage);
        if (!optionalPage) {
          EXPECT_LT(frame.payload.size + frame.mic.size, example.frame.payload.size + example.frame.mic.size + 1);
        }
      } else {
        EXPECT_NE(frame.fault, FrameFault::kNone);
      }
    }
  }
}

}  // namespace
}  // namespace bsn::mac::test
