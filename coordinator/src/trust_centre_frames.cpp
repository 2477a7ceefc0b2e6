// Update-Device, Remove-Device and Tunnel APS commands.
#include "bsn/coordinator/trust_centre_frames.hpp"

#include "bsn/nwk/aps_frame.hpp"
#include "bsn/stack/byte_reader.hpp"

namespace bsn::coordinator {
namespace {

Error WriteCommandFrame(uint8_t aApsCounter, ByteView aCommand, ByteWriter& aWriter) {
  nwk::ApsHeader header;
  header.frameType = nwk::ApsFrameType::kCommand;
  header.counter = aApsCounter;
  return nwk::WriteApsFrame(header, aCommand, aWriter);
}

// The command's fields after its identifier, if aNsdu is an unsecured APS
// command aId.
Error CommandFields(ByteView aNsdu, uint8_t aId, ByteReader& aFields) {
  nwk::ApsFrame frame;
  if (nwk::ParseApsFrame(aNsdu, frame) != Error::kNone || frame.header.frameType != nwk::ApsFrameType::kCommand ||
      frame.header.security || frame.payload.size == 0 || frame.payload.data[0] != aId) {
    return Error::kNotFound;
  }
  aFields = ByteReader(ByteView(frame.payload.data + 1, frame.payload.size - 1));
  return Error::kNone;
}

}  // namespace

Error WriteUpdateDeviceFrame(const UpdateDevice& aUpdate, uint8_t aApsCounter, ByteWriter& aWriter) {
  uint8_t command[kUpdateDeviceFrameLength - 2] = {};
  ByteWriter writer(command, sizeof(command));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(kApsCommandUpdateDevice));
  BSN_RETURN_IF_ERROR(writer.WriteUint64Le(aUpdate.deviceIeee));
  BSN_RETURN_IF_ERROR(writer.WriteUint16Le(aUpdate.deviceShort));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(static_cast<uint8_t>(aUpdate.status)));
  return WriteCommandFrame(aApsCounter, writer.Written(), aWriter);
}

Error ParseUpdateDeviceFrame(ByteView aNsdu, UpdateDevice& aUpdate) {
  ByteReader reader(ByteView{});
  BSN_RETURN_IF_ERROR(CommandFields(aNsdu, kApsCommandUpdateDevice, reader));
  uint8_t status = 0;
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(aUpdate.deviceIeee));
  BSN_RETURN_IF_ERROR(reader.ReadUint16Le(aUpdate.deviceShort));
  BSN_RETURN_IF_ERROR(reader.ReadUint8(status));
  if (status > static_cast<uint8_t>(UpdateDeviceStatus::kUnsecuredRejoin) || !reader.AtEnd()) return Error::kParse;
  aUpdate.status = static_cast<UpdateDeviceStatus>(status);
  return Error::kNone;
}

Error WriteRemoveDeviceFrame(uint64_t aTargetIeee, uint8_t aApsCounter, ByteWriter& aWriter) {
  uint8_t command[kRemoveDeviceFrameLength - 2] = {};
  ByteWriter writer(command, sizeof(command));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(kApsCommandRemoveDevice));
  BSN_RETURN_IF_ERROR(writer.WriteUint64Le(aTargetIeee));
  return WriteCommandFrame(aApsCounter, writer.Written(), aWriter);
}

Error ParseRemoveDeviceFrame(ByteView aNsdu, uint64_t& aTargetIeee) {
  ByteReader reader(ByteView{});
  BSN_RETURN_IF_ERROR(CommandFields(aNsdu, kApsCommandRemoveDevice, reader));
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(aTargetIeee));
  return reader.AtEnd() ? Error::kNone : Error::kParse;
}

Error WriteTunnelFrame(uint64_t aDestinationIeee, ByteView aInner, uint8_t aApsCounter, ByteWriter& aWriter) {
  if (aInner.size == 0 || aInner.size > kSecuredTransportKeyFrameLength) return Error::kInvalidArgs;
  uint8_t command[kTunnelledTransportKeyFrameLength - 2] = {};
  ByteWriter writer(command, sizeof(command));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(kApsCommandTunnel));
  BSN_RETURN_IF_ERROR(writer.WriteUint64Le(aDestinationIeee));
  BSN_RETURN_IF_ERROR(writer.WriteBytes(aInner.data, aInner.size));
  return WriteCommandFrame(aApsCounter, writer.Written(), aWriter);
}

Error ParseTunnelFrame(ByteView aNsdu, uint64_t& aDestinationIeee, ByteView& aInner) {
  ByteReader reader(ByteView{});
  BSN_RETURN_IF_ERROR(CommandFields(aNsdu, kApsCommandTunnel, reader));
  BSN_RETURN_IF_ERROR(reader.ReadUint64Le(aDestinationIeee));
  if (reader.Remaining() == 0) return Error::kParse;
  aInner = reader.RemainingView();
  return Error::kNone;
}

}  // namespace bsn::coordinator
