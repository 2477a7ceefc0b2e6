// The IEEE 802.15.4 MAC frame codec (802.15.4-2006 7.2): every frame type of
// the 2006 and 2003 editions, decoded into a plain struct whose payloads are
// views into the received bytes, and written back into a bounded buffer.
// 802.15.4-2015 frames (frame version 2) get their header decoded and are
// then rejected with FrameFault::kFrameVersion2015, never misread.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/mac/beacon.hpp"
#include "bsn/mac/frame_fault.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/mac_command.hpp"
#include "bsn/mac/security_header.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/bytes.hpp"

namespace bsn::mac {

// Frame type subfield (7.2.1.1.1, Table 79).
enum class FrameType : uint8_t {
  kBeacon = 0,
  kData = 1,
  kAck = 2,
  kCommand = 3,
  // 4..7 reserved in 2003/2006 (2015: LLDN, multipurpose, fragment, extended).
};

// Frame version subfield (7.2.1.1.7, Table 81).
enum class FrameVersion : uint8_t {
  k2003 = 0,
  k2006 = 1,
  k2015 = 2,
  // 3 reserved.
};

const char* FrameTypeToName(uint8_t aType);  // "beacon", "data", "ack", "command", "reserved"

constexpr uint8_t kFrameControlLength = 2;
constexpr uint8_t kSequenceLength = 1;
constexpr uint8_t kFcsLength = 2;
constexpr uint8_t kMaxPsduLength = 127;   // aMaxPHYPacketSize (6.4.1, Table 22)
constexpr uint8_t kAckPsduLength = 5;     // Figure 53
constexpr uint8_t kMaxMacPayloadLength = kMaxPsduLength - 9;  // aMaxMACPayloadSize with minimal MHR (Table 85)

// How far ParseFrame got: fields of a later stage are unset when it stopped
// earlier (a decoder prints them as absent).
enum class ParseProgress : uint8_t {
  kNothing = 0,     // Not even the frame control.
  kFrameControl,    // Frame control subfields (possibly reserved values).
  kAddressing,      // Sequence number and addressing fields; macPayload set.
  kSecurityHeader,  // Auxiliary security header (or none needed).
  kComplete,        // Beacon/command fields, payload and MIC.
};

struct Frame {
  // Frame control (7.2.1.1, Figure 42). After a reserved-value fault the
  // fields hold the raw values (a reserved address mode reads as mode 1).
  uint8_t type = static_cast<uint8_t>(FrameType::kData);  // Raw 3 bits; see FrameType.
  bool securityEnabled = false;  // bit 3
  bool framePending = false;     // bit 4
  bool ackRequest = false;       // bit 5
  bool panIdCompression = false;  // bit 6
  FrameVersion version = FrameVersion::k2006;  // bits 12-13
  // 2015 only (bits 8 and 9); always false for 2003/2006 frames.
  bool sequenceSuppressed = false;
  bool iePresent = false;

  uint8_t sequence = 0;

  // Addressing fields (7.2.1.3-7.2.1.7). The address modes of the frame
  // control are those of dst/src. has*PanId say whether the PAN ID is on air
  // (decided by the PAN ID compression table; the writer ignores them).
  bool hasDstPanId = false;
  PanId dstPanId = 0;
  MacAddress dst;
  bool hasSrcPanId = false;
  PanId srcPanId = 0;  // Equals dstPanId after parsing a compressed frame.
  MacAddress src;

  SecurityHeader security;  // When securityEnabled.
  BeaconFields beacon;      // When type is beacon.
  MacCommand command;       // When type is command.
  // Command frame whose payload is encrypted (security level 4-7): only the
  // identifier is decoded, `payload` holds the private payload.
  bool commandEncrypted = false;

  // Data: the frame payload. Beacon: the beacon payload (after the pending
  // addresses). Command: the octets after the identifier. Never the MIC.
  ByteView payload;
  ByteView mic;  // The MIC (MicLength(security.level) octets) before the FCS.

  // Filled by ParseFrame only.
  ByteView macPayload;      // Everything after the MHR (auxiliary security header included in the MHR) up to the FCS.
  uint8_t headerLength = 0;  // MHR octets, auxiliary security header included.
  uint16_t fcs = 0;
  bool fcsOk = false;
  FrameFault fault = FrameFault::kNone;
  ParseProgress progress = ParseProgress::kNothing;

  FrameType GetType() const { return static_cast<FrameType>(type); }
  bool IsBeacon() const { return type == static_cast<uint8_t>(FrameType::kBeacon); }
  bool IsData() const { return type == static_cast<uint8_t>(FrameType::kData); }
  bool IsAck() const { return type == static_cast<uint8_t>(FrameType::kAck); }
  bool IsCommand() const { return type == static_cast<uint8_t>(FrameType::kCommand); }
  // PAN ID of the source as the receiver must take it (7.2.1.1.5).
  PanId EffectiveSrcPanId() const { return hasSrcPanId ? srcPanId : dstPanId; }
};

// PAN ID presence for one (dst mode, src mode, compression) case, as given
// by 802.15.4-2006 7.2.1.1.5 (and 802.15.4-2015 Table 7-2 for version 2).
struct PanIdPresence {
  bool valid;
  bool dstPanId;
  bool srcPanId;
};
PanIdPresence LookupPanIdPresence(FrameVersion aVersion, AddressMode aDst, AddressMode aSrc, bool aCompression);

// Decodes a PSDU (FCS included, as on air). kNone: every field decoded and
// the FCS matches. On failure aFrame holds what was decoded before the
// fault and aFrame.fault the reason; the Error is FrameFaultToError(fault)
// (a bad FCS is reported after decoding the fields, as kBadFcs).
[[nodiscard]] Error ParseFrame(ByteView aPsdu, Frame& aFrame);
// The same for a PSDU whose FCS the radio's hardware check already passed
// (phy::RxFcs::kValid): the CRC is not computed a second time.
[[nodiscard]] Error ParseFrameWithCheckedFcs(ByteView aPsdu, Frame& aFrame);

// MHR length (auxiliary security header included) for aFrame's fields.
uint8_t CalculateHeaderLength(const Frame& aFrame);
// MAC payload length (beacon/command fields, payload, MIC).
size_t CalculatePayloadLength(const Frame& aFrame);
// Whole PSDU with FCS.
size_t CalculateFrameLength(const Frame& aFrame);

// Writes the PSDU with its FCS. kNoBufs: over 127 octets or the writer is
// full; kInvalidArgs: an inconsistent struct (reserved type, version 0 with
// security, compression without both addresses, MIC of the wrong length,
// beacon counts over 7); kUnsupported: version 2. On failure the writer is
// left as it was.
[[nodiscard]] Error WriteFrame(const Frame& aFrame, ByteWriter& aWriter);

// Writes aFrame's MHR (auxiliary security header included), then
// aMacPayload verbatim, then the FCS: for a payload already secured or
// built elsewhere. Ignores aFrame's beacon, command, payload and mic.
// Same failures as WriteFrame.
[[nodiscard]] Error WriteFrameWithMacPayload(const Frame& aFrame, ByteView aMacPayload, ByteWriter& aWriter);

// Field-by-field equality of what the frame carries (ignores parse-only
// outputs; payload and MIC compared by content).
bool FramesEqual(const Frame& aA, const Frame& aB);

// Convenience for the MAC: an ACK for aSequence (Figure 53).
[[nodiscard]] Error WriteAck(uint8_t aSequence, bool aFramePending, ByteWriter& aWriter);

}  // namespace bsn::mac
