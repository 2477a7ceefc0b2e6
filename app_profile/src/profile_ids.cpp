// Names of the BSN profile's clusters for logs and JSON.
#include "bsn/app/profile_ids.hpp"

namespace bsn {
namespace app {

const char* ClusterIdToString(uint16_t aClusterId) {
  switch (static_cast<ClusterId>(aClusterId)) {
    case ClusterId::kOrientationBatch:
      return "orientation_batch";
    case ClusterId::kRawBatch:
      return "raw_batch";
    case ClusterId::kCalibrationState:
      return "calibration_state";
    case ClusterId::kNodeStatus:
      return "node_status";
    case ClusterId::kNodeInfo:
      return "node_info";
    case ClusterId::kOrientationDeltaBatch:
      return "orientation_delta_batch";
    case ClusterId::kStreamRequest:
      return "stream_request";
    case ClusterId::kStreamResponse:
      return "stream_response";
    case ClusterId::kCommand:
      return "command";
    case ClusterId::kCommandResponse:
      return "command_response";
    case ClusterId::kTimeSync:
      return "time_sync";
  }
  return "unknown";
}

}  // namespace app
}  // namespace bsn
