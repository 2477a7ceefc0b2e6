// The decoding pipeline (decoder.hpp): find frame, check, decode, dispatch.
#include "bsn/host/decoder.hpp"

#include <array>
#include <cstring>

#include "bsn/app/host_link_frame.hpp"
#include "bsn/app/messages.hpp"
#include "fast_parse.hpp"
#include "node_stream.hpp"

namespace bsn::host {

namespace {
std::string BoundedString(const char* aText, size_t aCapacity) { return std::string(aText, strnlen(aText, aCapacity)); }
}  // namespace

double NodeSummary::RateHz() const {
  const double period = Primary().samplePeriodUs;
  return period > 0.0 ? 1e6 / period : 0.0;
}

class HostLinkDecoder::Impl {
 public:
  Impl(Sink aSink, const DecoderSettings& aSettings)
      : mSink(std::move(aSink)),
        mSettings(aSettings),
        mClock(aSettings.clock),
        mDeframer(MutableByteView(mFrameBuffer.data(), mFrameBuffer.size())) {}

  void Feed(int64_t aHostTimeUs, ByteView aBytes) {
    mCounters.bytes += aBytes.size;
    mHostTimeUs = aHostTimeUs;
    app::HostLinkRecord record;
    while (mDeframer.Poll(aBytes, record)) {
      ++mCounters.records;
      OnRecord(record);
    }
    mCounters.damagedFrames = mDeframer.GetCounters().DamagedTotal();
  }

  detail::NodeStream& Node(uint16_t aShortAddress) {
    auto it = mNodes.find(aShortAddress);
    if (it == mNodes.end()) {
      it = mNodes.emplace(aShortAddress, std::make_unique<detail::NodeStream>(aShortAddress, mSettings)).first;
    }
    return *it->second;
  }

  // The identity rule (docs/host-sdk.md): a short address only names a
  // node until the coordinator hands it to another IEEE address (a fresh
  // join after a coordinator restart can reassign them). A binding of
  // aShortAddress to another known IEEE address parks the old tracking
  // under its IEEE address, and the new IEEE address's own stream (parked,
  // or bound to its previous short address) moves here: its loss tracker
  // and sample indices continue, so a gap is counted once, on its owner.
  detail::NodeStream& Bind(uint16_t aShortAddress, uint64_t aIeeeAddress) {
    auto it = mNodes.find(aShortAddress);
    if (aIeeeAddress == 0 ||
        (it != mNodes.end() && (it->second->IeeeAddress() == 0 || it->second->IeeeAddress() == aIeeeAddress))) {
      return Node(aShortAddress);  // unknown identity, first identity learned, or the same node
    }
    if (it != mNodes.end()) {
      Park(std::move(it->second));
      mNodes.erase(it);
    }
    std::unique_ptr<detail::NodeStream> stream;
    if (auto parked = mParked.find(aIeeeAddress); parked != mParked.end()) {
      stream = std::move(parked->second);
      mParked.erase(parked);
    } else {
      for (auto active = mNodes.begin(); active != mNodes.end(); ++active) {
        if (active->second->IeeeAddress() == aIeeeAddress) {  // moved from its previous short address
          stream = std::move(active->second);
          mNodes.erase(active);
          break;
        }
      }
    }
    if (stream == nullptr) {
      stream = std::make_unique<detail::NodeStream>(aShortAddress, mSettings);
      stream->OnIdentity(aIeeeAddress);
    }
    stream->SetShortAddress(aShortAddress);
    return *mNodes.emplace(aShortAddress, std::move(stream)).first->second;
  }

  void Park(std::unique_ptr<detail::NodeStream> aStream) {
    const uint64_t ieee = aStream->IeeeAddress();
    auto parked = mParked.find(ieee);
    if (parked != mParked.end()) {
      mRetired.push_back(std::move(parked->second));  // two streams of one IEEE: keep both summaries
      parked->second = std::move(aStream);
    } else {
      mParked.emplace(ieee, std::move(aStream));
    }
  }

  std::vector<NodeSummary> Nodes() const {
    std::vector<NodeSummary> nodes;
    for (const auto& entry : mNodes) {
      nodes.push_back(entry.second->Summary());
    }
    for (const auto& entry : mParked) {
      nodes.push_back(entry.second->Summary());
    }
    for (const auto& stream : mRetired) {
      nodes.push_back(stream->Summary());
    }
    return nodes;
  }

  DecoderCounters mCounters;
  ClockMapper& Clock() { return mClock; }

