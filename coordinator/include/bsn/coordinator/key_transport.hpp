// Admission by install code (docs/security.md "Admission"): the install
// code's CRC, the link key derived from it, and the APS Transport-Key
// command that carries the network key to an admitted node. The command is
// sent in clear at the NWK and APS layers but, like every data frame, is
// secured at the MAC: under the node's link key (NetworkSecurityHook), so
// the network key never crosses the air in clear.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/crypto/aes_engine.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::coordinator {

// ZigBee install code: 6, 8, 12 or 16 octets (ZigBee Base Device Behavior
// 13-0402 5.4.8.1.1; this project's nodes use the 128-bit form) followed by
// their CRC-16, least significant octet first.
constexpr size_t kInstallCodeKeyLength = 16;
constexpr size_t kInstallCodeLength = kInstallCodeKeyLength + 2;
constexpr bool IsInstallCodeLength(size_t aLength) {
  return aLength == 6 + 2 || aLength == 8 + 2 || aLength == 12 + 2 || aLength == 16 + 2;
}

// CRC-16/X-25 (ITU-T X.25: polynomial 0x1021 reflected, initial 0xffff,
// final complement), the install code check value.
uint16_t CalculateInstallCodeCrc(ByteView aBytes);

// aLinkKey = AES-MMO(install code with its CRC) (13-0402 5.4.8.1.1, ZigBee
// 05-3474 B.6). kInvalidArgs: not one of the four lengths
// (IsInstallCodeLength) or its CRC does not match.
[[nodiscard]] Error DeriveLinkKey(crypto::AesEngine& aAes, ByteView aInstallCode,
                                  uint8_t aLinkKey[crypto::kAesKeySize]);

// APS command identifier APS_CMD_TRANSPORT_KEY and key type "standard
// network key" (ZigBee 05-3474 4.4.9.2, Tables 4-12 and 4-13).
constexpr uint8_t kApsCommandTransportKey = 0x05;
constexpr uint8_t kKeyTypeStandardNetworkKey = 0x01;
// APS frame control (command frame, unicast, no APS security) + counter +
// command identifier + key type + key + sequence + destination + source.
constexpr size_t kTransportKeyFrameLength = 2 + 1 + 1 + crypto::kAesKeySize + 1 + 8 + 8;

// Standard network key descriptor (05-3474 Figure 4-8).
struct TransportKey {
  uint8_t key[crypto::kAesKeySize] = {};
  uint8_t sequenceNumber = 0;
  uint64_t destinationIeee = 0;
  uint64_t sourceIeee = 0;
};

// The command alone (identifier onward, kTransportKeyFrameLength - 3
// octets), and its parse (kParse: another command or key type).
[[nodiscard]] Error WriteTransportKeyCommand(const TransportKey& aKey, ByteWriter& aWriter);
[[nodiscard]] Error ParseTransportKeyCommand(ByteView aCommand, TransportKey& aKey);

// The whole APS command frame (the NSDU handed to NLDE-DATA). All or nothing.
[[nodiscard]] Error WriteTransportKeyFrame(const TransportKey& aKey, uint8_t aApsCounter, ByteWriter& aWriter);
// kNotFound: an APS frame that is not an unsecured Transport-Key command
// (pass it on: an APS-secured one is key_rotation_frames.hpp's);
// kParse / kTruncated: a Transport-Key command that is malformed or of
// another key type.
[[nodiscard]] Error ParseTransportKeyFrame(ByteView aNsdu, TransportKey& aKey);

}  // namespace bsn::coordinator
