// The coordinator application in virtual time over the simulated medium: a
// CoordinatorDevice and TestNodes on SimRadios. Every record on the host
// link is decoded with app_profile's deframer and checked against what the
// nodes sent and what the medium says happened on the air.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "bsn/app/host_link_frame.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/phy_constants.hpp"
#include "test_node.hpp"

namespace bsn::coordinator::test {
namespace {

constexpr uint8_t kChannel = 15;
constexpr uint32_t kChannelMask = 1u << kChannel;
constexpr uint64_t kCoordinatorIeee = 0x00124b0000c00001ULL;
constexpr uint64_t kNodeIeeeBase = 0x00124b0000a00000ULL;
// These tests check the application's logic against frames read off the
// air (payloads, RSSI, timing), so the coordinator runs without MAC
// security here; the secured composition (admission, key transport, every
// attack) is tested in tests/security_attacks and the unit tests below.
const CoordinatorDeviceSecurity kInClear{false};

// The host side of the link: keeps every byte the coordinator wrote.
struct CaptureSink final : HostLinkSink {
  std::vector<uint8_t> bytes;
  size_t limit = SIZE_MAX;  // Octets accepted per Write (a slow UART).
  size_t Write(ByteView aBytes) override {
    const size_t n = std::min(limit, aBytes.size);
    bytes.insert(bytes.end(), aBytes.data, aBytes.data + n);
    return n;
  }
};

// What the medium saw: the SHR start and PSDU of every frame, and each
// intact delivery to the coordinator's radio.
struct AirRecorder final : phy::MediumObserver {
  struct Tx {
    uint32_t node;
    TimeUs start;
    std::vector<uint8_t> psdu;
  };
  struct Delivery {
    uint32_t txNode;
    TimeUs sfdTime;
    int8_t rssiDbm;
    uint8_t lqi;
    std::vector<uint8_t> psdu;
  };
  uint32_t coordinatorNode = 0;
  std::map<uint32_t, Tx> frames;  // By signal id.
  std::vector<Delivery> toCoordinator;

  void HandleTxStart(const phy::TxTrace& aTx) override {
    if (!aTx.isFrame) return;
    frames[aTx.signalId] = Tx{aTx.node, aTx.start, std::vector<uint8_t>(aTx.psdu, aTx.psdu + aTx.length)};
  }
  void HandleRxOutcome(const phy::RxTrace& aRx) override {
    if (aRx.rxNode != coordinatorNode || aRx.outcome != phy::RxOutcome::kDelivered || aRx.bitErrors != 0) return;
    const auto it = frames.find(aRx.signalId);
    if (it == frames.end()) return;
    // The SFD ends kShrLength octets after the SHR starts (802.15.4-2006 6.3.1).
    toCoordinator.push_back(Delivery{aRx.txNode, it->second.start + phy::kShrLength * phy::kByteUs, aRx.rssiDbm,
                                     aRx.lqi, it->second.psdu});
  }
};

struct Records {
  std::vector<bsn_NodeFrame> nodeFrames;
  std::vector<bsn_CoordinatorEvent> events;
  std::vector<bsn_CoordinatorStatus> statuses;
  std::vector<bsn_CommandAck> acks;
  std::vector<uint8_t> sequences;
  uint32_t undecodable = 0;
};

Records DecodeHostStream(const std::vector<uint8_t>& aBytes, app::HostLinkCounters* aCounters = nullptr) {
  Records records;
  std::vector<uint8_t> buffer(app::kHostLinkMaxEncodedLength);
  app::HostLinkDeframer deframer(MutableByteView(buffer.data(), buffer.size()));
  deframer.Feed(ByteView(aBytes.data(), aBytes.size()), [&](const app::HostLinkRecord& aRecord) {
    records.sequences.push_back(aRecord.sequence);
    bool ok = false;
    switch (static_cast<app::RecordType>(aRecord.type)) {
      case app::RecordType::kNodeFrame: {
        bsn_NodeFrame frame = bsn_NodeFrame_init_default;
        ok = app::ParseMessage(aRecord.body, frame) == Error::kNone;
        if (ok) records.nodeFrames.push_back(frame);
        break;
      }
      case app::RecordType::kCoordinatorEvent: {
        bsn_CoordinatorEvent event = bsn_CoordinatorEvent_init_default;
        ok = app::ParseMessage(aRecord.body, event) == Error::kNone;
        if (ok) records.events.push_back(event);
        break;
      }
      case app::RecordType::kCoordinatorStatus: {
        auto status = std::make_unique<bsn_CoordinatorStatus>();
        *status = bsn_CoordinatorStatus{};
        ok = app::ParseMessage(aRecord.body, *status) == Error::kNone;
        if (ok) records.statuses.push_back(*status);
        break;
      }
      case app::RecordType::kCommandAck: {
        bsn_CommandAck ack = bsn_CommandAck_init_default;
        ok = app::ParseMessage(aRecord.body, ack) == Error::kNone;
        if (ok) records.acks.push_back(ack);
        break;
      }
      default:
        break;
    }
    if (!ok) ++records.undecodable;
  });
  if (aCounters != nullptr) *aCounters = deframer.GetCounters();
  return records;
}

std::vector<uint8_t> HostFrame(const bsn_HostCommand& aCommand, app::HostLinkFramer& aFramer) {
  std::vector<uint8_t> scratch(app::kMaxRecordLength);
  std::vector<uint8_t> out(app::CalculateHostLinkFrameMaxLength(app::kMaxRecordLength));
  size_t length = 0;
  EXPECT_EQ(app::WriteHostLinkRecord(aFramer, aCommand, MutableByteView(scratch.data(), scratch.size()),
                                     MutableByteView(out.data(), out.size()), length),
            Error::kNone);
  out.resize(length);
  return out;
}

bool Contains(const std::vector<uint8_t>& aHaystack, const uint8_t* aNeedle, size_t aLength) {
  return std::search(aHaystack.begin(), aHaystack.end(), aNeedle, aNeedle + aLength) != aHaystack.end();
}

class CoordinatorTest : public ::testing::Test {
 protected:
  CoordinatorTest()
      : scheduler(11),
        medium(scheduler, 11),
        coordinatorRadio(medium, phy::Position{0, 0, 0}),
        device(scheduler, coordinatorRadio, scheduler.CreateRng(1), scheduler.CreateRng(2), kCoordinatorIeee, sink,
               kInClear) {
    air.coordinatorNode = coordinatorRadio.NodeId();
    medium.AddObserver(&air);
  }