 private:
  template <typename T>
  bool Parse(ByteView aBytes, T& aMessage, uint64_t& aMalformed) {
    if (app::ParseMessage(aBytes, aMessage) != Error::kNone) {
      ++aMalformed;
      return false;
    }
    return true;
  }

  void OnRecord(const app::HostLinkRecord& aRecord) {
    switch (static_cast<app::RecordType>(aRecord.type)) {
      case app::RecordType::kNodeFrame: {
        if (detail::ParseNodeFrame(aRecord.body, mFrame) == Error::kNone) {
          OnNodeFrame(mFrame);
        } else {
          ++mCounters.malformedRecords;
        }
        break;
      }
      case app::RecordType::kCoordinatorEvent: {
        bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_zero;
        if (Parse(aRecord.body, event, mCounters.malformedRecords)) {
          OnCoordinatorEvent(event);
        }
        break;
      }
      case app::RecordType::kCoordinatorStatus: {
        // Large (32 node rows): kept as a member, not on the stack.
        mStatus = bsn_CoordinatorStatus_init_zero;
        if (Parse(aRecord.body, mStatus, mCounters.malformedRecords)) {
          OnCoordinatorStatus(mStatus);
        }
        break;
      }
      case app::RecordType::kCommandAck: {
        bsn_CommandAck ack = bsn_CommandAck_init_zero;
        if (Parse(aRecord.body, ack, mCounters.malformedRecords)) {
          CommandAckUpdate update;
          update.hostTimeUs = mHostTimeUs;
          update.sequence = ack.sequence;
          update.status = ack.status;
          mSink(Event(update));
        }
        break;
      }
      default:
        ++mCounters.unknownRecordTypes;  // includes host-to-coordinator types echoed back
        break;
    }
  }

  NodeRecordHeader HeaderOf(const bsn_NodeFrame& aFrame, const detail::NodeStream& aNode) const {
    NodeRecordHeader header;
    header.shortAddress = aFrame.short_address;
    header.ieeeAddress = aNode.IeeeAddress();
    header.networkTimeUs = static_cast<int64_t>(aFrame.rx_time_us);
    header.hostTimeUs = mClock.ToHostUs(header.networkTimeUs);
    return header;
  }

