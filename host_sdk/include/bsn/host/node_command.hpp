// Commands the host sends to nodes through the coordinator (HostCommand with
// a ForwardCommand), and to the coordinator itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bsn::host {

struct NodeCommand {
  enum class Kind : uint8_t {
    kStart,             // StartStreaming
    kStop,              // StopStreaming
    kRate,              // SetRate: value = Hz, 10..200
    kMode,              // SetStreamMode: value = 0 orientation, 1 raw, 2 both
    kRepresentation,    // SetRepresentation: value = 0 quaternion, 1 DCM, 2 Euler, 3 delta-coded quaternion
    kCalibrate,         // StartCalibration
    kResetCalibration,  // ResetCalibration
    kIdentify,          // Identify: value = seconds, 1..255
    kLabel,             // SetLabel: label, at most 15 characters
    kReboot,            // Reboot
    kPermitJoin,        // to the coordinator: value = seconds (0 closes, 255 until closed)
    kGetNodeTable,      // to the coordinator
    kCommission,        // to the coordinator: admit ieee by its installCode (docs/security.md "Commissioning")
    kRemove,            // to the coordinator: remove ieee for good (revoked, told to leave, network key rotated)
  };

  static constexpr uint16_t kAllNodes = 0xFFFF;

  Kind kind = Kind::kStart;
  uint16_t shortAddress = kAllNodes;
  uint32_t value = 0;
  std::string label;
  uint64_t ieee = 0;                 // kCommission, kRemove: the node's EUI-64.
  std::vector<uint8_t> installCode;  // kCommission: 6, 8, 12 or 16 octets followed by their CRC-16.
};

// The framed HostCommand bytes for aCommand with aSequence (echoed by the
// coordinator's CommandAck). Throws std::invalid_argument naming the legal
// range when an argument is out of range (checked by app_profile's rules).
std::vector<uint8_t> EncodeNodeCommand(const NodeCommand& aCommand, uint16_t aSequence, uint8_t aFrameSequence = 0);

}  // namespace bsn::host
