// ZigBee identifiers of the BSN application profile: the profile id, the
// endpoints and one APS cluster per message of bsn_profile.proto.
#pragma once

#include <cstdint>

namespace bsn {
namespace app {

// ZigBee application profile identifiers 0xBF00..0xFFFF are reserved for
// manufacturer-specific profiles (ZigBee Specification 053474r17, 2.3.2.5.1,
// application profile id ranges); public profiles are 0x0000..0x7FFF.
constexpr uint16_t kManufacturerProfileIdMin = 0xBF00;
constexpr uint16_t kProfileId = 0xC0B5;  // "BS"-ish, inside the manufacturer range.
static_assert(kProfileId >= kManufacturerProfileIdMin, "BSN profile must be manufacturer-specific");

// Endpoints 1..240 are application endpoints; 0 is the ZDO and 255 the
// broadcast endpoint (ZigBee Specification 2.2.4.1.1, DstEndpoint range).
constexpr uint8_t kZdoEndpoint = 0x00;
constexpr uint8_t kBroadcastEndpoint = 0xFF;
constexpr uint8_t kMinApplicationEndpoint = 0x01;
constexpr uint8_t kMaxApplicationEndpoint = 0xF0;
// The sensor application on a node and the BSN sink on the coordinator.
constexpr uint8_t kNodeEndpoint = 0x01;
constexpr uint8_t kCoordinatorEndpoint = 0x01;
static_assert(kNodeEndpoint >= kMinApplicationEndpoint && kNodeEndpoint <= kMaxApplicationEndpoint, "");
static_assert(kCoordinatorEndpoint >= kMinApplicationEndpoint && kCoordinatorEndpoint <= kMaxApplicationEndpoint,
              "");

// One cluster per message: the APS cluster id tells the receiver which
// protobuf message the APS payload holds (protobuf bytes are not
// self-describing). Direction: N = node to coordinator, C = coordinator to node.
enum class ClusterId : uint16_t {
  kOrientationBatch = 0x0001,  // N
  kRawBatch = 0x0002,          // N
  kCalibrationState = 0x0003,  // N
  kNodeStatus = 0x0004,        // N
  kNodeInfo = 0x0005,          // N
  kOrientationDeltaBatch = 0x0006,  // N
  kStreamRequest = 0x0007,     // N (beacon-enabled network: a stream in the BSN schedule)
  kCommand = 0x0010,           // C
  kCommandResponse = 0x0011,   // N
  kStreamResponse = 0x0012,    // C
  kTimeSync = 0x0020,          // C (broadcast or unicast)
};

// True for the cluster ids listed above.
constexpr bool IsKnownCluster(uint16_t aClusterId) {
  switch (static_cast<ClusterId>(aClusterId)) {
    case ClusterId::kOrientationBatch:
    case ClusterId::kRawBatch:
    case ClusterId::kCalibrationState:
    case ClusterId::kNodeStatus:
    case ClusterId::kNodeInfo:
    case ClusterId::kOrientationDeltaBatch:
    case ClusterId::kStreamRequest:
    case ClusterId::kStreamResponse:
    case ClusterId::kCommand:
    case ClusterId::kCommandResponse:
    case ClusterId::kTimeSync:
      return true;
  }
  return false;
}

// A short lower_snake name for logs and JSON ("orientation_batch", ...);
// "unknown" for other ids.
const char* ClusterIdToString(uint16_t aClusterId);

}  // namespace app
}  // namespace bsn
