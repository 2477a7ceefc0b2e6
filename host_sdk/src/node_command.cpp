// HostCommand construction (node_command.hpp).
#include "bsn/host/node_command.hpp"

#include <cstring>
#include <stdexcept>

#include "bsn/app/messages.hpp"

namespace bsn::host {

namespace {
void Require(bool aOk, const std::string& aWhat) {
  if (!aOk) {
    throw std::invalid_argument(aWhat);
  }
}
}  // namespace

std::vector<uint8_t> EncodeNodeCommand(const NodeCommand& aCommand, uint16_t aSequence, uint8_t aFrameSequence) {
  bsn_HostCommand host = bsn_HostCommand_init_zero;
  host.sequence = aSequence;
  using Kind = NodeCommand::Kind;
  if (aCommand.kind == Kind::kPermitJoin) {
    Require(aCommand.value <= 255, "permit-join duration must be 0..255 s");
    host.which_action = bsn_HostCommand_permit_join_tag;
    host.action.permit_join.duration_s = static_cast<uint8_t>(aCommand.value);
  } else if (aCommand.kind == Kind::kGetNodeTable) {
    host.which_action = bsn_HostCommand_get_node_table_tag;
  } else if (aCommand.kind == Kind::kCommission) {
    // The lengths app::ValidateHostCommand accepts (the CRC is the coordinator's to check).
    const size_t length = aCommand.installCode.size();
    Require(length == 8 || length == 10 || length == 14 || length == 18,
            "install code must be 6, 8, 12 or 16 octets followed by their 2-octet CRC (8, 10, 14 or 18 octets), got " +
                std::to_string(length));
    host.which_action = bsn_HostCommand_commission_node_tag;
    host.action.commission_node.ieee_address = aCommand.ieee;
    host.action.commission_node.install_code.size = static_cast<pb_size_t>(length);
    std::memcpy(host.action.commission_node.install_code.bytes, aCommand.installCode.data(), length);
  } else if (aCommand.kind == Kind::kRemove) {
    host.which_action = bsn_HostCommand_remove_node_tag;
    host.action.remove_node.ieee_address = aCommand.ieee;
  } else {
    host.which_action = bsn_HostCommand_forward_command_tag;
    host.action.forward_command.short_address = aCommand.shortAddress;
    host.action.forward_command.has_command = true;
    bsn_Command& command = host.action.forward_command.command;
    command.sequence = aSequence;
    switch (aCommand.kind) {
      case Kind::kStart:
        command.which_action = bsn_Command_start_streaming_tag;
        break;
      case Kind::kStop:
        command.which_action = bsn_Command_stop_streaming_tag;
        break;
      case Kind::kRate:
        Require(aCommand.value >= app::kMinRateHz && aCommand.value <= app::kMaxRateHz,
                "rate must be " + std::to_string(app::kMinRateHz) + ".." + std::to_string(app::kMaxRateHz) + " Hz");
        command.which_action = bsn_Command_set_rate_tag;
        command.action.set_rate.rate_hz = static_cast<uint16_t>(aCommand.value);
        break;
      case Kind::kMode:
        Require(aCommand.value <= 2, "mode must be orientation, raw or both");
        command.which_action = bsn_Command_set_stream_mode_tag;
        command.action.set_stream_mode.mode = static_cast<bsn_StreamMode>(aCommand.value);
        break;
      case Kind::kRepresentation:
        Require(aCommand.value <= 3, "representation must be quaternion, dcm, euler or quaternion_delta");
        command.which_action = bsn_Command_set_representation_tag;
        command.action.set_representation.representation = static_cast<bsn_Representation>(aCommand.value);
        break;
      case Kind::kCalibrate:
        command.which_action = bsn_Command_start_calibration_tag;
        break;
      case Kind::kResetCalibration:
        command.which_action = bsn_Command_reset_calibration_tag;
        break;
      case Kind::kIdentify:
        Require(aCommand.value >= 1 && aCommand.value <= 255, "identify duration must be 1..255 s");
        command.which_action = bsn_Command_identify_tag;
        command.action.identify.duration_s = static_cast<uint8_t>(aCommand.value);
        break;
      case Kind::kLabel:
        Require(!aCommand.label.empty() && aCommand.label.size() < sizeof(command.action.set_label.label),
                "label must be 1..15 characters");
        command.which_action = bsn_Command_set_label_tag;
        std::memcpy(command.action.set_label.label, aCommand.label.data(), aCommand.label.size());
        break;
      case Kind::kReboot:
        command.which_action = bsn_Command_reboot_tag;
        break;
      default:
        break;
    }
  }
  std::vector<uint8_t> body(app::kMaxRecordLength);
  size_t length = 0;
  if (app::WriteMessage(host, MutableByteView(body.data(), body.size()), length) != Error::kNone) {
    throw std::invalid_argument("command arguments out of range");
  }
  std::vector<uint8_t> frame(app::CalculateHostLinkFrameMaxLength(length));
  size_t frameLength = 0;
  if (app::WriteHostLinkFrame(static_cast<uint8_t>(app::RecordType::kHostCommand), aFrameSequence,
                              ByteView(body.data(), length), MutableByteView(frame.data(), frame.size()),
                              frameLength) != Error::kNone) {
    throw std::invalid_argument("command does not fit a host-link frame");
  }
  frame.resize(frameLength);
  return frame;
}

}  // namespace bsn::host