  TestNode& AddNode(bool aRxOnWhenIdle) {
    const size_t index = nodes.size();
    nodes.push_back(std::make_unique<TestNode>(scheduler, medium, phy::Position{1.0 + 0.3 * index, 0.5, 0},
                                               100 + 10 * index, kNodeIeeeBase + index, aRxOnWhenIdle));
    // Fixed, strong links: 60 dB between every pair.
    std::vector<uint32_t> ids{coordinatorRadio.NodeId()};
    for (const auto& node : nodes) ids.push_back(node->radio.NodeId());
    for (size_t i = 0; i < ids.size(); ++i) {
      for (size_t j = i + 1; j < ids.size(); ++j) medium.SetLinkPathLoss(ids[i], ids[j], 60.0 + 2.0 * j);
    }
    return *nodes.back();
  }

  void Form(CoordinatorConfig aConfig = {}) {
    aConfig.nlme.channelMask = kChannelMask;
    ASSERT_EQ(device.App().Start(aConfig), Error::kNone);
    scheduler.RunFor(Seconds(2));
    ASSERT_TRUE(device.App().IsFormed());
  }

  void JoinAll() {
    for (auto& node : nodes) {
      ASSERT_EQ(node->Join(kChannelMask), Error::kNone);
      scheduler.RunFor(Seconds(3));
    }
  }

  TimeUs FormedAt() { return scheduler.Now() - device.App().NetworkTime(); }

  // Checks one NodeFrame against the medium: a delivery to the coordinator
  // from that node's radio, with its SFD at the reported network time,
  // carrying the payload, with the reported RSSI and LQI.
  void ExpectMatchesAir(const bsn_NodeFrame& aFrame, const TestNode& aNode) {
    const TimeUs sfd = static_cast<TimeUs>(aFrame.rx_time_us) + FormedAt();
    const auto it = std::find_if(air.toCoordinator.begin(), air.toCoordinator.end(), [&](const auto& aDelivery) {
      return aDelivery.txNode == aNode.radio.NodeId() && aDelivery.sfdTime == sfd;
    });
    ASSERT_NE(it, air.toCoordinator.end()) << "no frame from the node with its SFD at " << sfd;
    EXPECT_TRUE(Contains(it->psdu, aFrame.payload.bytes, aFrame.payload.size));
    EXPECT_EQ(aFrame.rssi_dbm, it->rssiDbm);
    EXPECT_EQ(aFrame.lqi, it->lqi);
  }

