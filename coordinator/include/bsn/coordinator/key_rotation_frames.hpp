// The frames of a network-key rotation (docs/security.md "Key rotation"):
//  * an APS Transport-Key command whose payload is APS-secured (ZigBee
//    05-3474 4.4.1.1, auxiliary header 4.5.1) under the node's key-transport
//    key, so it can travel under the current network key at the MAC: a
//    removed node that still holds that key reads only ciphertext;
//  * the APS Switch-Key command (05-3474 4.4.9.7) that makes the new key
//    current.
// Portable core: no heap; the plaintext key is wiped from scratch buffers.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/coordinator/key_transport.hpp"
#include "bsn/crypto/aes_engine.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::coordinator {

// APS command identifier APS_CMD_SWITCH_KEY (05-3474 Table 4-12).
constexpr uint8_t kApsCommandSwitchKey = 0x09;
constexpr size_t kSwitchKeyFrameLength = 2 + 1 + 1;  // Frame control, counter, identifier, sequence number.

// APS auxiliary header (05-3474 4.5.1): security control, frame counter,
// source address (extended nonce). Security control: level ENC-MIC-32 (5),
// key identifier "key-transport key" (0x02, Table 4-40) in bits 3-4, the
// extended nonce bit 5. This project writes the true level on air (ZigBee
// writes 0 and substitutes 5): both ends are ours.
constexpr uint8_t kApsSecurityLevelEncMic32 = 0x05;
constexpr uint8_t kApsKeyIdKeyTransport = 0x02;
constexpr uint8_t kApsSecurityControl = kApsSecurityLevelEncMic32 | (kApsKeyIdKeyTransport << 3) | 0x20;
constexpr size_t kApsAuxHeaderLength = 1 + 4 + 8;
constexpr size_t kApsMicLength = 4;
constexpr size_t kSecuredTransportKeyFrameLength = kTransportKeyFrameLength + kApsAuxHeaderLength + kApsMicLength;

// The key-transport key: the keyed hash of the link key over the single
// octet 0x00 (05-3474 4.5.3, B.1.4).
[[nodiscard]] Error DeriveKeyTransportKey(crypto::AesEngine& aAes, const uint8_t aLinkKey[crypto::kAesKeySize],
                                          uint8_t aKeyTransportKey[crypto::kAesKeySize]);

// The Transport-Key command for aKey, secured under aKeyTransportKey with
// aFrameCounter by aKey.sourceIeee (the nonce's source). All or nothing.
[[nodiscard]] Error WriteSecuredTransportKeyFrame(crypto::AesEngine& aAes,
                                                  const uint8_t aKeyTransportKey[crypto::kAesKeySize],
                                                  const TransportKey& aKey, uint8_t aApsCounter,
                                                  uint32_t aFrameCounter, ByteWriter& aWriter);
// kNotFound: not an APS-secured command (pass it on); kParse/kTruncated:
// malformed; kSecurity: the MIC does not verify under aKeyTransportKey.
// aFrameCounter: the sender's APS frame counter (replay check is the caller's).
[[nodiscard]] Error ParseSecuredTransportKeyFrame(crypto::AesEngine& aAes,
                                                  const uint8_t aKeyTransportKey[crypto::kAesKeySize], ByteView aNsdu,
                                                  TransportKey& aKey, uint32_t& aFrameCounter);

[[nodiscard]] Error WriteSwitchKeyFrame(uint8_t aSequenceNumber, uint8_t aApsCounter, ByteWriter& aWriter);
// kNotFound: not a Switch-Key command; kParse/kTruncated: malformed.
[[nodiscard]] Error ParseSwitchKeyFrame(ByteView aNsdu, uint8_t& aSequenceNumber);

}  // namespace bsn::coordinator
