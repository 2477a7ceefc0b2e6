// ApsUplink: NodeApp messages to APSDE-DATA requests and Command
// indications back to the NodeApp.
#include "bsn/node/app/aps_uplink.hpp"

namespace bsn::node {

Error ApsUplink::Send(app::ClusterId aCluster, ByteView aPayload) {
  if (mAps == nullptr) {
    ++mCounters.refused;
    return Error::kInvalidState;
  }
  nwk::ApsDataRequest request;
  request.deliveryMode = nwk::ApsDeliveryMode::kUnicast;
  request.dstAddress = kCoordinatorAddress;
  request.dstEndpoint = app::kCoordinatorEndpoint;
  request.srcEndpoint = app::kNodeEndpoint;
  request.cluster = static_cast<uint16_t>(aCluster);
  request.profile = app::kProfileId;
  request.asdu = aPayload;
  request.ackRequest = mAckRequest;
  uint8_t handle = 0;
  const Error error = mAps->Send(request, handle);
  if (error == Error::kNone) {
    ++mCounters.sent;
  } else {
    ++mCounters.refused;
  }
  return error;
}

void ApsUplink::HandleApsDataConfirm(uint8_t aHandle, Error aStatus) {
  (void)aHandle;
  if (aStatus != Error::kNone) {
    ++mCounters.confirmsNoAck;
  }
}

void ApsUplink::HandleApsDataIndication(const nwk::ApsDataIndication& aIndication) {
  if (aIndication.srcAddress == kCoordinatorAddress) {
    mLastLqi = aIndication.lqi;
  }
  const bool ours = aIndication.profile == app::kProfileId && aIndication.dstEndpoint == app::kNodeEndpoint;
  if (ours && aIndication.cluster == static_cast<uint16_t>(app::ClusterId::kStreamResponse) &&
      mStreamObserver != nullptr) {
    mStreamObserver->HandleStreamResponse(aIndication.asdu);
    return;
  }
  const bool forUs = ours && aIndication.cluster == static_cast<uint16_t>(app::ClusterId::kCommand);
  if (!forUs || mApp == nullptr) {
    ++mCounters.ignored;
    return;
  }
  ++mCounters.commands;
  mApp->HandleCommand(aIndication.asdu);
}

}  // namespace bsn::node