  VirtualScheduler scheduler;
  phy::Medium medium;
  AirRecorder air;
  CaptureSink sink;
  phy::SimRadio coordinatorRadio;
  CoordinatorDevice device;
  std::vector<std::unique_ptr<TestNode>> nodes;
};

bsn_OrientationBatch MakeBatch(uint32_t aFirstIndex) {
  bsn_OrientationBatch batch = bsn_OrientationBatch_init_default;
  batch.first_sample_index = aFirstIndex;
  batch.sample_period_us = 10000;
  batch.first_sample_time_us = 1000000 + aFirstIndex * 10000ULL;
  batch.representation = bsn_Representation_REPRESENTATION_QUATERNION;
  batch.samples_count = 6;
  for (size_t i = 0; i < 6; ++i) batch.samples[i] = static_cast<int16_t>(100 * (i + 1) + aFirstIndex);
  batch.dropped_components = 0;
  return batch;
}

TEST_F(CoordinatorTest, FormsNetworkAndReportsIt) {
  Form();
  const Records records = DecodeHostStream(sink.bytes);
  ASSERT_FALSE(records.events.empty());
  const bsn_CoordinatorEvent& formed = records.events.front();
  ASSERT_EQ(formed.which_event, bsn_CoordinatorEvent_network_formed_tag);
  EXPECT_EQ(formed.event.network_formed.channel, kChannel);
  EXPECT_EQ(formed.event.network_formed.pan_id, device.App().PanId());
  EXPECT_EQ(formed.event.network_formed.coordinator_ieee_address, kCoordinatorIeee);
  EXPECT_EQ(formed.time_us, 0u);
  EXPECT_EQ(coordinatorRadio.GetChannel(), kChannel);
  EXPECT_EQ(device.Mac().Pib().panId, device.App().PanId());
  EXPECT_LE(device.App().PanId(), 0x3fff);
  EXPECT_TRUE(device.Nlme().IsPermittingJoining());
  EXPECT_EQ(records.undecodable, 0u);
}

TEST_F(CoordinatorTest, ForwardsEveryNodeFrameWithAirTimesAddressesAndPayloads) {
  AddNode(true);
  AddNode(true);
  AddNode(false);  // Polling node.
  Form();
  JoinAll();
  for (auto& node : nodes) ASSERT_EQ(node->joinResults, std::vector<Error>{Error::kNone});

  const char* labels[] = {"thigh_r", "shank_r", "pelvis"};
  for (size_t i = 0; i < nodes.size(); ++i) {
    bsn_NodeInfo info = bsn_NodeInfo_init_default;
    info.ieee_address = kNodeIeeeBase + i;
    std::strcpy(info.firmware_version, "0.1.0");
    std::strcpy(info.label, labels[i]);
    ASSERT_EQ(nodes[i]->Send(info), Error::kNone);
    scheduler.RunFor(Milliseconds(30));
  }
  for (uint32_t round = 0; round < 5; ++round) {
    for (auto& node : nodes) {
      ASSERT_EQ(node->Send(MakeBatch(round * 6)), Error::kNone);
      scheduler.RunFor(Milliseconds(20));
    }
  }
  scheduler.RunFor(Seconds(1));

  const Records records = DecodeHostStream(sink.bytes);
  EXPECT_EQ(records.undecodable, 0u);
  // Joins, in order, with the addresses the NLME gave.
  std::vector<bsn_CoordinatorEvent> joins;
  for (const auto& event : records.events) {
    if (event.which_event == bsn_CoordinatorEvent_node_joined_tag) joins.push_back(event);
  }
  ASSERT_EQ(joins.size(), nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(joins[i].event.node_joined.ieee_address, kNodeIeeeBase + i);
    EXPECT_EQ(joins[i].event.node_joined.short_address, nodes[i]->shortAddress);
  }

  // Every frame sent arrives exactly once, from the right node, with the
  // air's SFD time, RSSI and LQI.
  size_t sent = 0;
  for (const auto& node : nodes) sent += node->sentPayloads.size();
  ASSERT_EQ(records.nodeFrames.size(), sent);
  std::map<uint16_t, size_t> nextPayload;
  for (const bsn_NodeFrame& frame : records.nodeFrames) {
    const auto node = std::find_if(nodes.begin(), nodes.end(),
                                   [&](const auto& aNode) { return aNode->shortAddress == frame.short_address; });
    ASSERT_NE(node, nodes.end());
    EXPECT_EQ(frame.ieee_address, (*node)->mac.GetExtendedAddress());
    const std::vector<uint8_t>& expected = (*node)->sentPayloads.at(nextPayload[frame.short_address]++);
    ASSERT_EQ(std::vector<uint8_t>(frame.payload.bytes, frame.payload.bytes + frame.payload.size), expected);
    EXPECT_EQ(frame.cluster_id, nextPayload[frame.short_address] == 1
                                    ? static_cast<uint32_t>(app::ClusterId::kNodeInfo)
                                    : static_cast<uint32_t>(app::ClusterId::kOrientationBatch));
    ExpectMatchesAir(frame, **node);
  }
  // Strictly increasing rx times across the stream (one receiver).
  for (size_t i = 1; i < records.nodeFrames.size(); ++i) {
    EXPECT_GT(records.nodeFrames[i].rx_time_us, records.nodeFrames[i - 1].rx_time_us);
  }
  // Host-link sequence numbers count up by one per record.
  for (size_t i = 1; i < records.sequences.size(); ++i) {
    EXPECT_EQ(records.sequences[i], static_cast<uint8_t>(records.sequences[i - 1] + 1));
  }

  // The node table has the labels and counters.
  for (size_t i = 0; i < nodes.size(); ++i) {
    NodeRecord* row = const_cast<NodeTable&>(device.App().Nodes()).FindByIeee(kNodeIeeeBase + i);
    ASSERT_NE(row, nullptr);
    EXPECT_STREQ(row->label, labels[i]);
    EXPECT_EQ(row->framesReceived, 6u);
    EXPECT_EQ(row->framesLost, 0u);
    EXPECT_EQ(row->joinCount, 1u);
    EXPECT_EQ(row->rxOnWhenIdle, i != 2);
  }
  EXPECT_EQ(device.App().Counters().framesReceived, sent);
}

TEST_F(CoordinatorTest, AllowListRefusesOtherDevices) {
  AddNode(true);
  AddNode(true);
  CoordinatorConfig config;
  config.allowListEnabled = true;
  config.allowList[0] = kNodeIeeeBase + 1;
  config.allowListCount = 1;
  Form(config);
  JoinAll();
  scheduler.RunFor(Seconds(3));

  EXPECT_EQ(nodes[1]->joinResults, std::vector<Error>{Error::kNone});
  ASSERT_FALSE(nodes[0]->joinResults.empty());
  EXPECT_NE(nodes[0]->joinResults.front(), Error::kNone);
  EXPECT_FALSE(nodes[0]->nlme.IsJoined());
  EXPECT_GE(device.App().Counters().joinsRefused, 1u);
  EXPECT_GE(device.Adapter().Counters().associationsRefused, 1u);

  const Records records = DecodeHostStream(sink.bytes);
  size_t joined = 0;
  for (const auto& event : records.events) {
    if (event.which_event != bsn_CoordinatorEvent_node_joined_tag) continue;
    ++joined;
    EXPECT_EQ(event.event.node_joined.ieee_address, kNodeIeeeBase + 1);
  }
  EXPECT_EQ(joined, 1u);
  EXPECT_EQ(device.App().Nodes().Count(), 1u);
}

TEST_F(CoordinatorTest, HostCommandReachesPollingNodeAndResponseComesBack) {
  AddNode(true);
  TestNode& sleepy = AddNode(false);
  sleepy.pollInterval = Milliseconds(400);
  Form();
  JoinAll();
  ASSERT_TRUE(sleepy.nlme.IsJoined());
  scheduler.RunFor(Milliseconds(100));
  const size_t before = sink.bytes.size();
  const uint32_t pollsBefore = sleepy.polls;

  bsn_HostCommand command = bsn_HostCommand_init_default;
  command.sequence = 4242;
  command.which_action = bsn_HostCommand_forward_command_tag;
  command.action.forward_command.short_address = sleepy.shortAddress;
  command.action.forward_command.has_command = true;
  command.action.forward_command.command.sequence = 77;
  command.action.forward_command.command.which_action = bsn_Command_set_rate_tag;
  command.action.forward_command.command.action.set_rate.rate_hz = 50;
  app::HostLinkFramer hostFramer;
  const std::vector<uint8_t> frame = HostFrame(command, hostFramer);
  const TimeUs sentAt = scheduler.Now();
  device.App().FeedHostBytes(ByteView(frame.data(), frame.size()));

  // Acknowledged at once; delivered only when the node polls.
  Records records = DecodeHostStream(std::vector<uint8_t>(sink.bytes.begin() + before, sink.bytes.end()));
  ASSERT_EQ(records.acks.size(), 1u);
  EXPECT_EQ(records.acks[0].sequence, 4242u);
  EXPECT_EQ(records.acks[0].status, bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(device.Mac().PendingTransactions(), 1u);
  EXPECT_TRUE(sleepy.commands.empty());

  scheduler.RunFor(Seconds(1));
  ASSERT_EQ(sleepy.commands.size(), 1u);
  EXPECT_EQ(sleepy.commands[0].sequence, 77u);
  ASSERT_EQ(sleepy.commands[0].which_action, bsn_Command_set_rate_tag);
  EXPECT_EQ(sleepy.commands[0].action.set_rate.rate_hz, 50u);
  EXPECT_GT(sleepy.polls, pollsBefore);
  EXPECT_GT(sleepy.commandTimes[0], sentAt);
  EXPECT_GE(device.Adapter().Counters().txIndirect, 1u);
  EXPECT_TRUE(nodes[0]->commands.empty());

  records = DecodeHostStream(sink.bytes);
  const auto response = std::find_if(records.nodeFrames.begin(), records.nodeFrames.end(), [](const auto& aFrame) {
    return aFrame.cluster_id == static_cast<uint32_t>(app::ClusterId::kCommandResponse);
  });
  ASSERT_NE(response, records.nodeFrames.end());
  EXPECT_EQ(response->short_address, sleepy.shortAddress);
  EXPECT_EQ(response->ieee_address, sleepy.mac.GetExtendedAddress());
  bsn_CommandResponse decoded = bsn_CommandResponse_init_default;
  ASSERT_EQ(app::ParseMessage(ByteView(response->payload.bytes, response->payload.size), decoded), Error::kNone);
  EXPECT_EQ(decoded.sequence, 77u);
  EXPECT_EQ(decoded.type, bsn_CommandType_COMMAND_TYPE_SET_RATE);
  EXPECT_EQ(decoded.status, bsn_CommandStatus_COMMAND_STATUS_OK);
  ExpectMatchesAir(*response, sleepy);
}

TEST_F(CoordinatorTest, ForwardToAllAndUnknownNode) {
  AddNode(true);
  AddNode(false);
  Form();
  JoinAll();
  app::HostLinkFramer hostFramer;
  bsn_HostCommand command = bsn_HostCommand_init_default;
  command.sequence = 1;
  command.which_action = bsn_HostCommand_forward_command_tag;
  command.action.forward_command.short_address = 0xffff;
  command.action.forward_command.has_command = true;
  command.action.forward_command.command.sequence = 9;
  command.action.forward_command.command.which_action = bsn_Command_start_streaming_tag;
  std::vector<uint8_t> bytes = HostFrame(command, hostFramer);
  command.sequence = 2;
  command.action.forward_command.short_address = 0x4321;  // Nobody.
  const std::vector<uint8_t> unknown = HostFrame(command, hostFramer);
  bytes.insert(bytes.end(), unknown.begin(), unknown.end());
  device.App().FeedHostBytes(ByteView(bytes.data(), bytes.size()));
  scheduler.RunFor(Seconds(1));

  for (auto& node : nodes) {
    ASSERT_EQ(node->commands.size(), 1u) << "node " << node->shortAddress << " sent " << device.App().Counters().commandsSent
                                         << " failed " << device.App().Counters().commandsFailed << " txd "
                                         << device.Adapter().Counters().txDirect << " txi "
                                         << device.Adapter().Counters().txIndirect << " txfail "
                                         << device.Adapter().Counters().txFailures;
    EXPECT_EQ(node->commands[0].which_action, bsn_Command_start_streaming_tag);
  }
  const Records records = DecodeHostStream(sink.bytes);
  ASSERT_EQ(records.acks.size(), 2u);
  EXPECT_EQ(records.acks[0].status, bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(records.acks[1].sequence, 2u);
  EXPECT_EQ(records.acks[1].status, bsn_AckStatus_ACK_STATUS_UNKNOWN_NODE);
  size_t responses = 0;
  for (const auto& frame : records.nodeFrames) {
    responses += frame.cluster_id == static_cast<uint32_t>(app::ClusterId::kCommandResponse) ? 1 : 0;
  }
  EXPECT_EQ(responses, nodes.size());
}

TEST_F(CoordinatorTest, MalformedHostInputIsCountedAndDropped) {
  AddNode(true);
  Form();
  JoinAll();
  bsn_NodeInfo info = bsn_NodeInfo_init_default;
  std::strcpy(info.label, "wrist_l");
  ASSERT_EQ(nodes[0]->Send(info), Error::kNone);
  scheduler.RunFor(Milliseconds(100));

  app::HostLinkFramer hostFramer;
  std::vector<uint8_t> stream = {0x13, 0x37, 0x00, 0xff, 0xfe, 0x42};  // Garbage, one delimited chunk.
  bsn_HostCommand getTable = bsn_HostCommand_init_default;
  getTable.sequence = 10;
  getTable.which_action = bsn_HostCommand_get_node_table_tag;
  std::vector<uint8_t> corrupt = HostFrame(getTable, hostFramer);
  corrupt[corrupt.size() / 2] ^= 0x10;  // CRC error.
  stream.insert(stream.end(), corrupt.begin(), corrupt.end());
  // An intact frame of a coordinator-to-host type, and an intact HostCommand
  // frame whose body is not protobuf.
  uint8_t out[64];
  size_t length = 0;
  const uint8_t junk[] = {0xff, 0xff, 0xff};
  ASSERT_EQ(app::WriteHostLinkFrame(static_cast<uint8_t>(app::RecordType::kNodeFrame), 5, ByteView(junk, 3),
                                    MutableByteView(out, sizeof(out)), length),
            Error::kNone);
  stream.insert(stream.end(), out, out + length);
  ASSERT_EQ(app::WriteHostLinkFrame(static_cast<uint8_t>(app::RecordType::kHostCommand), 6, ByteView(junk, 3),
                                    MutableByteView(out, sizeof(out)), length),
            Error::kNone);
  stream.insert(stream.end(), out, out + length);
  // A HostCommand with an invalid channel: parses, refused with an ack.
  bsn_HostCommand badChannel = bsn_HostCommand_init_default;
  badChannel.sequence = 11;
  badChannel.which_action = bsn_HostCommand_set_channel_tag;
  badChannel.action.set_channel.channel = 30;
  const std::vector<uint8_t> bad = HostFrame(badChannel, hostFramer);
  stream.insert(stream.end(), bad.begin(), bad.end());
  // Then a good one.
  getTable.sequence = 12;
  const std::vector<uint8_t> good = HostFrame(getTable, hostFramer);
  stream.insert(stream.end(), good.begin(), good.end());

  const size_t before = sink.bytes.size();
  // Byte by byte, as a UART delivers it.
  for (uint8_t byte : stream) device.App().FeedHostBytes(ByteView(&byte, 1));

  EXPECT_EQ(device.App().HostInputCounters().crcErrors, 1u);
  EXPECT_GE(device.App().HostInputCounters().DamagedTotal(), 2u);  // Garbage chunk and CRC error.
  EXPECT_EQ(device.App().Counters().hostRecordsMalformed, 2u);
  EXPECT_EQ(device.App().Counters().hostCommands, 1u);

  const Records records = DecodeHostStream(std::vector<uint8_t>(sink.bytes.begin() + before, sink.bytes.end()));
  ASSERT_EQ(records.acks.size(), 2u);
  EXPECT_EQ(records.acks[0].sequence, 11u);
  EXPECT_EQ(records.acks[0].status, bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(records.acks[1].sequence, 12u);
  EXPECT_EQ(records.acks[1].status, bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(coordinatorRadio.GetChannel(), kChannel);
  ASSERT_EQ(records.statuses.size(), 1u);
  const bsn_CoordinatorStatus& status = records.statuses[0];
  EXPECT_EQ(status.channel, kChannel);
  EXPECT_EQ(status.pan_id, device.App().PanId());
  ASSERT_EQ(status.nodes_count, 1u);
  EXPECT_EQ(status.nodes[0].short_address, nodes[0]->shortAddress);
  EXPECT_EQ(status.nodes[0].ieee_address, kNodeIeeeBase);
  EXPECT_STREQ(status.nodes[0].label, "wrist_l");
  EXPECT_EQ(status.nodes[0].frames_received, 1u);
  EXPECT_EQ(status.counters.host_frames_damaged, device.App().HostInputCounters().DamagedTotal() + 2);
}

TEST_F(CoordinatorTest, PeriodicStatusAndPermitJoinCommand) {
  CoordinatorConfig config;
  config.statusInterval = Milliseconds(500);
  config.initialPermitJoin = 0;
  Form(config);
  EXPECT_FALSE(device.Nlme().IsPermittingJoining());
  TestNode& late = AddNode(true);
  ASSERT_EQ(late.Join(kChannelMask), Error::kNone);
  scheduler.RunFor(Seconds(3));
  EXPECT_FALSE(late.nlme.IsJoined());  // Closed network.

  app::HostLinkFramer hostFramer;
  bsn_HostCommand permit = bsn_HostCommand_init_default;
  permit.sequence = 3;
  permit.which_action = bsn_HostCommand_permit_join_tag;
  permit.action.permit_join.duration_s = 30;
  const std::vector<uint8_t> frame = HostFrame(permit, hostFramer);
  device.App().FeedHostBytes(ByteView(frame.data(), frame.size()));
  EXPECT_TRUE(device.Nlme().IsPermittingJoining());
  scheduler.RunFor(Seconds(3));  // The node retries discovery.
  if (!late.nlme.IsJoined()) {
    ASSERT_EQ(late.Join(kChannelMask), Error::kNone);
    scheduler.RunFor(Seconds(3));
  }
  EXPECT_TRUE(late.nlme.IsJoined());
  scheduler.RunFor(Seconds(31));
  EXPECT_FALSE(device.Nlme().IsPermittingJoining());

  const Records records = DecodeHostStream(sink.bytes);
  ASSERT_GE(records.statuses.size(), 70u);  // 2 + 3 + 3 + 3 + 31 s at 2 per second, at least.
  for (size_t i = 1; i < records.statuses.size(); ++i) {
    EXPECT_EQ(records.statuses[i].network_time_us - records.statuses[i - 1].network_time_us, 500000u);
    EXPECT_EQ(records.statuses[i].nodes_count, 0u);  // Table only on request by default.
  }
  EXPECT_TRUE(std::any_of(records.statuses.begin(), records.statuses.end(),
                          [](const auto& aStatus) { return aStatus.permit_join; }));
  EXPECT_FALSE(records.statuses.back().permit_join);
}

TEST_F(CoordinatorTest, SlowHostLinkDropsWholeRecordsAndCountsThem) {
  sink.limit = 0;  // UART stalled: nothing leaves the queue.
  CoordinatorConfig config;
  config.statusInterval = Milliseconds(10);
  Form(config);
  scheduler.RunFor(Seconds(2));
  const HostLinkOutputCounters& output = device.App().Output().Counters();
  EXPECT_GT(output.recordsDropped, 0u);
  EXPECT_LE(device.App().Output().QueuedLength(), kHostOutputQueueLength);
  EXPECT_EQ(device.App().Counters().recordsDropped, output.recordsDropped);

  // The link recovers: what was queued comes out as whole, valid records.
  sink.limit = 7;
  for (int i = 0; i < 2000 && device.App().Output().QueuedLength() > 0; ++i) device.App().HandleHostLinkWritable();
  EXPECT_EQ(device.App().Output().QueuedLength(), 0u);
  app::HostLinkCounters counters;
  const Records records = DecodeHostStream(sink.bytes, &counters);
  EXPECT_EQ(counters.DamagedTotal(), 0u);
  EXPECT_EQ(records.undecodable, 0u);
  EXPECT_EQ(records.events.size() + records.statuses.size(), output.recordsQueued);
}

TEST_F(CoordinatorTest, SetChannelMovesThePanAndNodesRejoinKeepingTheirAddress) {
  constexpr uint8_t kNewChannel = 20;
  constexpr uint32_t kBothChannels = kChannelMask | (1u << kNewChannel);
  TestNode& node = AddNode(true);
  Form();
  ASSERT_EQ(node.Join(kBothChannels), Error::kNone);
  scheduler.RunFor(Seconds(3));
  ASSERT_TRUE(node.nlme.IsJoined());
  const uint16_t address = node.shortAddress;

  app::HostLinkFramer hostFramer;
  bsn_HostCommand command = bsn_HostCommand_init_default;
  command.sequence = 20;
  command.which_action = bsn_HostCommand_set_channel_tag;
  command.action.set_channel.channel = kNewChannel;
  const std::vector<uint8_t> frame = HostFrame(command, hostFramer);
  device.App().FeedHostBytes(ByteView(frame.data(), frame.size()));
  EXPECT_EQ(coordinatorRadio.GetChannel(), kNewChannel);
  EXPECT_EQ(device.App().Channel(), kNewChannel);

  // The node's frames go unacknowledged on the old channel; it rejoins.
  for (int i = 0; i < 6 && node.joinResults.size() < 2; ++i) {
    IgnoreError(node.Send(MakeBatch(static_cast<uint32_t>(i) * 6)));
    scheduler.RunFor(Seconds(1));
  }
  scheduler.RunFor(Seconds(3));
  ASSERT_TRUE(node.nlme.IsJoined());
  EXPECT_EQ(node.radio.GetChannel(), kNewChannel);
  EXPECT_EQ(node.shortAddress, address);

  const Records records = DecodeHostStream(sink.bytes);
  ASSERT_EQ(records.acks.size(), 1u);
  EXPECT_EQ(records.acks[0].status, bsn_AckStatus_ACK_STATUS_OK);
  size_t formedOnNew = 0;
  size_t rejoined = 0;
  for (const auto& event : records.events) {
    if (event.which_event == bsn_CoordinatorEvent_network_formed_tag &&
        event.event.network_formed.channel == kNewChannel) {
      ++formedOnNew;
    }
    if (event.which_event == bsn_CoordinatorEvent_node_rejoined_tag) {
      ++rejoined;
      EXPECT_EQ(event.event.node_rejoined.ieee_address, kNodeIeeeBase);
      EXPECT_EQ(event.event.node_rejoined.short_address, address);
      EXPECT_EQ(event.event.node_rejoined.previous_short_address, address);
    }
  }
  EXPECT_EQ(formedOnNew, 1u);
  EXPECT_EQ(rejoined, 1u);
  NodeRecord* row = const_cast<NodeTable&>(device.App().Nodes()).FindByIeee(kNodeIeeeBase);
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->joinCount, 2u);
}

TEST_F(CoordinatorTest, ShrinkingTheAllowListRemovesNodesAndRefusesTheirRejoin) {
  TestNode& removed = AddNode(true);
  TestNode& kept = AddNode(false);
  Form();
  JoinAll();
  ASSERT_TRUE(removed.nlme.IsJoined());
  ASSERT_TRUE(kept.nlme.IsJoined());
  const uint64_t list[] = {kNodeIeeeBase + 1};
  ASSERT_EQ(device.App().SetAllowList(list, 1, true), Error::kNone);
  scheduler.RunFor(Seconds(2));

  EXPECT_FALSE(removed.nlme.IsJoined());  // Told to leave.
  EXPECT_TRUE(kept.nlme.IsJoined());
  ASSERT_EQ(device.App().Nodes().Count(), 1u);
  Records records = DecodeHostStream(sink.bytes);
  ASSERT_EQ(records.events.back().which_event, bsn_CoordinatorEvent_node_left_tag);
  EXPECT_EQ(records.events.back().event.node_left.ieee_address, kNodeIeeeBase);
  EXPECT_EQ(records.events.back().event.node_left.reason, bsn_LeaveReason_LEAVE_REASON_REMOVED);

  // It cannot come back by association (window still open) ...
  const uint32_t refusedBefore = device.App().Counters().joinsRefused;
  ASSERT_EQ(removed.Join(kChannelMask), Error::kNone);
  scheduler.RunFor(Seconds(3));
  EXPECT_FALSE(removed.nlme.IsJoined());
  EXPECT_GT(device.App().Counters().joinsRefused, refusedBefore);
  // ... nor by a NWK rejoin request, which the coordinator does not answer.
  nwk::NwkHeader header;
  header.frameType = nwk::NwkFrameType::kCommand;
  header.src = 0x1234;
  header.dst = nwk::kCoordinatorAddress;
  header.srcIeeePresent = true;
  header.srcIeee = kNodeIeeeBase;
  nwk::NwkCommand rejoin;
  rejoin.id = nwk::NwkCommandId::kRejoinRequest;
  rejoin.rejoinRequest.capabilityInformation = nwk::kCapabilityRxOnWhenIdle | nwk::kCapabilityAllocateAddress;
  const uint32_t nwkSent = device.Nwk().Counters().txOriginated;
  device.App().HandleNwkCommand(header, rejoin, 200);
  EXPECT_EQ(device.Nwk().Counters().txOriginated, nwkSent);
  EXPECT_EQ(device.App().Nodes().Count(), 1u);
  // A listed device's rejoin request is answered and admitted.
  header.srcIeee = 0x00124b0000ffff01ULL;
  const uint64_t wider[] = {kNodeIeeeBase + 1, header.srcIeee};
  ASSERT_EQ(device.App().SetAllowList(wider, 2, true), Error::kNone);
  device.App().HandleNwkCommand(header, rejoin, 200);
  EXPECT_EQ(device.Nwk().Counters().txOriginated, nwkSent + 1);
  EXPECT_EQ(device.App().Nodes().Count(), 2u);
}

TEST_F(CoordinatorTest, NodeLeavingIsReportedAndRemoved) {
  TestNode& node = AddNode(true);
  Form();
  JoinAll();
  ASSERT_TRUE(node.nlme.IsJoined());
  ASSERT_EQ(device.App().Nodes().Count(), 1u);
  ASSERT_EQ(node.nlme.Leave(false), Error::kNone);
  scheduler.RunFor(Seconds(1));
  EXPECT_EQ(device.App().Nodes().Count(), 0u);
  const Records records = DecodeHostStream(sink.bytes);
  ASSERT_FALSE(records.events.empty());
  const bsn_CoordinatorEvent& left = records.events.back();
  ASSERT_EQ(left.which_event, bsn_CoordinatorEvent_node_left_tag);
  EXPECT_EQ(left.event.node_left.short_address, node.shortAddress);
  EXPECT_EQ(left.event.node_left.ieee_address, kNodeIeeeBase);
  EXPECT_EQ(left.event.node_left.reason, bsn_LeaveReason_LEAVE_REASON_REQUESTED);
}

TEST_F(CoordinatorTest, OtherProfilesAreNotForwarded) {
  TestNode& node = AddNode(true);
  Form();
  JoinAll();
  const uint8_t payload[] = {1, 2, 3};
  ASSERT_EQ(node.SendRaw(0x0006, ByteView(payload, 3), 0x0104), Error::kNone);  // Home Automation on/off.
  scheduler.RunFor(Milliseconds(200));
  EXPECT_EQ(device.App().Counters().otherProfileFrames, 1u);
  EXPECT_EQ(device.App().Counters().framesReceived, 0u);
  EXPECT_TRUE(DecodeHostStream(sink.bytes).nodeFrames.empty());
}

// A StreamRequest to a coordinator without a BSN schedule (nonbeacon):
// answered NO_SCHEDULE, and not forwarded to the host (schedule
// management, docs/app-profile.md "Stream admission").
TEST_F(CoordinatorTest, StreamRequestWithoutScheduleIsAnsweredNoSchedule) {
  TestNode& node = AddNode(true);
  Form();
  JoinAll();
  bsn_StreamRequest request = bsn_StreamRequest_init_default;
  request.rate_hz = 100;
  request.header_octets = 6;
  request.first_sample_octets = 6;
  request.sample_octets = 4;
  request.sample0_time_us = 123456;
  uint8_t payload[bsn_StreamRequest_size] = {};
  size_t length = 0;
  ASSERT_EQ(app::WriteMessage(request, MutableByteView(payload, sizeof(payload)), length), Error::kNone);
  ASSERT_EQ(node.SendRaw(static_cast<uint16_t>(app::ClusterId::kStreamRequest), ByteView(payload, length)),
            Error::kNone);
  scheduler.RunFor(Milliseconds(200));
  ASSERT_EQ(node.otherFrames.size(), 1u);
  EXPECT_EQ(node.otherFrames[0].first, static_cast<uint16_t>(app::ClusterId::kStreamResponse));
  bsn_StreamResponse response = bsn_StreamResponse_init_default;
  const std::vector<uint8_t>& bytes = node.otherFrames[0].second;
  ASSERT_EQ(app::ParseMessage(ByteView(bytes.data(), bytes.size()), response), Error::kNone);
  EXPECT_EQ(response.status, bsn_StreamStatus_STREAM_STATUS_NO_SCHEDULE);
  EXPECT_TRUE(DecodeHostStream(sink.bytes).nodeFrames.empty());
}

// Same seed, same run: the whole host byte stream repeats exactly.
struct ScenarioRun : CoordinatorTest {
  void TestBody() override {}
  std::vector<uint8_t> Run() {
    AddNode(true);
    AddNode(false);
    Form();
    JoinAll();
    for (uint32_t round = 0; round < 4; ++round) {
      for (auto& node : nodes) IgnoreError(node->Send(MakeBatch(round * 6)));
      scheduler.RunFor(Milliseconds(40));
    }
    scheduler.RunFor(Seconds(1));
    return sink.bytes;
  }
};

TEST(CoordinatorDeterminism, SameSeedSameHostStream) {
  const std::vector<uint8_t> first = ScenarioRun().Run();
  const std::vector<uint8_t> second = ScenarioRun().Run();
  EXPECT_GT(DecodeHostStream(first).nodeFrames.size(), 0u);
  EXPECT_EQ(first, second);
}

// A UART at 115200 bit/s (8N1: 11520 octets/s, 16-octet FIFO) drains the host link: with 8
// nodes sending 10 orientation batches a second each, nothing is dropped and
// every frame the APS delivered is forwarded, each matching the air.
struct PacedSink final : HostLinkSink {
  std::vector<uint8_t> bytes;
  size_t credit = 0;
  size_t Write(ByteView aBytes) override {
    const size_t n = std::min(credit, aBytes.size);
    bytes.insert(bytes.end(), aBytes.data, aBytes.data + n);
    credit -= n;
    return n;
  }
};

TEST(CoordinatorLoad, EightNodesOverA115200BaudHostLink) {
  VirtualScheduler scheduler(5);
  phy::Medium medium(scheduler, 5);
  AirRecorder air;
  medium.AddObserver(&air);
  PacedSink uart;
  phy::SimRadio radio(medium, phy::Position{0, 0, 0});
  air.coordinatorNode = radio.NodeId();
  CoordinatorDevice device(scheduler, radio, scheduler.CreateRng(1), scheduler.CreateRng(2), kCoordinatorIeee, uart,
                           kInClear);
  std::vector<std::unique_ptr<TestNode>> nodes;
  for (size_t i = 0; i < 8; ++i) {
    nodes.push_back(std::make_unique<TestNode>(scheduler, medium, phy::Position{1.0, 0.2 * i, 0}, 100 + 10 * i,
                                               kNodeIeeeBase + i, true));
  }
  for (const auto& node : nodes) medium.SetLinkPathLoss(radio.NodeId(), node->radio.NodeId(), 65.0);

  // 1 ms UART ticks: 11.52 octets per tick, as 1152 per 100 ticks.
  constexpr TimeUs kTick = Milliseconds(1);
  uint64_t ticks = 0;
  size_t maxQueued = 0;
  struct Pacer {
    PacedSink* uart;
    CoordinatorDevice* device;
    uint64_t* ticks;
    size_t* maxQueued;
    Timer* timer;
    static void Fire(void* aContext) {
      Pacer& self = *static_cast<Pacer*>(aContext);
      const uint64_t before = (*self.ticks) * 11520 / 1000;
      ++*self.ticks;
      // The transmitter frees room at the line rate; idle time does not
      // bank credit beyond its 16-octet FIFO.
      self.uart->credit = std::min<size_t>(16, self.uart->credit + static_cast<size_t>((*self.ticks) * 11520 / 1000 - before));
      *self.maxQueued = std::max(*self.maxQueued, self.device->App().Output().QueuedLength());
      self.device->App().HandleHostLinkWritable();
      self.timer->StartIn(kTick);
    }
  };
  Pacer pacer{&uart, &device, &ticks, &maxQueued, nullptr};
  Timer timer(scheduler, &Pacer::Fire, &pacer);
  pacer.timer = &timer;
  timer.StartIn(kTick);

  CoordinatorConfig config;
  config.nlme.channelMask = kChannelMask;
  ASSERT_EQ(device.App().Start(config), Error::kNone);
  scheduler.RunFor(Seconds(2));
  for (auto& node : nodes) {
    ASSERT_EQ(node->Join(kChannelMask), Error::kNone);
    scheduler.RunFor(Seconds(2));
    ASSERT_TRUE(node->nlme.IsJoined()) << "formed " << device.App().IsFormed() << " err " << ErrorToString(node->joinResults.empty() ? Error::kNone : node->joinResults[0]) << " results "
                                       << node->joinResults.size() << " state "
                                       << static_cast<int>(node->nlme.GetState()) << " node "
                                       << node->mac.GetExtendedAddress();
  }
  for (uint32_t round = 0; round < 30; ++round) {  // 3 s at 10 batches/s per node.
    for (size_t i = 0; i < nodes.size(); ++i) {
      IgnoreError(nodes[i]->Send(MakeBatch(round * 6)));
      scheduler.RunFor(Milliseconds(100) / static_cast<TimeUs>(nodes.size()));
    }
  }
  scheduler.RunFor(Seconds(2));

  EXPECT_EQ(device.App().Counters().recordsDropped, 0u);
  EXPECT_EQ(device.App().Output().QueuedLength(), 0u);
  const Records records = DecodeHostStream(uart.bytes);
  EXPECT_EQ(records.undecodable, 0u);
  EXPECT_EQ(records.nodeFrames.size(), device.Aps().Counters().rxDelivered);
  EXPECT_GE(records.nodeFrames.size(), 8u * 30u * 95u / 100u);  // MAC retries recover nearly all.
  const TimeUs formedAt = scheduler.Now() - device.App().NetworkTime();
  for (const bsn_NodeFrame& frame : records.nodeFrames) {
    const TimeUs sfd = static_cast<TimeUs>(frame.rx_time_us) + formedAt;
    const bool onAir = std::any_of(air.toCoordinator.begin(), air.toCoordinator.end(), [&](const auto& aDelivery) {
      return aDelivery.sfdTime == sfd && Contains(aDelivery.psdu, frame.payload.bytes, frame.payload.size);
    });
    EXPECT_TRUE(onAir) << "frame from " << frame.short_address << " at " << frame.rx_time_us;
  }
  RecordProperty("max_host_queue_octets", static_cast<int>(maxQueued));
  EXPECT_LT(maxQueued, kHostOutputQueueLength);
}

}  // namespace
}  // namespace bsn::coordinator::test