  void OnNodeFrame(const bsn_NodeFrame& aFrame) {
    mClock.AddObservation(static_cast<int64_t>(aFrame.rx_time_us), mHostTimeUs);
    detail::NodeStream& node = Bind(aFrame.short_address, aFrame.ieee_address);
    node.OnFrame(aFrame);
    const ByteView payload(aFrame.payload.bytes, aFrame.payload.size);
    switch (static_cast<app::ClusterId>(aFrame.cluster_id)) {
      case app::ClusterId::kOrientationBatch: {
        if (detail::ParseOrientationBatch(payload, mOrientation) == Error::kNone) {
          node.OnOrientation(aFrame, mOrientation, mHostTimeUs, mClock, mSink, mCounters);
        } else {
          ++mCounters.malformedPayloads;
        }
        break;
      }
      case app::ClusterId::kOrientationDeltaBatch: {
        bsn_OrientationDeltaBatch batch = bsn_OrientationDeltaBatch_init_zero;
        if (Parse(payload, batch, mCounters.malformedPayloads)) {
          node.OnOrientationDelta(aFrame, batch, mClock, mSink, mCounters);
        }
        break;
      }
      case app::ClusterId::kRawBatch: {
        bsn_RawBatch batch = bsn_RawBatch_init_zero;
        if (Parse(payload, batch, mCounters.malformedPayloads)) {
          node.OnRaw(aFrame, batch, mClock, mSink, mCounters);
        }
        break;
      }
      case app::ClusterId::kCalibrationState: {
        bsn_CalibrationState state = bsn_CalibrationState_init_zero;
        if (Parse(payload, state, mCounters.malformedPayloads)) {
          CalibrationUpdate update;
          update.header = HeaderOf(aFrame, node);
          update.phase = state.phase;
          update.binsFilled = state.bins_filled;
          update.sampleCount = state.sample_count;
          update.hasFit = state.hard_iron_ut_count == 3 && state.soft_iron_inverse_count == 6;
          for (size_t i = 0; i < state.hard_iron_ut_count && i < 3; ++i) update.hardIronUt[i] = state.hard_iron_ut[i];
          for (size_t i = 0; i < state.soft_iron_inverse_count && i < 6; ++i) {
            update.softIronInverse[i] = state.soft_iron_inverse[i];
          }
          update.fieldStrengthUt = state.field_strength_ut;
          update.fitErrorPercent = state.fit_error_percent;
          update.solver = state.solver;
          update.fitAgeS = state.fit_age_s;
          node.OnCalibration(update);
          mSink(Event(update));
        }
        break;
      }
      case app::ClusterId::kNodeStatus: {
        bsn_NodeStatus status = bsn_NodeStatus_init_zero;
        if (Parse(payload, status, mCounters.malformedPayloads)) {
          NodeStatusUpdate update;
          update.header = HeaderOf(aFrame, node);
          update.batteryMv = status.battery_mv;
          update.uptimeS = status.uptime_s;
          update.macFramesSent = status.mac.frames_sent;
          update.macRetries = status.mac.retries;
          update.macCcaFailures = status.mac.cca_failures;
          update.macNoAckDrops = status.mac.no_ack_drops;
          update.macQueueDrops = status.mac.queue_drops;
          update.streamMode = status.stream_mode;
          update.streamRateHz = status.stream_rate_hz;
          update.streaming = status.streaming;
          update.parentShortAddress = status.parent_short_address;
          update.parentLqi = status.parent_lqi;
          update.slotStream = status.slot_stream;
          node.OnStatus(update);
          mSink(Event(update));
        }
        break;
      }
      case app::ClusterId::kNodeInfo: {
        bsn_NodeInfo info = bsn_NodeInfo_init_zero;
        if (Parse(payload, info, mCounters.malformedPayloads)) {
          detail::NodeStream& owner = Bind(aFrame.short_address, info.ieee_address);
          NodeInfoUpdate update;
          update.header = HeaderOf(aFrame, owner);
          if (info.ieee_address != 0) update.header.ieeeAddress = info.ieee_address;
          update.firmwareVersion = BoundedString(info.firmware_version, sizeof(info.firmware_version));
          update.accelModel = BoundedString(info.accel_model, sizeof(info.accel_model));
          update.gyroModel = BoundedString(info.gyro_model, sizeof(info.gyro_model));
          update.magModel = BoundedString(info.mag_model, sizeof(info.mag_model));
          update.label = BoundedString(info.label, sizeof(info.label));
          owner.OnInfo(update);
          mSink(Event(update));
        }
        break;
      }
      case app::ClusterId::kCommandResponse: {
        bsn_CommandResponse response = bsn_CommandResponse_init_zero;
        if (Parse(payload, response, mCounters.malformedPayloads)) {
          CommandResponseUpdate update;
          update.header = HeaderOf(aFrame, node);
          update.sequence = response.sequence;
          update.type = response.type;
          update.status = response.status;
          mSink(Event(update));
        }
        break;
      }
      default:
        ++mCounters.unknownClusters;
        break;
    }
  }

  void OnCoordinatorEvent(const bsn_CoordinatorEvent& aEvent) {
    CoordinatorEventUpdate update;
    update.networkTimeUs = static_cast<int64_t>(aEvent.time_us);
    update.hostTimeUs = mClock.ToHostUs(update.networkTimeUs);
    switch (aEvent.which_event) {
      case bsn_CoordinatorEvent_network_formed_tag:
        update.kind = CoordinatorEventUpdate::Kind::kNetworkFormed;
        update.channel = aEvent.event.network_formed.channel;
        update.panId = aEvent.event.network_formed.pan_id;
        update.ieeeAddress = aEvent.event.network_formed.coordinator_ieee_address;
        break;
      case bsn_CoordinatorEvent_node_joined_tag:
        update.kind = CoordinatorEventUpdate::Kind::kNodeJoined;
        update.shortAddress = aEvent.event.node_joined.short_address;
        update.ieeeAddress = aEvent.event.node_joined.ieee_address;
        Bind(update.shortAddress, update.ieeeAddress);
        break;
      case bsn_CoordinatorEvent_node_left_tag:
        update.kind = CoordinatorEventUpdate::Kind::kNodeLeft;
        update.shortAddress = aEvent.event.node_left.short_address;
        update.ieeeAddress = aEvent.event.node_left.ieee_address;
        update.leaveReason = aEvent.event.node_left.reason;
        break;
      case bsn_CoordinatorEvent_node_rejoined_tag:
        update.kind = CoordinatorEventUpdate::Kind::kNodeRejoined;
        update.shortAddress = aEvent.event.node_rejoined.short_address;
        update.ieeeAddress = aEvent.event.node_rejoined.ieee_address;
        update.previousShortAddress = aEvent.event.node_rejoined.previous_short_address;
        Bind(update.shortAddress, update.ieeeAddress);
        break;
      default:
        break;
    }
    mSink(Event(update));
  }

