// The node application's link to the coordinator over the APS data service
// (APSDE-DATA, ZigBee 05-3474 2.2.4.1): each message goes as a unicast to
// the coordinator (NWK address 0x0000) on the BSN profile, from the node's
// endpoint to the coordinator's, with the message's cluster
// (bsn/app/profile_ids.hpp). In the other direction it is the APS
// observer: Command frames for the node's endpoint go to the NodeApp,
// StreamResponse frames to the stream client (beacon-enabled network);
// everything else is counted and ignored.
#pragma once

#include <cstdint>

#include "bsn/node/app/node_app.hpp"
#include "bsn/node/app/node_interfaces.hpp"
#include "bsn/nwk/aps_data_service.hpp"

namespace bsn::node {

struct ApsUplinkCounters {
  uint32_t sent = 0;             // Requests the APS accepted.
  uint32_t refused = 0;          // Requests the APS refused (queue full, NWK error).
  uint32_t commands = 0;         // Command frames delivered to the application.
  uint32_t ignored = 0;          // Indications for another profile, endpoint or cluster.
  uint32_t confirmsNoAck = 0;    // Acknowledged requests that ran out of APS retries.
};

class ApsUplink final : public Uplink, public nwk::ApsObserver {
 public:
  static constexpr uint16_t kCoordinatorAddress = 0x0000;  // ZigBee: the coordinator's NWK address

  // The APS service takes its observer at construction, so the two are
  // tied after both exist: Attach before the first Send.
  void Attach(nwk::ApsDataService& aAps) { mAps = &aAps; }
  void SetApplication(NodeApp& aApp) { mApp = &aApp; }
  void SetStreamResponseObserver(StreamResponseObserver* aObserver) { mStreamObserver = aObserver; }
  // APS acknowledgement for every message (off by default: the MAC
  // acknowledges each hop and a late batch is not worth a retry; a lost
  // batch shows as a gap in the sample indices).
  void SetAckRequest(bool aAck) { mAckRequest = aAck; }

  Error Send(app::ClusterId aCluster, ByteView aPayload) override;

  void HandleApsDataConfirm(uint8_t aHandle, Error aStatus) override;
  void HandleApsDataIndication(const nwk::ApsDataIndication& aIndication) override;

  const ApsUplinkCounters& GetCounters() const { return mCounters; }
  // LQI of the last frame received from the coordinator (0 before any).
  uint8_t GetLastLqi() const { return mLastLqi; }

 private:
  nwk::ApsDataService* mAps = nullptr;
  NodeApp* mApp = nullptr;
  StreamResponseObserver* mStreamObserver = nullptr;
  bool mAckRequest = false;
  uint8_t mLastLqi = 0;
  ApsUplinkCounters mCounters;
};

}  // namespace bsn::node
