// Install-code CRC and link key; the APS Transport-Key command.
#include "bsn/coordinator/key_transport.hpp"

#include <cstring>

#include "bsn/crypto/aes_mmo.hpp"
#include "bsn/nwk/aps_frame.hpp"
#include "bsn/stack/byte_reader.hpp"

namespace bsn::coordinator {

uint16_t CalculateInstallCodeCrc(ByteView aBytes) {
  uint16_t crc = 0xffff;
  for (size_t i = 0; i < aBytes.size; ++i) {
    crc ^= aBytes.data[i];
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 1u) ? static_cast<uint16_t>((crc >> 1) ^ 0x8408u) : crc >> 1;
  }
  return static_cast<uint16_t>(~crc);
}

Error DeriveLinkKey(crypto::AesEngine& aAes, ByteView aInstallCode, uint8_t aLinkKey[crypto::kAesKeySize]) {
  if (!IsInstallCodeLength(aInstallCode.size)) return Error::kInvalidArgs;
  const size_t codeLength = aInstallCode.size - 2;
  const uint16_t crc = CalculateInstallCodeCrc(ByteView(aInstallCode.data, codeLength));
  if (aInstallCode.data[codeLength] != static_cast<uint8_t>(crc) ||
      aInstallCode.data[codeLength + 1] != static_cast<uint8_t>(crc >> 8)) {
    return Error::kInvalidArgs;
  }
  return crypto::AesMmoHash(aAes, aInstallCode, aLinkKey);
}

Error WriteTransportKeyCommand(const TransportKey& aKey, ByteWriter& aWriter) {
  BSN_RETURN_IF_ERROR(aWriter.WriteUint8(kApsCommandTransportKey));
  BSN_RETURN_IF_ERROR(aWriter.WriteUint8(kKeyTypeStandardNetworkKey));
  BSN_RETURN_IF_ERROR(aWriter.WriteBytes(aKey.key, sizeof(aKey.key)));
  BSN_RETURN_IF_ERROR(aWriter.WriteUint8(aKey.sequenceNumber));
  BSN_RETURN_IF_ERROR(aWriter.WriteUint64Le(aKey.destinationIeee));
  return aWriter.WriteUint64Le(aKey.sourceIeee);
}

Error ParseTransportKeyCommand(ByteView aCommand, TransportKey& aKey) {
  ByteReader reader(aCommand);
  uint8_t id = 0;
  uint8_t type = 0;
  BSN_RETURN_IF_ERROR(reader.ReadUint8(id));
  BSN_RETURN_IF_ERROR(reader.ReadUint8(type));
  if (id != kApsCommandTransportKey || type != kKeyTypeStandardNetworkKey) return Error::kParse;
  BSN_RETURN_IF_ERROR(reader.ReadBytes(aKey.key, sizeof(aKey.key)));
  BSN_RETURN_IF_ERROR(reader.ReadUint8(aKey.sequenceNumber));
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(aKey.destinationIeee));
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(aKey.sourceIeee));
  return reader.AtEnd() ? Error::kNone : Error::kParse;
}

Error WriteTransportKeyFrame(const TransportKey& aKey, uint8_t aApsCounter, ByteWriter& aWriter) {
  nwk::ApsHeader header;
  header.frameType = nwk::ApsFrameType::kCommand;
  header.counter = aApsCounter;
  uint8_t payload[kTransportKeyFrameLength] = {};
  ByteWriter command(payload, sizeof(payload));
  Error error = WriteTransportKeyCommand(aKey, command);
  if (error == Error::kNone) error = nwk::WriteApsFrame(header, command.Written(), aWriter);
  // The plaintext key must not linger on the stack.
  std::memset(payload, 0, sizeof(payload));
  return error;
}

Error ParseTransportKeyFrame(ByteView aNsdu, TransportKey& aKey) {
  nwk::ApsFrame frame;
  if (nwk::ParseApsFrame(aNsdu, frame) != Error::kNone || frame.header.frameType != nwk::ApsFrameType::kCommand ||
      frame.header.security || frame.payload.size == 0 || frame.payload.data[0] != kApsCommandTransportKey) {
    return Error::kNotFound;
  }
  return ParseTransportKeyCommand(frame.payload, aKey);
}

}  // namespace bsn::coordinator