  void OnCoordinatorStatus(const bsn_CoordinatorStatus& aStatus) {
    mClock.AddObservation(static_cast<int64_t>(aStatus.network_time_us), mHostTimeUs);
    CoordinatorStatusUpdate update;
    update.networkTimeUs = static_cast<int64_t>(aStatus.network_time_us);
    update.hostTimeUs = mClock.ToHostUs(update.networkTimeUs);
    update.channel = aStatus.channel;
    update.panId = aStatus.pan_id;
    update.permitJoin = aStatus.permit_join;
    update.framesReceived = aStatus.counters.frames_received;
    update.recordsSent = aStatus.counters.records_sent;
    update.recordsDropped = aStatus.counters.records_dropped;
    update.malformedDropped = aStatus.counters.malformed_dropped;
    update.securityRejected = aStatus.counters.security_rejected;
    update.micFailures = aStatus.counters.mic_failures;
    update.replays = aStatus.counters.replays;
    update.unknownKey = aStatus.counters.unknown_key;
    update.joinsRefused = aStatus.counters.joins_refused;
    for (pb_size_t i = 0; i < aStatus.nodes_count; ++i) {
      const bsn_NodeEntry& entry = aStatus.nodes[i];
      CoordinatorNode node;
      node.shortAddress = entry.short_address;
      node.ieeeAddress = entry.ieee_address;
      node.label = BoundedString(entry.label, sizeof(entry.label));
      node.lastSeenUs = static_cast<int64_t>(entry.last_seen_us);
      node.lqi = entry.lqi;
      node.rssiDbm = entry.rssi_dbm;
      node.framesReceived = entry.frames_received;
      node.framesLost = entry.frames_lost;
      update.nodes.push_back(node);
      if (!node.label.empty()) {
        NodeInfoUpdate info;
        info.label = node.label;
        info.header.ieeeAddress = node.ieeeAddress;
        Bind(node.shortAddress, node.ieeeAddress).OnInfo(info);
      } else if (mNodes.count(node.shortAddress) != 0) {
        Bind(node.shortAddress, node.ieeeAddress);  // rebinds a tracked address, adds no stream
      }
    }
    mSink(Event(std::move(update)));
  }

  Sink mSink;
  DecoderSettings mSettings;
  ClockMapper mClock;
  std::array<uint8_t, app::kHostLinkMaxEncodedLength> mFrameBuffer{};
  app::HostLinkDeframer mDeframer;
  std::map<uint16_t, std::unique_ptr<detail::NodeStream>> mNodes;  // bound: short address -> its node now
  std::map<uint64_t, std::unique_ptr<detail::NodeStream>> mParked;  // IEEE -> stream whose address was reassigned
  std::vector<std::unique_ptr<detail::NodeStream>> mRetired;
  bsn_CoordinatorStatus mStatus = bsn_CoordinatorStatus_init_zero;
  // The hot-path messages, parsed in place record after record.
  bsn_NodeFrame mFrame = bsn_NodeFrame_init_zero;
  bsn_OrientationBatch mOrientation = bsn_OrientationBatch_init_zero;
  int64_t mHostTimeUs = 0;
};

HostLinkDecoder::HostLinkDecoder(Sink aSink, const DecoderSettings& aSettings)
    : mImpl(std::make_unique<Impl>(std::move(aSink), aSettings)) {}

HostLinkDecoder::~HostLinkDecoder() = default;

void HostLinkDecoder::Feed(int64_t aHostTimeUs, ByteView aBytes) { mImpl->Feed(aHostTimeUs, aBytes); }

void HostLinkDecoder::StartReferenceFrame(uint16_t aShortAddress, size_t aSamples) {
  mImpl->Node(aShortAddress).StartReferenceFrame(aSamples);
}

std::vector<NodeSummary> HostLinkDecoder::Nodes() const { return mImpl->Nodes(); }
const DecoderCounters& HostLinkDecoder::Counters() const { return mImpl->mCounters; }
const ClockMapper& HostLinkDecoder::Clock() const { return const_cast<Impl&>(*mImpl).Clock(); }

const char* EventName(const Event& aEvent) {
  static constexpr const char* kNames[] = {"orientation",      "raw",               "calibration",
                                           "node_status",      "node_info",         "command_response",
                                           "coordinator_event", "coordinator_status", "command_ack"};
  return kNames[aEvent.index()];
}

}  // namespace bsn::host
