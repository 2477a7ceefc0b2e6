// APS-secured Transport-Key and Switch-Key commands.
#include "bsn/coordinator/key_rotation_frames.hpp"

#include <cstring>

#include "bsn/crypto/aes_mmo.hpp"
#include "bsn/crypto/ccm_star.hpp"
#include "bsn/crypto/constant_time.hpp"
#include "bsn/nwk/aps_frame.hpp"
#include "bsn/stack/byte_reader.hpp"

namespace bsn::coordinator {
namespace {

constexpr size_t kApsCommandHeaderLength = 2;  // Frame control, APS counter.
constexpr size_t kNonceLength = 13;

// 05-3474 4.5.2.2: source address || frame counter || security control,
// the fields in their on-air (little-endian) order.
void BuildNonce(uint64_t aSource, uint32_t aFrameCounter, uint8_t aNonce[kNonceLength]) {
  for (size_t i = 0; i < 8; ++i) aNonce[i] = static_cast<uint8_t>(aSource >> (8 * i));
  for (size_t i = 0; i < 4; ++i) aNonce[8 + i] = static_cast<uint8_t>(aFrameCounter >> (8 * i));
  aNonce[12] = kApsSecurityControl;
}

nwk::ApsHeader CommandHeader(uint8_t aApsCounter, bool aSecured) {
  nwk::ApsHeader header;
  header.frameType = nwk::ApsFrameType::kCommand;
  header.security = aSecured;
  header.counter = aApsCounter;
  return header;
}

}  // namespace

Error DeriveKeyTransportKey(crypto::AesEngine& aAes, const uint8_t aLinkKey[crypto::kAesKeySize],
                            uint8_t aKeyTransportKey[crypto::kAesKeySize]) {
  const uint8_t input = 0x00;
  return crypto::ZigbeeKeyedHash(aAes, aLinkKey, ByteView(&input, 1), aKeyTransportKey);
}

Error WriteSecuredTransportKeyFrame(crypto::AesEngine& aAes, const uint8_t aKeyTransportKey[crypto::kAesKeySize],
                                    const TransportKey& aKey, uint8_t aApsCounter, uint32_t aFrameCounter,
                                    ByteWriter& aWriter) {
  uint8_t frame[kSecuredTransportKeyFrameLength] = {};
  ByteWriter writer(frame, sizeof(frame));
  BSN_RETURN_IF_ERROR(nwk::WriteApsHeader(CommandHeader(aApsCounter, true), writer));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(kApsSecurityControl));
  BSN_RETURN_IF_ERROR(writer.WriteUint32Le(aFrameCounter));
  BSN_RETURN_IF_ERROR(writer.WriteUint64Le(aKey.sourceIeee));
  const size_t authLength = writer.Length();
  Error error = WriteTransportKeyCommand(aKey, writer);
  uint8_t nonce[kNonceLength];
  BuildNonce(aKey.sourceIeee, aFrameCounter, nonce);
  uint8_t mic[kApsMicLength] = {};
  // The engine is shared (the MAC loads its key for every frame).
  if (error == Error::kNone) error = aAes.SetKey(aKeyTransportKey);
  if (error == Error::kNone) {
    error = crypto::CcmStarEncrypt(aAes, ByteView(nonce, sizeof(nonce)), ByteView(frame, authLength),
                                   MutableByteView(frame + authLength, writer.Length() - authLength), mic, sizeof(mic));
  }
  if (error == Error::kNone) error = writer.WriteBytes(mic, sizeof(mic));
  if (error == Error::kNone && aWriter.Remaining() < writer.Length()) error = Error::kNoBufs;
  if (error == Error::kNone) error = aWriter.WriteBytes(writer.Written());
  crypto::SecureZero(frame, sizeof(frame));  // Plaintext key if encryption failed.
  return error;
}

Error ParseSecuredTransportKeyFrame(crypto::AesEngine& aAes, const uint8_t aKeyTransportKey[crypto::kAesKeySize],
                                    ByteView aNsdu, TransportKey& aKey, uint32_t& aFrameCounter) {
  nwk::ApsFrame frame;
  if (nwk::ParseApsFrame(aNsdu, frame) != Error::kNone || frame.header.frameType != nwk::ApsFrameType::kCommand ||
      !frame.header.security || frame.header.extendedHeader) {
    return Error::kNotFound;
  }
  // The header is the 2 octets before the payload (a command has no addressing fields).
  if (aNsdu.size != kApsCommandHeaderLength + frame.payload.size) return Error::kParse;
  ByteReader reader(frame.payload);
  uint8_t control = 0;
  uint64_t source = 0;
  BSN_RETURN_IF_ERROR(reader.ReadUint8(control));
  BSN_RETURN_IF_ERROR(reader.ReadUint32Le(aFrameCounter));
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(source));
  if (control != kApsSecurityControl) return Error::kParse;
  if (reader.Remaining() != kTransportKeyFrameLength - kApsCommandHeaderLength + kApsMicLength) return Error::kParse;
  uint8_t plain[kTransportKeyFrameLength - kApsCommandHeaderLength] = {};
  BSN_RETURN_IF_ERROR(reader.ReadBytes(plain, sizeof(plain)));
  uint8_t nonce[kNonceLength];
  BuildNonce(source, aFrameCounter, nonce);
  const size_t authLength = kApsCommandHeaderLength + kApsAuxHeaderLength;
  Error error = aAes.SetKey(aKeyTransportKey);
  if (error == Error::kNone) error = crypto::CcmStarDecrypt(aAes, ByteView(nonce, sizeof(nonce)), ByteView(aNsdu.data, authLength),
                                       MutableByteView(plain, sizeof(plain)), reader.RemainingView());
  if (error == Error::kNone) error = ParseTransportKeyCommand(ByteView(plain, sizeof(plain)), aKey);
  // The nonce's source must be the key's claimed source.
  if (error == Error::kNone && aKey.sourceIeee != source) error = Error::kParse;
  crypto::SecureZero(plain, sizeof(plain));
  if (error != Error::kNone) crypto::SecureZero(aKey.key, sizeof(aKey.key));
  return error;
}

Error WriteSwitchKeyFrame(uint8_t aSequenceNumber, uint8_t aApsCounter, ByteWriter& aWriter) {
  const uint8_t command[] = {kApsCommandSwitchKey, aSequenceNumber};
  return nwk::WriteApsFrame(CommandHeader(aApsCounter, false), ByteView(command, sizeof(command)), aWriter);
}

Error ParseSwitchKeyFrame(ByteView aNsdu, uint8_t& aSequenceNumber) {
  nwk::ApsFrame frame;
  if (nwk::ParseApsFrame(aNsdu, frame) != Error::kNone || frame.header.frameType != nwk::ApsFrameType::kCommand ||
      frame.header.security || frame.payload.size == 0 || frame.payload.data[0] != kApsCommandSwitchKey) {
    return Error::kNotFound;
  }
  if (frame.payload.size != 2) return Error::kParse;
  aSequenceNumber = frame.payload.data[1];
  return Error::kNone;
}

}  // namespace bsn::coordinator
