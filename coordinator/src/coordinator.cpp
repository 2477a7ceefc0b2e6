// Coordinator: network formation, admission, node table, the host link.
#include "bsn/coordinator/coordinator.hpp"

#include <cstring>

#include "bsn/app/profile_ids.hpp"
#include "bsn/coordinator/coordinator_bsn_streams.hpp"
#include "bsn/nwk/nwk_frame.hpp"

namespace bsn::coordinator {

Coordinator::Coordinator(Scheduler& aScheduler, nwk::Nlme& aNlme, nwk::ApsDataService& aAps,
                         nwk::NwkDataService& aNwk, MacNwkAdapter& aMac, HostLinkSink& aSink)
    : mScheduler(aScheduler),
      mNlme(aNlme),
      mAps(aAps),
      mNwk(aNwk),
      mMac(aMac),
      mStatusTimer(aScheduler, &Timer::Member<Coordinator, &Coordinator::HandleStatusTimer>, this),
      mRotationTimer(aScheduler, &Timer::Member<Coordinator, &Coordinator::HandleRotationTimer>, this),
      mOutput(aSink) {
  // Rejoin requests pass the allow-list first (the NLME registered itself).
  aNwk.SetCommandObserver(this);
}

Error Coordinator::Start(const CoordinatorConfig& aConfig) {
  if (mStarted) return Error::kInvalidState;
  if (aConfig.allowListCount > kMaxAllowList) return Error::kInvalidArgs;
  mConfig = aConfig;
  mConfig.nlme.role = nwk::DeviceType::kCoordinator;
  mConfig.nlme.rxOnWhenIdle = true;
  BSN_RETURN_IF_ERROR(mNlme.FormNetwork(mConfig.nlme));
  mStarted = true;
  return Error::kNone;
}

Error Coordinator::Restore(const CoordinatorConfig& aConfig, const nwk::NetworkParameters& aSaved) {
  if (mStarted) return Error::kInvalidState;
  if (aConfig.allowListCount > kMaxAllowList) return Error::kInvalidArgs;
  if (aSaved.panId == 0xffff) return Error::kInvalidArgs;  // never formed: nothing to restore
  mConfig = aConfig;
  mConfig.nlme.role = nwk::DeviceType::kCoordinator;
  mConfig.nlme.rxOnWhenIdle = true;
  BSN_RETURN_IF_ERROR(mNlme.RestoreNetwork(mConfig.nlme, aSaved));
  mStarted = true;
  HandleNetworkFormed(Error::kNone);  // RestoreNetwork completes at once, without the formation callback
  return Error::kNone;
}

TimeUs Coordinator::NetworkTime() const { return mFormed ? mScheduler.Now() - mFormedAt : 0; }

// --- NLME events -------------------------------------------------------------

void Coordinator::HandleNetworkFormed(Error aStatus) {
  if (aStatus != Error::kNone) {
    mStarted = false;  // The host may try again (e.g. with another channel mask).
    return;
  }
  mFormed = true;
  mFormedAt = mScheduler.Now();
  const nwk::NetworkParameters network = mNlme.Parameters();
  mChannel = network.channel;
  mPanId = network.panId;
  if (mSecurity != nullptr) mSecurity->HandleNetworkFormed(mPanId);
  if (mBsn != nullptr) mBsn->Start(mPanId);

  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_default;
  event.which_event = bsn_CoordinatorEvent_network_formed_tag;
  event.event.network_formed.channel = mChannel;
  event.event.network_formed.pan_id = mPanId;
  event.event.network_formed.coordinator_ieee_address = mMac.ExtendedAddress();
  SendEvent(event);

  if (mConfig.initialPermitJoin > 0) IgnoreError(mNlme.PermitJoining(mConfig.initialPermitJoin));
  if (mConfig.statusInterval > 0) mStatusTimer.StartIn(mConfig.statusInterval);
}

void Coordinator::HandleJoined(Error, uint16_t, bool) {}  // The coordinator never joins another network.
void Coordinator::HandleLeft(bool) {}

void Coordinator::HandleChildJoined(uint16_t aShortAddress, uint64_t aExtendedAddress) {
  NodeRecord* previous = mNodes.FindByIeee(aExtendedAddress);
  const bool rejoin = previous != nullptr;
  const uint16_t previousShort = rejoin ? previous->shortAddress : 0;
  NodeRecord* record = mNodes.Upsert(aShortAddress, aExtendedAddress);

  uint8_t capability = nwk::kCapabilityRxOnWhenIdle;
  for (PendingJoin& pending : mPendingJoins) {
    if (pending.ieee == aExtendedAddress) {
      capability = pending.capability;
      pending = PendingJoin{};
    }
  }
  if (record != nullptr) {
    record->rxOnWhenIdle = (capability & nwk::kCapabilityRxOnWhenIdle) != 0;
    ++record->joinCount;
    record->haveCounter = false;  // A restarted node starts its APS counter anew.
    record->lastSeen = NetworkTime();
  }
  if (mSecurity != nullptr) mSecurity->HandleChildJoined(aExtendedAddress, aShortAddress, mPanId);
  if (mBsn != nullptr && rejoin) mBsn->Release(previousShort);  // The node asks for its stream again.

  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_default;
  if (rejoin) {
    event.which_event = bsn_CoordinatorEvent_node_rejoined_tag;
    event.event.node_rejoined.short_address = aShortAddress;
    event.event.node_rejoined.ieee_address = aExtendedAddress;
    event.event.node_rejoined.previous_short_address = previousShort;
  } else {
    event.which_event = bsn_CoordinatorEvent_node_joined_tag;
    event.event.node_joined.short_address = aShortAddress;
    event.event.node_joined.ieee_address = aExtendedAddress;
  }
  SendEvent(event);
}

void Coordinator::HandleChildLeft(uint16_t aShortAddress) {
  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_default;
  event.which_event = bsn_CoordinatorEvent_node_left_tag;
  event.event.node_left.short_address = aShortAddress;
  event.event.node_left.reason = mLeaveReason;
  NodeRecord* record = mNodes.FindByShort(aShortAddress);
  if (record != nullptr) {
    event.event.node_left.ieee_address = record->ieeeAddress;
    mNodes.Remove(*record);
  }
  if (mBsn != nullptr) mBsn->Release(aShortAddress);  // Its slot is free for the next stream.
  SendEvent(event);
}

// --- Admission -----------------------------------------------------------------

bool Coordinator::IsAllowed(uint64_t aIeee) const {
  if (mSecurity != nullptr && mSecurity->IsCommissioned(aIeee)) return true;
  // With security an open network would admit devices that cannot hold
  // the key: only the allow-list admits devices without an install code.
  if (!mConfig.allowListEnabled) return mSecurity == nullptr;
  for (size_t i = 0; i < mConfig.allowListCount; ++i) {
    if (mConfig.allowList[i] == aIeee) return true;
  }
  return false;
}

bool Coordinator::Admit(uint64_t aIeee) {
  if (!IsAllowed(aIeee) || (mSecurity != nullptr && mSecurity->PrepareAdmission(aIeee, mPanId) != Error::kNone)) {
    ++mCounters.joinsRefused;
    return false;
  }
  return true;
}

void Coordinator::RemoveJoined(NodeRecord& aRecord) {
  mLeaveReason = bsn_LeaveReason_LEAVE_REASON_REMOVED;
  // 05-3474 3.6.1.10.3: a parent removes a child with a leave request;
  // the NLME reports it through HandleChildLeft, which frees the row.
  const uint16_t address = aRecord.shortAddress;
  if (mNlme.RequestLeave(address, false) != Error::kNone) {
    HandleChildLeft(address);  // Not (or no longer) the NLME's child: drop the row ourselves.
  }
  mLeaveReason = bsn_LeaveReason_LEAVE_REASON_REQUESTED;
}

Error Coordinator::SetAllowList(const uint64_t* aList, size_t aCount, bool aEnabled) {
  if (aCount > kMaxAllowList || (aCount > 0 && aList == nullptr)) return Error::kInvalidArgs;
  for (size_t i = 0; i < aCount; ++i) mConfig.allowList[i] = aList[i];
  mConfig.allowListCount = static_cast<uint8_t>(aCount);
  mConfig.allowListEnabled = aEnabled;
  for (NodeRecord& record : mNodes) {
    if (!record.inUse || IsAllowed(record.ieeeAddress)) continue;
    // Revoked before the leave request goes out (that is secured with the
    // network key to the node, which needs no key of ours to read it).
    if (mSecurity != nullptr) mSecurity->Revoke(record.ieeeAddress);
    RemoveJoined(record);
  }
  return Error::kNone;
}

Error Coordinator::CommissionNode(uint64_t aIeee, ByteView aInstallCode) {
  if (mSecurity == nullptr) return Error::kInvalidState;
  return mSecurity->CommissionNode(aIeee, aInstallCode);
}

void Coordinator::RemoveNode(uint64_t aIeee) {
  size_t kept = 0;
  for (size_t i = 0; i < mConfig.allowListCount; ++i) {
    if (mConfig.allowList[i] != aIeee) mConfig.allowList[kept++] = mConfig.allowList[i];
  }
  mConfig.allowListCount = static_cast<uint8_t>(kept);
  if (mSecurity != nullptr) mSecurity->Revoke(aIeee);
  if (NodeRecord* record = mNodes.FindByIeee(aIeee)) RemoveJoined(*record);
  StartKeyRotation();
}

void Coordinator::StartKeyRotation() {
  if (mSecurity == nullptr || !mFormed || mSecurity->BeginKeyRotation() != Error::kNone) return;
  mRotationCursor = 0;
  mRotationRound = 0;
  mSwitchAttempts = 0;
  mRotationTimer.StartIn(kKeyRotationSendInterval);
}

void Coordinator::HandleRotationTimer() {
  if (mSecurity == nullptr || !mSecurity->IsRotating()) return;
  const size_t rows = static_cast<size_t>(mNodes.end() - mNodes.begin());
  while (mRotationRound < kKeyRotationRounds && mRotationCursor < rows) {
    const NodeRecord& record = mNodes.begin()[mRotationCursor++];
    // The removed node's row may linger until its leave is confirmed; it is
    // no longer commissioned.
    if (!record.inUse || record.ieeeAddress == 0 || !mSecurity->IsCommissioned(record.ieeeAddress)) continue;
    // Counted there. No room in the MAC queue (kBusy, bounded there): this
    // node again after the interval, once frames have drained.
    if (mSecurity->SendNextKey(record.ieeeAddress, record.shortAddress, mNwk) == Error::kBusy) --mRotationCursor;
    mRotationTimer.StartIn(kKeyRotationSendInterval);
    return;
  }
  mRotationCursor = 0;
  if (mRotationRound < kKeyRotationRounds && ++mRotationRound < kKeyRotationRounds) {
    mRotationTimer.StartIn(kKeyRotationSendInterval);
    return;
  }
  const bool lastAttempt = ++mSwitchAttempts >= kSwitchKeyAttempts;
  if (mSecurity->SwitchKey(mNwk, lastAttempt) == Error::kNoBufs && !lastAttempt) {
    mRotationTimer.StartIn(kKeyRotationSendInterval);  // The queued Transport-Keys still drain.
  }
}

void Coordinator::RememberCapability(uint64_t aIeee, uint8_t aCapability) {
  for (PendingJoin& pending : mPendingJoins) {
    if (pending.ieee == aIeee) {
      pending.capability = aCapability;
      return;
    }
  }
  mPendingJoins[mNextPendingJoin] = PendingJoin{aIeee, aCapability};
  mNextPendingJoin = (mNextPendingJoin + 1) % kPendingJoins;
}

bool Coordinator::AllowAssociation(uint64_t aDevice, uint8_t aCapability) {
  if (!Admit(aDevice)) return false;
  RememberCapability(aDevice, aCapability);
  return true;
}

void Coordinator::HandleNwkCommand(const nwk::NwkHeader& aHeader, const nwk::NwkCommand& aCommand, uint8_t aLqi) {
  if (aCommand.id == nwk::NwkCommandId::kRejoinRequest) {
    // 3.6.1.4.2: a rejoin carries the device's IEEE address in the NWK header.
    const uint64_t ieee = aHeader.srcIeeePresent ? aHeader.srcIeee : 0;
    if (!Admit(ieee)) return;  // No response: the device keeps looking elsewhere.
    RememberCapability(ieee, aCommand.rejoinRequest.capabilityInformation);
  }
  mNlme.HandleNwkCommand(aHeader, aCommand, aLqi);
}

void Coordinator::HandleAssociationResponseSent(uint64_t aDevice, bool aDelivered) {
  // The node listens at its new address only once it has the response (the
  // NLME reports the child before that); the node's row exists by now, so
  // the key goes indirect to a sleepy node.
  if (mSecurity != nullptr && aDelivered) mSecurity->SendPendingKey(aDevice, mNwk);
}

void Coordinator::HandleFrameRejected(const mac::MacAddress& aSource, mac::Status aStatus) {
  // UNAVAILABLE_KEY from a short address we do not know: a node of ours
  // from before a restart (a known node's forgeries fail the MIC instead).
  if (aStatus != mac::Status::kUnavailableKey || !aSource.IsShort() || !mFormed) return;
  const uint16_t address = aSource.shortAddress;
  if (address >= 0xfff8 || mNodes.FindByShort(address) != nullptr) return;  // 0xfff8-0xffff: broadcast (05-3474 3.6.5)
  RejoinHint* slot = nullptr;
  for (RejoinHint& hint : mRejoinHints) {
    const bool recent = hint.address != 0xffff && mScheduler.Now() - hint.at < kRejoinHintInterval;
    if (recent && hint.address == address) return;  // Told a moment ago.
    if (!recent && slot == nullptr) slot = &hint;
  }
  if (slot == nullptr) return;  // Already kRejoinHintSlots addresses in this interval.
  *slot = RejoinHint{address, mScheduler.Now()};
  nwk::NwkCommand leave;
  leave.id = nwk::NwkCommandId::kLeave;
  leave.leave.request = true;
  leave.leave.rejoin = true;
  if (mNwk.SendNwkCommand(address, leave, 1, 0, 0, address) == Error::kNone) ++mCounters.rejoinHints;
}

bool Coordinator::IsRxOffWhenIdle(uint16_t aShortAddress) {
  const NodeRecord* record = mNodes.FindByShort(aShortAddress);
  return record != nullptr && !record->rxOnWhenIdle;
}

// --- Frames from nodes -----------------------------------------------------------

void Coordinator::HandleApsDataIndication(const nwk::ApsDataIndication& aIndication) {
  if (aIndication.profile != app::kProfileId ||
      (aIndication.dstEndpoint != app::kCoordinatorEndpoint && aIndication.dstEndpoint != app::kBroadcastEndpoint)) {
    ++mCounters.otherProfileFrames;
    return;
  }
  ++mCounters.framesReceived;
  if (aIndication.asdu.size > app::kMaxAppPayload) {
    ++mCounters.malformedDropped;
    return;
  }
  if (aIndication.cluster == static_cast<uint16_t>(app::ClusterId::kStreamRequest)) {
    AnswerStreamRequest(aIndication);  // Schedule management: not forwarded to the host.
    return;
  }
  ForwardNodeFrame(aIndication);
}

void Coordinator::AnswerStreamRequest(const nwk::ApsDataIndication& aIndication) {
  bsn_StreamRequest request = bsn_StreamRequest_init_default;
  if (app::ParseMessage(aIndication.asdu, request) != Error::kNone) {
    ++mCounters.malformedDropped;
    return;
  }
  bsn_StreamResponse response = bsn_StreamResponse_init_default;
  if (mBsn == nullptr) {
    response.status = bsn_StreamStatus_STREAM_STATUS_NO_SCHEDULE;
  } else {
    BsnStreamAsk ask;
    ask.request.rateHz = request.rate_hz;
    ask.request.headerOctets = request.header_octets;
    ask.request.firstSampleOctets = request.first_sample_octets;
    ask.request.sampleOctets = request.sample_octets;
    ask.sample0TimeUs = request.sample0_time_us;
    const NodeRecord* record = mNodes.FindByShort(aIndication.srcAddress);
    ask.extendedAddress = record != nullptr ? record->ieeeAddress : 0;
    const mac::BsnAdmission admission = mBsn->Admit(aIndication.srcAddress, ask);
    response.status = ToStreamStatus(admission.status);
    response.stream = admission.status == mac::BsnAdmissionStatus::kAdmitted ? admission.stream : 0;
    response.slot_us = static_cast<uint32_t>(admission.slotUs);
    response.shortfall_us = static_cast<uint32_t>(admission.shortfallUs);
  }
  uint8_t payload[bsn_StreamResponse_size] = {};
  size_t length = 0;
  if (app::WriteMessage(response, MutableByteView(payload, sizeof(payload)), length) != Error::kNone) return;
  IgnoreError(SendToNode(aIndication.srcAddress, app::ClusterId::kStreamResponse, ByteView(payload, length)));
}

void Coordinator::ForwardNodeFrame(const nwk::ApsDataIndication& aIndication) {
  const RxMetadata& rx = mMac.CurrentRx();
  // The frame's own SFD time when it came in one hop; a frame relayed by a
  // router is stamped with the last hop's SFD (the best this device saw).
  const TimeUs rxTime = rx.valid ? rx.sfdTime - mFormedAt : NetworkTime();
  NodeRecord* record = mNodes.FindByShort(aIndication.srcAddress);
  if (record == nullptr) record = mNodes.Upsert(aIndication.srcAddress, 0);  // Heard before it (re)joined us.
  if (record != nullptr) {
    NodeTable::RecordFrame(*record, rxTime, aIndication.lqi, rx.rssiDbm, aIndication.counter, aIndication.asdu.size);
    if (aIndication.cluster == static_cast<uint16_t>(app::ClusterId::kNodeInfo)) {
      bsn_NodeInfo info = bsn_NodeInfo_init_default;
      if (app::ParseMessage(aIndication.asdu, info) == Error::kNone) {
        NodeTable::SetLabel(*record, info.label);
        if (record->ieeeAddress == 0) record->ieeeAddress = info.ieee_address;
      } else {
        ++mCounters.malformedDropped;  // Forwarded all the same: the host sees what came.
      }
    }
  }

  bsn_NodeFrame frame = bsn_NodeFrame_init_default;
  frame.rx_time_us = static_cast<uint64_t>(rxTime);
  frame.short_address = aIndication.srcAddress;
  frame.ieee_address = record != nullptr ? record->ieeeAddress : 0;
  frame.rssi_dbm = rx.rssiDbm;
  frame.lqi = aIndication.lqi;
  frame.cluster_id = aIndication.cluster;
  frame.aps_counter = aIndication.counter;
  SendNodeFrame(frame, aIndication.asdu);
}

void Coordinator::ForwardSlotBatch(uint16_t aShortAddress, uint8_t aSequence, ByteView aBatch, int8_t aRssiDbm,
                                   uint8_t aLqi) {
  if (aBatch.size > app::kMaxAppPayload) {
    ++mCounters.malformedDropped;
    return;
  }
  ++mCounters.framesReceived;
  const TimeUs rxTime = NetworkTime();  // Handed up now (a batch may have waited for an earlier one).
  NodeRecord* record = mNodes.FindByShort(aShortAddress);
  if (record != nullptr) {
    // No APS counter on slot frames: the node table counts them without
    // a loss estimate (the host counts lost samples by their indices).
    record->lastSeen = rxTime;
    record->lqi = aLqi;
    record->rssiDbm = aRssiDbm;
    ++record->framesReceived;
    record->bytesReceived += static_cast<uint32_t>(aBatch.size);
  }
  bsn_NodeFrame frame = bsn_NodeFrame_init_default;
  frame.rx_time_us = static_cast<uint64_t>(rxTime);
  frame.short_address = aShortAddress;
  frame.ieee_address = record != nullptr ? record->ieeeAddress : 0;
  frame.rssi_dbm = aRssiDbm;
  frame.lqi = aLqi;
  frame.cluster_id = static_cast<uint16_t>(app::ClusterId::kOrientationDeltaBatch);
  frame.aps_counter = aSequence;
  SendNodeFrame(frame, aBatch);
}

void Coordinator::SendNodeFrame(bsn_NodeFrame& aFrame, ByteView aPayload) {
  aFrame.payload.size = static_cast<pb_size_t>(aPayload.size);
  std::memcpy(aFrame.payload.bytes, aPayload.data, aPayload.size);
  SendRecord(aFrame);
}

void Coordinator::HandleApsDataConfirm(uint8_t, Error aStatus) {
  if (aStatus != Error::kNone) ++mCounters.commandsFailed;
}

// --- Host link -------------------------------------------------------------------

template <typename T>
void Coordinator::SendRecord(const T& aRecord) {
  size_t length = 0;
  if (app::WriteHostLinkRecord(mFramer, aRecord, MutableByteView(mRecordScratch, sizeof(mRecordScratch)),
                               MutableByteView(mFrameScratch, sizeof(mFrameScratch)), length) != Error::kNone ||
      mOutput.Enqueue(ByteView(mFrameScratch, length)) != Error::kNone) {
    ++mCounters.recordsDropped;
    return;
  }
  ++mCounters.recordsSent;
}

void Coordinator::SendEvent(bsn_CoordinatorEvent& aEvent) {
  aEvent.time_us = static_cast<uint64_t>(NetworkTime());
  SendRecord(aEvent);
}

void Coordinator::SendAck(uint16_t aSequence, bsn_AckStatus aStatus) {
  bsn_CommandAck ack = bsn_CommandAck_init_default;
  ack.sequence = aSequence;
  ack.status = aStatus;
  SendRecord(ack);
}

void Coordinator::SendStatus(bool aWithNodes) {
  mStatus = bsn_CoordinatorStatus{};
  mStatus.channel = mChannel;
  mStatus.pan_id = mPanId;
  mStatus.network_time_us = static_cast<uint64_t>(NetworkTime());
  mStatus.permit_join = mNlme.IsPermittingJoining();
  mStatus.has_counters = true;
  mStatus.counters.frames_received = mCounters.framesReceived;
  mStatus.counters.records_sent = mCounters.recordsSent;
  mStatus.counters.records_dropped = mCounters.recordsDropped;
  mStatus.counters.malformed_dropped = mCounters.malformedDropped;
  mStatus.counters.host_commands = mCounters.hostCommands;
  mStatus.counters.host_frames_damaged = mDeframer.GetCounters().DamagedTotal() + mCounters.hostRecordsMalformed;
  mStatus.counters.joins_refused = mCounters.joinsRefused;
  if (mSecurity != nullptr) {
    const mac::SecurityCounters& security = mSecurity->Security().Counters();
    mStatus.counters.security_rejected = security.RxRejected();
    mStatus.counters.mic_failures = security.securityError;
    mStatus.counters.replays = security.counterError;
    mStatus.counters.unknown_key = security.unavailableKey;
  }
  mStatus.nodes_count = 0;
  if (aWithNodes) {
    for (const NodeRecord& record : mNodes) {
      if (!record.inUse) continue;
      bsn_NodeEntry& entry = mStatus.nodes[mStatus.nodes_count++];
      entry.short_address = record.shortAddress;
      entry.ieee_address = record.ieeeAddress;
      static_assert(sizeof(entry.label) == sizeof(record.label), "label sizes agree");
      std::memcpy(entry.label, record.label, sizeof(entry.label));
      entry.last_seen_us = static_cast<uint64_t>(record.lastSeen);
      entry.lqi = record.lqi;
      entry.rssi_dbm = record.rssiDbm;
      entry.frames_received = record.framesReceived;
      entry.frames_lost = record.framesLost;
    }
  }
  SendRecord(mStatus);
}

void Coordinator::HandleStatusTimer() {
  if (mSecurity != nullptr) mSecurity->ResendPendingKeys(mNwk);
  SendStatus(mConfig.statusIncludesNodes);
  mStatusTimer.StartIn(mConfig.statusInterval);
}

void Coordinator::FeedHostBytes(ByteView aBytes) {
  mDeframer.Feed(aBytes, [this](const app::HostLinkRecord& aRecord) { HandleHostRecord(aRecord); });
}

void Coordinator::HandleHostRecord(const app::HostLinkRecord& aRecord) {
  if (aRecord.type != static_cast<uint8_t>(app::RecordType::kHostCommand)) {
    ++mCounters.hostRecordsMalformed;  // Intact frame, but not something the host may send.
    return;
  }
  bsn_HostCommand command = bsn_HostCommand_init_default;
  if (app::ParseMessage(aRecord.body, command) != Error::kNone) {
    ++mCounters.hostRecordsMalformed;
    return;
  }
  ExecuteHostCommand(command);
}

bsn_AckStatus Coordinator::ExecuteCommission(const bsn_CommissionNode& aCommission) {
  switch (CommissionNode(aCommission.ieee_address,
                         ByteView(aCommission.install_code.bytes, aCommission.install_code.size))) {
    case Error::kNone: return bsn_AckStatus_ACK_STATUS_OK;
    case Error::kInvalidState: return bsn_AckStatus_ACK_STATUS_UNSUPPORTED;  // Built without security.
    case Error::kNoBufs: return bsn_AckStatus_ACK_STATUS_BUSY;
    default: return bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;  // Length or CRC.
  }
}

bsn_AckStatus Coordinator::ExecuteRemove(const bsn_RemoveNode& aRemove) {
  const uint64_t ieee = aRemove.ieee_address;
  bool listed = false;
  for (size_t i = 0; i < mConfig.allowListCount; ++i) listed = listed || mConfig.allowList[i] == ieee;
  const bool known = listed || mNodes.FindByIeee(ieee) != nullptr ||
                     (mSecurity != nullptr && mSecurity->IsCommissioned(ieee));
  RemoveNode(ieee);  // Revokes even a device we only heard of.
  return known ? bsn_AckStatus_ACK_STATUS_OK : bsn_AckStatus_ACK_STATUS_UNKNOWN_NODE;
}

void Coordinator::ExecuteHostCommand(const bsn_HostCommand& aCommand) {
  bsn_AckStatus status = bsn_AckStatus_ACK_STATUS_UNSUPPORTED;
  bool sendTable = false;
  switch (aCommand.which_action) {
    case bsn_HostCommand_permit_join_tag:
      status = ExecutePermitJoin(aCommand.action.permit_join);
      break;
    case bsn_HostCommand_forward_command_tag:
      status = ExecuteForward(aCommand.action.forward_command);
      break;
    case bsn_HostCommand_get_node_table_tag:
      status = bsn_AckStatus_ACK_STATUS_OK;
      sendTable = true;
      break;
    case bsn_HostCommand_set_channel_tag:
      status = ExecuteSetChannel(aCommand.action.set_channel);
      break;
    case bsn_HostCommand_commission_node_tag:
      status = ExecuteCommission(aCommand.action.commission_node);
      break;
    case bsn_HostCommand_remove_node_tag:
      status = ExecuteRemove(aCommand.action.remove_node);
      break;
    default:
      status = bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;  // No action at all.
      break;
  }
  if (status == bsn_AckStatus_ACK_STATUS_OK) ++mCounters.hostCommands;
  SendAck(aCommand.sequence, status);
  if (sendTable) SendStatus(true);
}

bsn_AckStatus Coordinator::ExecutePermitJoin(const bsn_PermitJoin& aPermit) {
  if (!mFormed) return bsn_AckStatus_ACK_STATUS_BUSY;
  const TimeUs duration = aPermit.duration_s == kPermitJoinForever ? kTimeNever : Seconds(aPermit.duration_s);
  return mNlme.PermitJoining(duration) == Error::kNone ? bsn_AckStatus_ACK_STATUS_OK
                                                        : bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;
}

Error Coordinator::SendCommand(uint16_t aShortAddress, ByteView aPayload) {
  return SendToNode(aShortAddress, app::ClusterId::kCommand, aPayload);
}

Error Coordinator::SendToNode(uint16_t aShortAddress, app::ClusterId aCluster, ByteView aPayload) {
  nwk::ApsDataRequest request;
  request.deliveryMode = nwk::ApsDeliveryMode::kUnicast;
  request.dstAddress = aShortAddress;
  request.dstEndpoint = app::kNodeEndpoint;
  request.srcEndpoint = app::kCoordinatorEndpoint;
  request.cluster = static_cast<uint16_t>(aCluster);
  request.profile = app::kProfileId;
  request.asdu = aPayload;
  request.ackRequest = mConfig.commandAckRequest;
  request.radius = mConfig.commandRadius;
  uint8_t handle = 0;
  const Error error = mAps.Send(request, handle);
  if (error == Error::kNone) {
    ++mCounters.commandsSent;
  } else {
    ++mCounters.commandsFailed;
  }
  return error;
}

bsn_AckStatus Coordinator::ExecuteForward(const bsn_ForwardCommand& aForward) {
  if (!aForward.has_command) return bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;
  uint8_t payload[bsn_Command_size] = {};
  size_t length = 0;
  if (app::WriteMessage(aForward.command, MutableByteView(payload, sizeof(payload)), length) != Error::kNone) {
    return bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;
  }
  const ByteView bytes(payload, length);
  if (aForward.short_address != nwk::kBroadcastAll) {
    if (mNodes.FindByShort(aForward.short_address) == nullptr) return bsn_AckStatus_ACK_STATUS_UNKNOWN_NODE;
    return SendCommand(aForward.short_address, bytes) == Error::kNone ? bsn_AckStatus_ACK_STATUS_OK
                                                                      : bsn_AckStatus_ACK_STATUS_BUSY;
  }
  // Every node, each by unicast: a NWK broadcast would not reach sleeping
  // nodes (they only get what waits in the indirect queue for them).
  bool allQueued = true;
  for (const NodeRecord& record : mNodes) {
    if (record.inUse && SendCommand(record.shortAddress, bytes) != Error::kNone) allQueued = false;
  }
  return allQueued ? bsn_AckStatus_ACK_STATUS_OK : bsn_AckStatus_ACK_STATUS_BUSY;
}

bsn_AckStatus Coordinator::ExecuteSetChannel(const bsn_SetChannel& aSetChannel) {
  // 802.15.4-2006 6.1.2: channels 11..26 in the 2450 MHz band.
  if (aSetChannel.channel < 11 || aSetChannel.channel > 26) return bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT;
  if (!mFormed) return bsn_AckStatus_ACK_STATUS_BUSY;
  // The PAN moves; nodes lose their parent on the old channel and find it
  // again by the NWK rejoin scan (which keeps their addresses).
  mMac.SetChannel(static_cast<uint8_t>(aSetChannel.channel));
  mChannel = static_cast<uint8_t>(aSetChannel.channel);
  bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_default;
  event.which_event = bsn_CoordinatorEvent_network_formed_tag;
  event.event.network_formed.channel = mChannel;
  event.event.network_formed.pan_id = mPanId;
  event.event.network_formed.coordinator_ieee_address = mMac.ExtendedAddress();
  SendEvent(event);
  return bsn_AckStatus_ACK_STATUS_OK;
}

}  // namespace bsn::coordinator
