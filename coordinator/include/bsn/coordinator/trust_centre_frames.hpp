// The APS commands that let the coordinator (trust centre) admit a device
// that joins through a router (docs/security.md "Children of a router"):
//  * Update-Device (ZigBee 05-3474 4.4.9.3, command 0x06): the router tells
//    the trust centre that a device joined it (IEEE and short address,
//    status "standard device unsecured join");
//  * Tunnel (4.4.9.8, command 0x0e): the trust centre sends the router an
//    APS frame for its joining child, the Transport-Key APS-secured under
//    the child's key-transport key (key_rotation_frames.hpp); the router
//    relays the inner frame to the child unchanged;
//  * Remove-Device (4.4.9.4, command 0x07): the trust centre refuses the
//    device; the router tells it to leave.
// The outer frames travel under the network key at the MAC (the router
// holds it); the router never sees the network key it relays in clear.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/coordinator/key_rotation_frames.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::coordinator {

constexpr uint8_t kApsCommandUpdateDevice = 0x06;
constexpr uint8_t kApsCommandRemoveDevice = 0x07;
constexpr uint8_t kApsCommandTunnel = 0x0e;

// Update-Device status (05-3474 Table 4-16).
enum class UpdateDeviceStatus : uint8_t {
  kSecuredRejoin = 0x00,
  kUnsecuredJoin = 0x01,
  kDeviceLeft = 0x02,
  kUnsecuredRejoin = 0x03,
};

struct UpdateDevice {
  uint64_t deviceIeee = 0;
  uint16_t deviceShort = 0xffff;
  UpdateDeviceStatus status = UpdateDeviceStatus::kUnsecuredJoin;
};

// Frame control + counter + identifier + fields.
constexpr size_t kUpdateDeviceFrameLength = 2 + 1 + 8 + 2 + 1;
constexpr size_t kRemoveDeviceFrameLength = 2 + 1 + 8;
// Frame control + counter + identifier + destination + the tunneled frame.
constexpr size_t kTunnelHeaderLength = 2 + 1 + 8;
constexpr size_t kTunnelledTransportKeyFrameLength = kTunnelHeaderLength + kSecuredTransportKeyFrameLength;

[[nodiscard]] Error WriteUpdateDeviceFrame(const UpdateDevice& aUpdate, uint8_t aApsCounter, ByteWriter& aWriter);
// kNotFound: not an unsecured APS Update-Device command; kParse/kTruncated: malformed.
[[nodiscard]] Error ParseUpdateDeviceFrame(ByteView aNsdu, UpdateDevice& aUpdate);

[[nodiscard]] Error WriteRemoveDeviceFrame(uint64_t aTargetIeee, uint8_t aApsCounter, ByteWriter& aWriter);
// kNotFound: not an unsecured APS Remove-Device command; kParse/kTruncated: malformed.
[[nodiscard]] Error ParseRemoveDeviceFrame(ByteView aNsdu, uint64_t& aTargetIeee);

// aInner: a whole APS frame (here an APS-secured Transport-Key) for aDestinationIeee.
[[nodiscard]] Error WriteTunnelFrame(uint64_t aDestinationIeee, ByteView aInner, uint8_t aApsCounter,
                                     ByteWriter& aWriter);
// kNotFound: not an unsecured APS Tunnel command; kParse/kTruncated:
// malformed or nothing tunneled. aInner points into aNsdu.
[[nodiscard]] Error ParseTunnelFrame(ByteView aNsdu, uint64_t& aDestinationIeee, ByteView& aInner);

}  // namespace bsn::coordinator
