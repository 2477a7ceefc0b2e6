// ParseFrame: PSDU bytes into a Frame, checking each length before reading
// and naming the first fault it meets (802.15.4-2006 7.2).
#include "bsn/mac/frame.hpp"
#include "bsn/stack/byte_reader.hpp"
#include "bsn/stack/crc16.hpp"

namespace bsn::mac {

namespace {

// Frame control bit positions (Figure 42; 2015 Figure 7-2 for bits 8-9).
constexpr uint16_t kFcTypeMask = 0x0007;
constexpr uint16_t kFcSecurity = 1u << 3;
constexpr uint16_t kFcPending = 1u << 4;
constexpr uint16_t kFcAckRequest = 1u << 5;
constexpr uint16_t kFcPanIdCompression = 1u << 6;
constexpr uint16_t kFcSeqSuppression = 1u << 8;  // 2015 only
constexpr uint16_t kFcIePresent = 1u << 9;       // 2015 only
constexpr int kFcDstModeShift = 10;
constexpr int kFcVersionShift = 12;
constexpr int kFcSrcModeShift = 14;
constexpr uint8_t kReservedAddressMode = 1;

Error ReadAddress(ByteReader& aReader, AddressMode aMode, MacAddress& aAddress) {
  aAddress.mode = aMode;
  if (aMode == AddressMode::kShort) return aReader.ReadUint16Le(aAddress.shortAddress);
  if (aMode == AddressMode::kExtended) return aReader.ReadUint64Le(aAddress.extendedAddress);
  return Error::kNone;
}

FrameFault ParseFrameControl(ByteReader& aReader, Frame& aFrame) {
  uint16_t fc = 0;
  if (aReader.ReadUint16Le(fc) != Error::kNone) return FrameFault::kTooShort;
  aFrame.type = static_cast<uint8_t>(fc & kFcTypeMask);
  aFrame.securityEnabled = fc & kFcSecurity;
  aFrame.framePending = fc & kFcPending;
  aFrame.ackRequest = fc & kFcAckRequest;
  aFrame.panIdCompression = fc & kFcPanIdCompression;
  const uint8_t version = (fc >> kFcVersionShift) & 0x3;
  const uint8_t dstMode = (fc >> kFcDstModeShift) & 0x3;
  const uint8_t srcMode = (fc >> kFcSrcModeShift) & 0x3;
  aFrame.version = static_cast<FrameVersion>(version);
  aFrame.dst.mode = static_cast<AddressMode>(dstMode);
  aFrame.src.mode = static_cast<AddressMode>(srcMode);
  if (aFrame.version == FrameVersion::k2015) {
    aFrame.sequenceSuppressed = fc & kFcSeqSuppression;
    aFrame.iePresent = fc & kFcIePresent;
  }
  aFrame.progress = ParseProgress::kFrameControl;
  if (version > static_cast<uint8_t>(FrameVersion::k2015)) return FrameFault::kReservedFrameVersion;
  if (aFrame.version != FrameVersion::k2015 && aFrame.type > static_cast<uint8_t>(FrameType::kCommand)) {
    return FrameFault::kReservedFrameType;
  }
  if (dstMode == kReservedAddressMode || srcMode == kReservedAddressMode) return FrameFault::kReservedAddressingMode;
  return FrameFault::kNone;
}

FrameFault ParseAddressing(ByteReader& aReader, Frame& aFrame) {
  if (!aFrame.sequenceSuppressed && aReader.ReadUint8(aFrame.sequence) != Error::kNone) return FrameFault::kTooShort;
  const PanIdPresence presence =
      LookupPanIdPresence(aFrame.version, aFrame.dst.mode, aFrame.src.mode, aFrame.panIdCompression);
  if (!presence.valid) return FrameFault::kInvalidPanIdCompression;
  aFrame.hasDstPanId = presence.dstPanId;
  aFrame.hasSrcPanId = presence.srcPanId;
  const size_t needed = (presence.dstPanId ? 2u : 0u) + AddressLength(aFrame.dst.mode) +
                        (presence.srcPanId ? 2u : 0u) + AddressLength(aFrame.src.mode);
  if (aReader.Remaining() < needed) return FrameFault::kTruncatedHeader;
  if (presence.dstPanId && aReader.ReadUint16Le(aFrame.dstPanId) != Error::kNone) return FrameFault::kTruncatedHeader;
  if (ReadAddress(aReader, aFrame.dst.mode, aFrame.dst) != Error::kNone) return FrameFault::kTruncatedHeader;
  if (presence.srcPanId && aReader.ReadUint16Le(aFrame.srcPanId) != Error::kNone) return FrameFault::kTruncatedHeader;
  if (!presence.srcPanId) aFrame.srcPanId = aFrame.dstPanId;
  if (ReadAddress(aReader, aFrame.src.mode, aFrame.src) != Error::kNone) return FrameFault::kTruncatedHeader;
  return FrameFault::kNone;
}

// The MAC payload after the auxiliary security header: beacon/command
// fields, then the payload; the MIC has already been split off.
FrameFault ParseContent(ByteView aContent, Frame& aFrame) {
  ByteReader reader(aContent);
  switch (aFrame.GetType()) {
    case FrameType::kBeacon:
      // The beacon fields are the open payload even when secured (7.6.3.x).
      if (ParseBeaconFields(reader, aFrame.beacon) != Error::kNone) return FrameFault::kTruncatedBeacon;
      aFrame.payload = reader.RemainingView();
      return FrameFault::kNone;
    case FrameType::kData:
      aFrame.payload = aContent;
      return FrameFault::kNone;
    case FrameType::kAck:
      // An ACK is the MHR alone (Figure 53).
      return aContent.Empty() ? FrameFault::kNone : FrameFault::kLengthInconsistent;
    case FrameType::kCommand: {
      FrameFault fault = FrameFault::kNone;
      // The identifier is open payload; an encrypted command's fields are not readable here.
      aFrame.commandEncrypted = aFrame.securityEnabled && IsEncrypted(aFrame.security.level);
      if (aFrame.commandEncrypted) {
        if (ParseCommandId(reader, aFrame.command, fault) != Error::kNone) return fault;
        aFrame.payload = reader.RemainingView();
        return FrameFault::kNone;
      }
      aFrame.payload = aContent.Empty() ? aContent : aContent.Subview(1, aContent.size - 1);
      if (ParseCommand(reader, aFrame.command, fault) != Error::kNone) return fault;
      return FrameFault::kNone;
    }
  }
  return FrameFault::kReservedFrameType;
}

FrameFault ParseBody(ByteView aBody, Frame& aFrame) {
  ByteReader reader(aBody);
  FrameFault fault = ParseFrameControl(reader, aFrame);
  if (fault != FrameFault::kNone) return fault;
  fault = ParseAddressing(reader, aFrame);
  if (fault != FrameFault::kNone) return fault;
  aFrame.headerLength = static_cast<uint8_t>(reader.Position());
  aFrame.macPayload = reader.RemainingView();
  aFrame.progress = ParseProgress::kAddressing;
  // 2015 frames: IEs, new frame types and the 2015 security rules are not
  // interpreted; stop with the header decoded.
  if (aFrame.version == FrameVersion::k2015) return FrameFault::kFrameVersion2015;
  if (aFrame.securityEnabled) {
    // 2003 security had no auxiliary header (802.15.4-2003 7.6); not supported.
    if (aFrame.version == FrameVersion::k2003) return FrameFault::kSecurity2003;
    if (ParseSecurityHeader(reader, aFrame.security) != Error::kNone) return FrameFault::kTruncatedSecurityHeader;
    aFrame.headerLength = static_cast<uint8_t>(reader.Position());
    aFrame.macPayload = reader.RemainingView();
  }
  aFrame.progress = ParseProgress::kSecurityHeader;
  ByteView content = aFrame.macPayload;
  if (aFrame.securityEnabled) {
    const uint8_t micLength = MicLength(aFrame.security.level);
    if (content.size < micLength) return FrameFault::kTruncatedMic;
    aFrame.mic = content.Subview(content.size - micLength, micLength);
    content = content.Subview(0, content.size - micLength);
  }
  fault = ParseContent(content, aFrame);
  if (fault == FrameFault::kNone) aFrame.progress = ParseProgress::kComplete;
  return fault;
}

// aFcsChecked: the radio's hardware check passed; the CRC is not redone.
Error ParsePsdu(ByteView aPsdu, bool aFcsChecked, Frame& aFrame) {
  aFrame = Frame{};
  FrameFault fault = FrameFault::kNone;
  if (aPsdu.size > kMaxPsduLength) {
    fault = FrameFault::kTooLong;
  } else if (aPsdu.size < kFrameControlLength + kFcsLength) {
    fault = FrameFault::kTooShort;
  } else {
    const size_t bodyLength = aPsdu.size - kFcsLength;
    // The FCS is sent least significant octet first (7.2.1.9).
    aFrame.fcs = static_cast<uint16_t>(aPsdu[bodyLength] | (aPsdu[bodyLength + 1] << 8));
    aFrame.fcsOk = aFcsChecked || Crc16Itu(aPsdu.data, bodyLength) == aFrame.fcs;
    fault = ParseBody(aPsdu.Subview(0, bodyLength), aFrame);
    // A corrupt frame is reported as such even when the corruption also
    // broke its structure: the structural fault is then a symptom.
    if (!aFrame.fcsOk) fault = FrameFault::kBadFcs;
  }
  aFrame.fault = fault;
  return FrameFaultToError(fault);
}

}  // namespace

Error ParseFrame(ByteView aPsdu, Frame& aFrame) { return ParsePsdu(aPsdu, false, aFrame); }

Error ParseFrameWithCheckedFcs(ByteView aPsdu, Frame& aFrame) { return ParsePsdu(aPsdu, true, aFrame); }

}  // namespace bsn::mac
