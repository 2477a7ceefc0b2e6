// The FFD PAN coordinator application (docs/coordinator.md): forms the
// network, admits nodes (permit-join window, allow-list of IEEE addresses),
// keeps the node table, forwards every APS frame of the BSN profile to the
// host as a NodeFrame record, reports CoordinatorEvents, executes
// HostCommands (answering each with a CommandAck), delivers commands to
// nodes (indirectly to rx-off-when-idle nodes) and sends CoordinatorStatus
// periodically. Host link out through HostLinkSink, in through FeedHostBytes.
// Portable core: fixed buffers, no heap, time from the Scheduler only.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/app/host_link_frame.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/coordinator/coordinator_config.hpp"
#include "bsn/coordinator/coordinator_security.hpp"
#include "bsn/coordinator/host_link_output.hpp"
#include "bsn/coordinator/mac_nwk_adapter.hpp"
#include "bsn/coordinator/node_table.hpp"
#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::coordinator {

struct CoordinatorCounters {
  uint32_t framesReceived = 0;      // APS frames of the BSN profile received.
  uint32_t otherProfileFrames = 0;  // APS frames of other profiles or endpoints: ignored.
  uint32_t malformedDropped = 0;    // BSN frames that could not be forwarded (payload too long) or NodeInfo that did not parse.
  uint32_t recordsSent = 0;         // Host-link records queued.
  uint32_t recordsDropped = 0;      // Host-link records dropped (queue full or encoding failed).
  uint32_t hostCommands = 0;        // HostCommands accepted (acked OK).
  uint32_t hostRecordsMalformed = 0;  // Intact host frames that were not a valid HostCommand.
  uint32_t joinsRefused = 0;        // Associations and rejoins refused (not commissioned nor allow-listed, or no security table room).
  uint32_t commandsSent = 0;        // Commands handed to the APS for a node.
  uint32_t commandsFailed = 0;      // Commands the APS refused (queue full) or that got no APS ack.
  uint32_t rejoinHints = 0;         // Leave-with-rejoin requests sent to unknown senders (after a restart).
};

// A device that sends under the network key but is not in the node table
// (this coordinator restarted and lost it) is told to leave and rejoin
// (05-3474 3.6.1.10: leave request, rejoin bit); at most one such request
// per address per interval and to kRejoinHintSlots addresses per interval,
// so forged frames cannot make the coordinator flood.
constexpr TimeUs kRejoinHintInterval = Milliseconds(100);
constexpr size_t kRejoinHintSlots = 8;

// Network-key rotation after a removal (CoordinatorSecurity step 5): the
// next key goes to one remaining node every kKeyRotationSendInterval (the
// MAC queue holds 8 frames; a copy it has no room for is sent again one
// interval later, CoordinatorSecurity::SendNextKey's kBusy, bounded by
// kMaxNextKeyRoomWaits), every node kKeyRotationRounds times (a lost
// Transport-Key is sent again), then Switch-Key; a node that missed every
// copy rejoins by its install code.
constexpr TimeUs kKeyRotationSendInterval = Milliseconds(10);
constexpr uint8_t kKeyRotationRounds = 2;
// In a beacon-enabled PAN the Transport-Keys drain only in the CAP (15 ms of
// each 61 ms beacon interval at BO 2, SO 0), so the MAC queue is still full
// of them when the Switch-Key is due: the switch waits, one try every
// kKeyRotationSendInterval, until the MAC takes the broadcast, and after
// kSwitchKeyAttempts tries (0.5 s) switches without it (nodes self-switch).
constexpr uint8_t kSwitchKeyAttempts = 50;

class CoordinatorBsnStreams;

class Coordinator final : public nwk::NlmeObserver,
                          public nwk::ApsObserver,
                          public nwk::NwkCommandObserver,
                          public AdapterPolicy,
                          public mac::FrameRejectionObserver {
 public:
  Coordinator(Scheduler& aScheduler, nwk::Nlme& aNlme, nwk::ApsDataService& aAps, nwk::NwkDataService& aNwk,
              MacNwkAdapter& aMac, HostLinkSink& aSink);

  // Starts network formation with aConfig (copied). kInvalidState if
  // already started; NLME errors otherwise.
  [[nodiscard]] Error Start(const CoordinatorConfig& aConfig);
  // Starts again on the network saved from an earlier life (Network(),
  // kept in NV): no scans, so the traffic of its own nodes cannot make the
  // channel look too noisy to form on, and the nodes' PAN stays valid.
  // The tables start empty; the nodes come back by rejoining.
  [[nodiscard]] Error Restore(const CoordinatorConfig& aConfig, const nwk::NetworkParameters& aSaved);

  // Replaces the allow-list (aCount <= kMaxAllowList; aEnabled false admits
  // everyone). Joined nodes that are no longer allowed are told to leave
  // (NWK leave request) and reported as node_left with reason REMOVED.
  [[nodiscard]] Error SetAllowList(const uint64_t* aList, size_t aCount, bool aEnabled);

  // Security (CoordinatorDevice sets it; null: frames in clear, admission
  // by the allow-list alone). With security, a device is admitted if it
  // was commissioned with its install code (it is then sent the network
  // key under its link key) or, when the allow-list is enabled, if it is
  // listed (it must hold the network key already).
  void SetSecurity(CoordinatorSecurity* aSecurity) { mSecurity = aSecurity; }
  CoordinatorSecurity* Security() { return mSecurity; }
  // Commissioning (host SDK, HostCommand commission_node / remove_node):
  // the node's install code (6, 8, 12 or 16 octets + CRC-16).
  // kInvalidState without security; kInvalidArgs: bad code; kNoBufs: full.
  [[nodiscard]] Error CommissionNode(uint64_t aIeee, ByteView aInstallCode);
  // Removes a node for good: its install code is deleted, its frames are
  // refused from now on (network key blacklisted, link key deleted), it is
  // taken off the allow-list and, if joined, told to leave (node_left
  // with reason REMOVED); then the network key is rotated (it still knows
  // the old one), if the security has a key source.
  void RemoveNode(uint64_t aIeee);

  // Host-link input: any bytes from the host (UART receive); every intact
  // HostCommand is executed, everything else counted and dropped.
  void FeedHostBytes(ByteView aBytes);
  // The sink has room again (UART transmit interrupt, DMA done).
  void HandleHostLinkWritable() { mOutput.Flush(); }

  // Network time: microseconds since the network was formed (0 before).
  TimeUs NetworkTime() const;
  // The network time at scheduler time aSchedulerTime (0 before formed).
  TimeUs NetworkTimeAt(TimeUs aSchedulerTime) const { return mFormed ? aSchedulerTime - mFormedAt : 0; }

  // The BSN streaming schedule of a beacon-enabled network
  // (CoordinatorDevice sets it; null: nonbeacon). It starts when the
  // network forms and releases the stream of a node that leaves.
  void SetBsnStreams(CoordinatorBsnStreams* aStreams) { mBsn = aStreams; }
  CoordinatorBsnStreams* BsnStreams() { return mBsn; }
  // A batch that came in a BSN slot, restored to a standard
  // OrientationDeltaBatch: forwarded to the host as a NodeFrame of the
  // orientation_delta_batch cluster (aps_counter: the batch sequence).
  void ForwardSlotBatch(uint16_t aShortAddress, uint8_t aSequence, ByteView aBatch, int8_t aRssiDbm, uint8_t aLqi);
  bool IsFormed() const { return mFormed; }
  uint8_t Channel() const { return mChannel; }
  uint16_t PanId() const { return mPanId; }
  // What to save in NV for Restore() (valid once formed).
  nwk::NetworkParameters Network() const { return mNlme.Parameters(); }
  const NodeTable& Nodes() const { return mNodes; }
  const CoordinatorCounters& Counters() const { return mCounters; }
  const app::HostLinkCounters& HostInputCounters() const { return mDeframer.GetCounters(); }
  const HostLinkOutput& Output() const { return mOutput; }

  // nwk::NlmeObserver.
  void HandleNetworkFormed(Error aStatus) override;
  void HandleJoined(Error aStatus, uint16_t aShortAddress, bool aRejoin) override;
  void HandleLeft(bool aRejoinRequested) override;
  void HandleChildJoined(uint16_t aShortAddress, uint64_t aExtendedAddress) override;
  void HandleChildLeft(uint16_t aShortAddress) override;
  // nwk::ApsObserver.
  void HandleApsDataConfirm(uint8_t aHandle, Error aStatus) override;
  void HandleApsDataIndication(const nwk::ApsDataIndication& aIndication) override;
  // nwk::NwkCommandObserver: screens rejoin requests by the allow-list, then the NLME.
  void HandleNwkCommand(const nwk::NwkHeader& aHeader, const nwk::NwkCommand& aCommand, uint8_t aLqi) override;
  // AdapterPolicy.
  bool AllowAssociation(uint64_t aDevice, uint8_t aCapability) override;
  bool IsRxOffWhenIdle(uint16_t aShortAddress) override;
  void HandleAssociationResponseSent(uint64_t aDevice, bool aDelivered) override;
  // mac::FrameRejectionObserver.
  void HandleFrameRejected(const mac::MacAddress& aSource, mac::Status aStatus) override;

 private:
  // Capability octets of devices that asked to join, until the NLME
  // reports them as children (it does not pass the capability on).
  struct PendingJoin {
    uint64_t ieee = 0;
    uint8_t capability = 0;
  };
  static constexpr size_t kPendingJoins = 4;

  bool IsAllowed(uint64_t aIeee) const;
  bool Admit(uint64_t aIeee);  // IsAllowed and the security tables prepared.
  void RemoveJoined(NodeRecord& aRecord);
  void RememberCapability(uint64_t aIeee, uint8_t aCapability);
  void ExecuteHostCommand(const bsn_HostCommand& aCommand);
  bsn_AckStatus ExecutePermitJoin(const bsn_PermitJoin& aPermit);
  bsn_AckStatus ExecuteForward(const bsn_ForwardCommand& aForward);
  bsn_AckStatus ExecuteSetChannel(const bsn_SetChannel& aSetChannel);
  bsn_AckStatus ExecuteCommission(const bsn_CommissionNode& aCommission);
  bsn_AckStatus ExecuteRemove(const bsn_RemoveNode& aRemove);
  Error SendCommand(uint16_t aShortAddress, ByteView aPayload);
  Error SendToNode(uint16_t aShortAddress, app::ClusterId aCluster, ByteView aPayload);
  // A node's StreamRequest: admitted or refused by the BSN schedule, the
  // answer sent back as a StreamResponse (docs/app-profile.md).
  void AnswerStreamRequest(const nwk::ApsDataIndication& aIndication);
  void HandleHostRecord(const app::HostLinkRecord& aRecord);
  void ForwardNodeFrame(const nwk::ApsDataIndication& aIndication);
  void SendNodeFrame(bsn_NodeFrame& aFrame, ByteView aPayload);
  void SendAck(uint16_t aSequence, bsn_AckStatus aStatus);
  void SendEvent(bsn_CoordinatorEvent& aEvent);
  void SendStatus(bool aWithNodes);
  void HandleStatusTimer();
  void StartKeyRotation();
  void HandleRotationTimer();

  template <typename T>
  void SendRecord(const T& aRecord);

  Scheduler& mScheduler;
  nwk::Nlme& mNlme;
  nwk::ApsDataService& mAps;
  nwk::NwkDataService& mNwk;
  MacNwkAdapter& mMac;
  CoordinatorSecurity* mSecurity = nullptr;
  CoordinatorBsnStreams* mBsn = nullptr;
  CoordinatorConfig mConfig;
  bool mStarted = false;
  bool mFormed = false;
  TimeUs mFormedAt = 0;
  uint8_t mChannel = 0;
  uint16_t mPanId = 0xffff;
  NodeTable mNodes;
  PendingJoin mPendingJoins[kPendingJoins];
  size_t mNextPendingJoin = 0;
  bsn_LeaveReason mLeaveReason = bsn_LeaveReason_LEAVE_REASON_REQUESTED;  // For the next HandleChildLeft.
  CoordinatorCounters mCounters;
  Timer mStatusTimer;
  Timer mRotationTimer;
  size_t mRotationCursor = 0;  // Next node table row to send the next key to.
  uint8_t mRotationRound = 0;
  uint8_t mSwitchAttempts = 0;  // Switch-Key broadcasts the MAC refused for a full queue.
  struct RejoinHint {
    uint16_t address = 0xffff;
    TimeUs at = 0;
  };
  RejoinHint mRejoinHints[kRejoinHintSlots];

  // Host link.
  app::HostLinkFramer mFramer;
  HostLinkOutput mOutput;
  uint8_t mInputBuffer[kHostInputBufferLength] = {};
  app::HostLinkDeframer mDeframer{MutableByteView(mInputBuffer, sizeof(mInputBuffer))};
  uint8_t mRecordScratch[app::kMaxRecordLength] = {};
  uint8_t mFrameScratch[app::CalculateHostLinkFrameMaxLength(app::kMaxRecordLength)] = {};
  bsn_CoordinatorStatus mStatus = bsn_CoordinatorStatus_init_default;  // Too large for a small stack.
};

}  // namespace bsn::coordinator
