// Attack scenarios against the secured network (issue 10 item 3), virtual
// time: a rogue radio spoofs a legit node's address, replays and tampers
// with recorded frames, floods association and data requests at 200
// frames/s and jams. In every case none of its data reaches the host as
// samples, the coordinator's counters show the rejections, and the legit
// nodes keep delivering.
#include <cstdio>

#include "bsn/app/profile_ids.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/host/link_encoder.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/nwk/aps_frame.hpp"
#include "bsn/nwk/nwk_frame.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "rogue_frames.hpp"
#include "tshark_pcap.hpp"
#include "secure_network.hpp"

namespace bsn::security_test {
namespace {

// What a rogue would like the host to take as sensor data: a BSN-profile
// APS frame to the coordinator's endpoint carrying a marker.
constexpr uint8_t kMarker[] = {'R', 'O', 'G', 'U', 'E', '-', 'D', 'A', 'T', 'A', '!', '!'};

std::vector<uint8_t> RogueNwkPayload(uint16_t aSpoofedSource, uint8_t aSequence) {
  return rogue::NwkBatchToCoordinator(aSpoofedSource, aSequence, ByteView(kMarker, sizeof(kMarker)));
}

mac::Frame RogueDataFrame(uint16_t aPan, uint16_t aSource, uint8_t aSequence, const std::vector<uint8_t>& aPayload) {
  return rogue::DataFrame(aPan, aSource, aSequence, aPayload);
}

using rogue::SecuredAs;
using rogue::Written;

// The legit nodes' secured data frames the rogue recorded (to the coordinator).
std::vector<std::vector<uint8_t>> RecordedDataFrames(const Rogue& aRogue) {
  std::vector<std::vector<uint8_t>> out;
  for (const auto& psdu : aRogue.heard) {
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame) != Error::kNone) continue;
    if (frame.IsData() && frame.securityEnabled && frame.dst.IsShort() && frame.dst.shortAddress == 0x0000 &&
        frame.payload.size > 20) {
      out.push_back(psdu);
    }
  }
  return out;
}

// Runs the network for aDuration with aAttack called every aPeriod.
template <typename Attack>
void RunAttack(SecureNetwork& aNet, TimeUs aDuration, TimeUs aPeriod, Attack aAttack) {
  const TimeUs end = aNet.mScheduler.Now() + aDuration;
  uint32_t i = 0;
  while (aNet.mScheduler.Now() < end) {
    aAttack(i++);
    aNet.mScheduler.RunFor(aPeriod);
  }
}

// Delivery of every node since the last mark, after letting batches in
// flight arrive.
void ExpectAllDelivered(SecureNetwork& aNet, double aPercent, const char* aWhat) {
  aNet.Mark();
  aNet.Settle();
  const auto view = aNet.DecodeHost();
  for (size_t i = 0; i < aNet.mNodes.size(); ++i) {
    const auto& mac = aNet.mNodes[i]->Mac().Counters();
    std::printf("%s: node %zu delivered %.2f%% (MAC: %u sent, %u retries, %u no-ack, %u channel access failures; app send failures %u)\n", aWhat, i,
                aNet.DeliveryPercent(view, i), mac.txSuccess, mac.txRetries, mac.txNoAck, mac.txChannelAccessFailures,
                aNet.mNodes[i]->App().GetCounters().sendFailures);
  }
  for (size_t i = 0; i < aNet.mNodes.size(); ++i) {
    if (aPercent > 0.0) {
      EXPECT_TRUE(aNet.mNodes[i]->IsJoined()) << "node " << i;
    }
    EXPECT_GE(aNet.DeliveryPercent(view, i), aPercent) << "node " << i;
  }
}

TEST(SecureNetworkTest, CommissionedNodesJoinStreamAndTheKeyIsNeverOnAirInClear) {
  SecureNetwork net(3);
  net.Start(6 * kSecond);
  ExpectAllDelivered(net, 99.0, "secured network");
  for (auto& node : net.mNodes) {
    EXPECT_TRUE(node->Security().HasNetworkKey());
    EXPECT_EQ(node->Security().Counters().keysInstalled, 1u);
  }
  EXPECT_EQ(net.mCoordinator.Security()->Counters().admittedByInstallCode, 3u);
  // The network key went out under each node's link key, nowhere in clear.
  ASSERT_FALSE(net.mRogue.heard.empty());
  const uint8_t* key = net.NetworkKey();
  size_t linkKeyFrames = 0;
  for (const auto& psdu : net.mRogue.heard) {
    EXPECT_FALSE(SecureNetwork::Contains(psdu, key, 16));
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame) != Error::kNone) continue;
    // Every data frame is secured, at ENC-MIC-32 or stronger.
    if (frame.IsData()) {
      EXPECT_TRUE(frame.securityEnabled);
      EXPECT_TRUE(mac::SecurityLevelAtLeast(frame.security.level, mac::SecurityLevel::kEncMic32));
    }
    if (frame.securityEnabled && frame.security.keyIdMode == mac::KeyIdMode::kSource8) ++linkKeyFrames;
  }
  EXPECT_GE(linkKeyFrames, 3u);  // At least each node's association poll and its key transport.
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, key, 16));  // Nor on the host link.
}

using tshark::HexColons;

std::string RunTshark(const std::string& aPcap, const std::string& aOptions) { return tshark::Run(aPcap, aOptions); }
using tshark::WritePcap;

// The key transport, decrypted with the node's link key (our procedure)
// and re-framed in clear: Wireshark's ZigBee dissector reads
// an APS Transport-Key command, standard network key, carrying exactly the
// network key, from the coordinator to the node (ZigBee 05-3474 4.4.9.2).
TEST(SecureNetworkTest, TsharkReadsOurTransportKeyCommand) {
  if (std::system("command -v tshark > /dev/null 2>&1") != 0) GTEST_SKIP() << "tshark not installed";
  SecureNetwork net(1);
  net.Start(2 * kSecond);
  crypto::SoftwareAesEngine aes;
  uint8_t linkKey[16];
  ASSERT_EQ(coordinator::DeriveLinkKey(aes, net.mNodes[0]->InstallCode(), linkKey), Error::kNone);
  std::vector<std::vector<uint8_t>> onAir, inClear;
  for (const auto& psdu : net.mRogue.heard) {
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame) != Error::kNone) continue;
    onAir.push_back(psdu);
    if (!frame.IsData() || !frame.securityEnabled || frame.security.keyIdMode != mac::KeyIdMode::kSource8 ||
        !frame.src.IsShort() || frame.src.shortAddress != 0x0000) {
      continue;
    }
    std::vector<uint8_t> plain = psdu;
    ASSERT_EQ(mac::ParseFrame(ByteView(plain.data(), plain.size()), frame), Error::kNone);
    ASSERT_EQ(mac::UnsecureFrame(aes, linkKey, kCoordinatorIeee, MutableByteView(plain.data(), plain.size()), frame),
              Error::kNone);
    frame.securityEnabled = false;
    frame.mic = ByteView();
    inClear.push_back(Written(frame));
  }
  ASSERT_FALSE(inClear.empty()) << "no key transport on air";
  const std::string keyHex = HexColons(net.NetworkKey(), 16);
  // (On air the key's octets appear nowhere: CommissionedNodesJoinStream... searches every frame.)
  const std::string clearPcap = ::testing::TempDir() + "/bsn_key_transport_clear.pcap";
  WritePcap(clearPcap, inClear);
  const std::string clear = RunTshark(clearPcap, "");
  ASSERT_NE(clear.find("zbee_aps"), std::string::npos) << clear.substr(0, 3000);
  auto field = [&](const std::string& aName, const std::string& aValue) {
    return clear.find("\"" + aName + "\": \"" + aValue + "\"") != std::string::npos;
  };
  EXPECT_TRUE(field("zbee_aps.type", "0x01"));          // APS command frame
  EXPECT_TRUE(field("zbee_aps.cmd.id", "0x05"));        // Transport-Key
  EXPECT_TRUE(field("zbee_aps.cmd.key_type", "0x01"));  // standard network key
  EXPECT_TRUE(field("zbee_aps.cmd.key", keyHex));
  EXPECT_TRUE(field("zbee_aps.cmd.seqno", "0"));  // The first network key (a rotation makes it 1).
  EXPECT_TRUE(field("zbee_aps.cmd.dst", "00:12:4b:00:00:a1:00:01"));
  EXPECT_TRUE(field("zbee_aps.cmd.src", "00:12:4b:00:00:c0:ff:ee"));
}

TEST(SecureNetworkTest, UncommissionedNodeIsRefusedAndWrongInstallCodeNeverDelivers) {
  SecureNetwork net(2);
  // Node 0 is commissioned with a wrong install code (valid CRC, other key),
  // node 1 not at all.
  uint8_t wrong[coordinator::kInstallCodeLength];
  sim::MakeSimulatedInstallCode(0xdeadbeefULL, wrong);
  ASSERT_EQ(net.mCoordinator.App().CommissionNode(net.mIeee[0], ByteView(wrong, sizeof(wrong))), Error::kNone);
  // A code with a bad CRC is refused outright.
  wrong[3] ^= 1;
  EXPECT_EQ(net.mCoordinator.App().CommissionNode(net.mIeee[1], ByteView(wrong, sizeof(wrong))), Error::kInvalidArgs);
  net.Start(5 * kSecond, false);
  const auto view = net.DecodeHost();
  EXPECT_TRUE(view.samples.empty());
  EXPECT_EQ(net.mNodes[0]->App().GetCounters().samplesTaken, 0u);
  EXPECT_FALSE(net.mNodes[0]->Security().HasNetworkKey());
  EXPECT_FALSE(net.mNodes[1]->IsJoined());
  EXPECT_GE(net.mCoordinator.App().Counters().joinsRefused, 2u);         // Node 1, retrying.
  EXPECT_GE(net.CoordinatorSecurityCounters().securityError, 1u);        // Node 0's polls under its wrong link key.
}

TEST(SecureNetworkTest, RebootedNodeWithItsFrameCounterStoreIsAdmittedAgain) {
  SecureNetwork net(2);
  net.Start();
  const uint32_t replaysBefore = net.CoordinatorSecurityCounters().counterError;
  net.RebootNode(0, true);
  net.mScheduler.RunFor(2 * kSecond);
  ASSERT_TRUE(net.mNodes[0]->IsJoined());
  ASSERT_TRUE(net.mNodes[0]->Security().HasNetworkKey());
  EXPECT_EQ(net.CoordinatorSecurityCounters().counterError, replaysBefore);  // Resumed above its old counters.
  // Its new life streams: the host gets what it takes from here on.
  const uint16_t address = net.mNodes[0]->ShortAddress();
  const uint64_t gotBefore = net.DecodeHost().samples[address];
  const uint64_t takenBefore = net.mNodes[0]->App().GetCounters().samplesTaken;
  net.mScheduler.RunFor(2 * kSecond);
  const uint64_t taken = net.mNodes[0]->App().GetCounters().samplesTaken - takenBefore;
  net.Settle();
  const uint64_t got = net.DecodeHost().samples[address] - gotBefore;
  std::printf("after reboot: %llu of %llu samples\n", static_cast<unsigned long long>(got),
              static_cast<unsigned long long>(taken));
  EXPECT_GE(got, taken * 99 / 100);
}

TEST(SecureNetworkTest, RebootedNodeThatLostItsFrameCounterIsRefusedAsAReplay) {
  // Without its store a node restarts at counter 0: every frame is below
  // what the coordinator saw, so it is refused (the coordinator does not
  // reset counters on re-admission: a spoofed association request would
  // then reopen the replay window).
  SecureNetwork net(2);
  net.Start();
  const uint32_t replaysBefore = net.CoordinatorSecurityCounters().counterError;
  net.RebootNode(0, false);
  net.mScheduler.RunFor(2 * kSecond);
  EXPECT_FALSE(net.mNodes[0]->Security().HasNetworkKey());
  EXPECT_GT(net.CoordinatorSecurityCounters().counterError, replaysBefore);
}

// The commissioning flow through the host link: the host SDK encodes
// HostCommand commission_node / remove_node, the coordinator acknowledges,
// admits, revokes, and reports the rejections in its status.
TEST(SecureNetworkTest, CommissioningAndRemovalThroughTheHostLink) {
  SecureNetwork net(2);
  host::HostLinkEncoder encoder;
  std::vector<uint8_t> toCoordinator;
  auto command = [&](uint16_t aSequence, auto aFill) {
    bsn_HostCommand hostCommand = bsn_HostCommand_init_default;
    hostCommand.sequence = aSequence;
    aFill(hostCommand);
    toCoordinator.clear();
    encoder.AppendRecord(hostCommand, toCoordinator);
    net.mCoordinator.App().FeedHostBytes(ByteView(toCoordinator.data(), toCoordinator.size()));
  };
  auto commission = [&](uint16_t aSequence, uint64_t aIeee, ByteView aCode) {
    command(aSequence, [&](bsn_HostCommand& aCommand) {
      aCommand.which_action = bsn_HostCommand_commission_node_tag;
      aCommand.action.commission_node.ieee_address = aIeee;
      aCommand.action.commission_node.install_code.size = static_cast<pb_size_t>(aCode.size);
      std::memcpy(aCommand.action.commission_node.install_code.bytes, aCode.data, aCode.size);
    });
  };
  for (size_t i = 0; i < 2; ++i) commission(static_cast<uint16_t>(10 + i), net.mIeee[i], net.mNodes[i]->InstallCode());
  uint8_t bad[coordinator::kInstallCodeLength];
  std::memcpy(bad, net.mNodes[0]->InstallCode().data, sizeof(bad));
  bad[17] ^= 0x55;  // CRC.
  commission(12, 0x1234, ByteView(bad, sizeof(bad)));
  net.Start(4 * kSecond, false);
  ExpectAllDelivered(net, 99.0, "host commissioned");

  // The rogue replays a little, then the host removes node 1.
  const auto recorded = RecordedDataFrames(net.mRogue);
  for (size_t i = 0; i < 20 && i < recorded.size(); ++i) {
    net.mRogue.Send(recorded[i]);
    net.mScheduler.RunFor(10000);
  }
  command(13, [&](bsn_HostCommand& aCommand) {
    aCommand.which_action = bsn_HostCommand_remove_node_tag;
    aCommand.action.remove_node.ieee_address = net.mIeee[1];
  });
  command(14, [&](bsn_HostCommand& aCommand) {
    aCommand.which_action = bsn_HostCommand_remove_node_tag;
    aCommand.action.remove_node.ieee_address = 0x00124b00ffffffffULL;  // Never heard of.
  });
  net.mScheduler.RunFor(2 * kSecond);

  // Acks as the host SDK decodes them, and the last status's counters.
  std::map<uint32_t, int> acks;
  host::CoordinatorStatusUpdate last;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* ack = std::get_if<host::CommandAckUpdate>(&aEvent)) acks[ack->sequence] = ack->status;
    if (const auto* status = std::get_if<host::CoordinatorStatusUpdate>(&aEvent)) last = *status;
  });
  decoder.Feed(0, ByteView(net.mSink.bytes.data(), net.mSink.bytes.size()));
  EXPECT_EQ(acks.at(10), bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(acks.at(11), bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(acks.at(12), bsn_AckStatus_ACK_STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(acks.at(13), bsn_AckStatus_ACK_STATUS_OK);
  EXPECT_EQ(acks.at(14), bsn_AckStatus_ACK_STATUS_UNKNOWN_NODE);
  EXPECT_FALSE(net.mCoordinator.Security()->IsCommissioned(net.mIeee[1]));
  EXPECT_EQ(net.mCoordinator.App().Nodes().Count(), 1u);
  const auto& counters = net.CoordinatorSecurityCounters();
  std::printf("host status: security_rejected %u mic_failures %u replays %u unknown_key %u joins_refused %u\n",
              last.securityRejected, last.micFailures, last.replays, last.unknownKey, last.joinsRefused);
  EXPECT_GE(last.replays, 15u);
  EXPECT_LE(last.replays, counters.counterError);
  EXPECT_GE(last.securityRejected, last.replays);
  EXPECT_LE(last.securityRejected, counters.RxRejected());  // The status is at most 1 s old.
  EXPECT_GE(last.securityRejected, last.micFailures + last.replays + last.unknownKey);
}

TEST(SecurityAttackTest, SpoofedDataFramesWithALegitAddressNeverReachTheHost) {
  SecureNetwork net(3);
  net.Start();
  net.Mark();
  const uint16_t victim = net.mNodes[1]->ShortAddress();
  const uint16_t pan = net.mCoordinator.App().PanId();
  const auto before = net.CoordinatorSecurityCounters();
  const uint8_t guessedKey[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  RunAttack(net, 3 * kSecond, 20000, [&](uint32_t aI) {
    const std::vector<uint8_t> payload = RogueNwkPayload(victim, static_cast<uint8_t>(aI));
    mac::Frame frame = RogueDataFrame(pan, victim, static_cast<uint8_t>(aI), payload);
    if (aI % 2 == 0) {
      net.mRogue.Send(Written(frame));  // In clear.
    } else {
      // Secured as the network would, under a guessed key and a high counter.
      net.mRogue.Send(SecuredAs(guessedKey, net.mIeee[1], 1000000 + aI, frame));
    }
  });
  ExpectAllDelivered(net, 99.0, "spoof");
  const auto& after = net.CoordinatorSecurityCounters();
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, kMarker, sizeof(kMarker)));
  const uint32_t sent = net.mRogue.sent;
  const uint32_t refusedClear = after.improperSecurityLevel - before.improperSecurityLevel;
  const uint32_t micFailures = after.securityError - before.securityError;
  std::printf("spoof: sent %u, refused unsecured %u, MIC failures %u\n", sent, refusedClear, micFailures);
  EXPECT_GE(refusedClear + micFailures, sent * 9 / 10);  // Some collide with legit traffic.
  EXPECT_GE(micFailures, 1u);
  EXPECT_GE(refusedClear, 1u);
}

TEST(SecurityAttackTest, ReplayedAndTamperedFramesAreRejectedAndCounted) {
  SecureNetwork net(3);
  net.Start();
  const auto recorded = RecordedDataFrames(net.mRogue);
  ASSERT_GE(recorded.size(), 20u);
  net.Mark();
  const auto before = net.CoordinatorSecurityCounters();
  const uint32_t replaysBefore = net.mCoordinator.Mac().Counters().rxReplays;
  RunAttack(net, 3 * kSecond, 20000, [&](uint32_t aI) {
    std::vector<uint8_t> psdu = recorded[aI % recorded.size()];
    if (aI % 2 == 1) {
      psdu[psdu.size() - 8] ^= 0x40;  // A ciphertext bit (before the 4-octet MIC and FCS).
      Refcs(psdu);
    }
    net.mRogue.Send(psdu);
  });
  ExpectAllDelivered(net, 99.0, "replay/tamper");
  const auto& after = net.CoordinatorSecurityCounters();
  const uint32_t replays = after.counterError - before.counterError;
  const uint32_t micFailures = after.securityError - before.securityError;
  std::printf("replay/tamper: sent %u, replays refused %u, MIC failures %u\n", net.mRogue.sent, replays, micFailures);
  // A tampered old frame fails the replay check first (its counter is old).
  EXPECT_GE(replays + micFailures, net.mRogue.sent * 9 / 10);
  EXPECT_EQ(net.mCoordinator.Mac().Counters().rxReplays - replaysBefore, replays);
  const auto view = net.DecodeHost();
  for (size_t i = 0; i < net.mNodes.size(); ++i) {
    // Nothing counted twice: the host never has more samples than were taken.
    const auto it = view.samples.find(net.mNodes[i]->ShortAddress());
    ASSERT_NE(it, view.samples.end());
    EXPECT_LE(it->second, net.mNodes[i]->App().GetCounters().samplesTaken);
  }
}

TEST(SecurityAttackTest, TamperedFreshFramesFailTheMic) {
  SecureNetwork net(2);
  net.Start();
  // The rogue takes a recorded frame, raises its frame counter above the
  // node's (so the replay check passes) and flips a bit: the MIC decides.
  const auto recorded = RecordedDataFrames(net.mRogue);
  ASSERT_FALSE(recorded.empty());
  net.Mark();
  const auto before = net.CoordinatorSecurityCounters();
  RunAttack(net, 2 * kSecond, 20000, [&](uint32_t aI) {
    std::vector<uint8_t> psdu = recorded[aI % recorded.size()];
    mac::Frame frame;
    ASSERT_EQ(mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame), Error::kNone);
    const size_t counterAt = frame.headerLength - 5;  // Aux header: control, counter (4), key index.
    psdu[counterAt + 3] = 0x7f;                       // Counter far ahead.
    psdu[counterAt + 2] = static_cast<uint8_t>(aI);
    Refcs(psdu);
    net.mRogue.Send(psdu);
  });
  ExpectAllDelivered(net, 99.0, "tamper");
  const uint32_t micFailures = net.CoordinatorSecurityCounters().securityError - before.securityError;
  std::printf("tamper: sent %u, MIC failures %u\n", net.mRogue.sent, micFailures);
  EXPECT_GE(micFailures, net.mRogue.sent * 9 / 10);
  // Per device: the victims' descriptors carry the MIC failures.
  uint32_t perDevice = 0;
  const mac::SecurityTables& tables = net.CoordinatorSecurity().Tables();
  for (uint8_t h = 0; h < tables.DeviceCount(); ++h) perDevice += tables.GetDevice(h)->micFailures;
  EXPECT_GE(perDevice, micFailures);
  // (Delivery above: the genuine nodes' counters were not pushed ahead by the forgeries.)
}

TEST(SecurityAttackTest, AssociationAndDataRequestFloodAt200FramesPerSecond) {
  SecureNetwork net(3);
  net.Start();
  const uint16_t pan = net.mCoordinator.App().PanId();
  const uint32_t refusedBefore = net.mCoordinator.App().Counters().joinsRefused;
  const auto before = net.CoordinatorSecurityCounters();
  net.Mark();
  uint32_t associations = 0;
  RunAttack(net, 4 * kSecond, 5000, [&](uint32_t aI) {  // 200 frames/s.
    mac::Frame frame;
    frame.type = static_cast<uint8_t>(mac::FrameType::kCommand);
    frame.ackRequest = true;
    frame.sequence = static_cast<uint8_t>(aI);
    frame.dstPanId = pan;
    frame.dst = mac::MacAddress::Short(0x0000);
    if (aI % 2 == 0) {
      // Association request from a new made-up device each time.
      frame.srcPanId = 0xffff;
      frame.src = mac::MacAddress::Extended(0x00124b00dead0000ULL + aI);
      frame.command.id = mac::CommandId::kAssociationRequest;
      frame.command.capability = mac::CapabilityInfo::FromByte(0x80);
      ++associations;
    } else {
      // Data request (poll) in clear, claiming a legit node's address.
      frame.panIdCompression = true;
      frame.srcPanId = pan;
      frame.src = mac::MacAddress::Short(net.mNodes[aI % 3]->ShortAddress());
      frame.command.id = mac::CommandId::kDataRequest;
    }
    net.mRogue.Send(Written(frame));
  });
  ExpectAllDelivered(net, 99.0, "flood");  // Delivery during the flood.
  const uint32_t refused = net.mCoordinator.App().Counters().joinsRefused - refusedBefore;
  const uint32_t pollsRefused =
      net.CoordinatorSecurityCounters().improperSecurityLevel - before.improperSecurityLevel;
  std::printf("flood: sent %u (%u association requests), associations denied %u, polls refused %u\n",
              net.mRogue.sent, associations, refused, pollsRefused);
  EXPECT_GE(net.mRogue.sent, 790u);
  EXPECT_GE(refused, associations * 9 / 10);
  EXPECT_GE(pollsRefused, (net.mRogue.sent - associations) * 8 / 10);  // Some collide with legit frames.
  EXPECT_EQ(net.mCoordinator.App().Nodes().Count(), 3u);  // No rogue in the node table.
}

TEST(SecurityAttackTest, JammingLosesFramesButInjectsNothing) {
  SecureNetwork net(3);
  net.Start();
  const uint32_t fcsBefore = net.mCoordinator.Mac().Counters().rxFcsErrors;
  const uint32_t framesBefore = net.mCoordinator.App().Counters().framesReceived;
  // 1 s of back-to-back 127-octet garbage (4.1 ms on air each).
  std::vector<uint8_t> noise(127);
  Rng rng(99, 1);
  RunAttack(net, kSecond, 4600, [&](uint32_t) {
    for (uint8_t& octet : noise) octet = static_cast<uint8_t>(rng.NextUint32());
    std::memcpy(noise.data() + 40, kMarker, sizeof(kMarker));
    net.mRogue.Send(noise);
  });
  const uint32_t framesDuring = net.mCoordinator.App().Counters().framesReceived - framesBefore;
  net.mScheduler.RunFor(2 * kSecond);
  const uint32_t framesAfter = net.mCoordinator.App().Counters().framesReceived - framesBefore - framesDuring;
  std::printf("jam: sent %u, coordinator FCS errors %u, frames during 1 s jam %u, in the 2 s after %u\n",
              net.mRogue.sent, net.mCoordinator.Mac().Counters().rxFcsErrors - fcsBefore, framesDuring,
              framesAfter);
  EXPECT_GE(net.mRogue.sent, 200u);
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, kMarker, sizeof(kMarker)));
  EXPECT_GT(net.mCoordinator.Mac().Counters().rxFcsErrors, fcsBefore);
  // Streaming resumes: the nodes are still joined and frames flow again.
  for (auto& node : net.mNodes) EXPECT_TRUE(node->IsJoined());
  EXPECT_GE(framesAfter, 3u * 2u * 5u * 8u / 10u);  // 3 nodes x 2 s x 5 batches/s (50 Hz, 10 per batch)
}

TEST(SecurityAttackTest, RemovedNodeIsRevokedAndItsFramesRefused) {
  SecureNetwork net(3);
  net.Start();
  const uint16_t removed = net.mNodes[2]->ShortAddress();
  const uint16_t pan = net.mCoordinator.App().PanId();
  const uint64_t samplesBefore = net.DecodeHost().samples.at(removed);
  net.Mark();
  const auto before = net.CoordinatorSecurityCounters();
  const uint32_t refusedBefore = net.mCoordinator.App().Counters().joinsRefused;
  net.mCoordinator.App().RemoveNode(net.mIeee[2]);
  // A removed node that ignores the leave request and keeps sending with
  // the key it holds (forged here with the real network key, its own
  // address and fresh frame counters): refused, the key is blacklisted for it.
  uint8_t networkKey[16];
  std::memcpy(networkKey, net.NetworkKey(), sizeof(networkKey));
  RunAttack(net, 2 * kSecond, 20000, [&](uint32_t aI) {
    const std::vector<uint8_t> payload = RogueNwkPayload(removed, static_cast<uint8_t>(aI));
    const mac::Frame frame = RogueDataFrame(pan, removed, static_cast<uint8_t>(aI), payload);
    net.mRogue.Send(SecuredAs(networkKey, net.mIeee[2], 5000000 + aI, frame));
  });
  // It tries to come back: refused.
  IgnoreError(net.mNodes[2]->Join());
  net.mScheduler.RunFor(kSecond);
  ExpectAllDelivered(net, 0.0, "revocation");
  const auto view = net.DecodeHost();
  const uint32_t unavailable = net.CoordinatorSecurityCounters().unavailableKey - before.unavailableKey;
  const uint32_t refused = net.mCoordinator.App().Counters().joinsRefused - refusedBefore;
  std::printf("revocation: forged frames sent %u, refused as UNAVAILABLE_KEY %u, rejoins refused %u\n",
              net.mRogue.sent, unavailable, refused);
  // Not one more sample from it, nor the forged data.
  EXPECT_EQ(view.samples.at(removed), samplesBefore);
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, kMarker, sizeof(kMarker)));
  EXPECT_GE(unavailable, net.mRogue.sent * 9 / 10);
  EXPECT_FALSE(net.mCoordinator.Security()->IsCommissioned(net.mIeee[2]));
  EXPECT_EQ(net.mCoordinator.App().Nodes().Count(), 2u);
  EXPECT_GE(refused, 1u);  // It tried to come back and was refused.
  // Frames under the network key from an address the coordinator does not
  // know get a leave-with-rejoin request (what brings nodes back after a
  // coordinator restart), at most one per address per kRejoinHintInterval.
  const uint32_t hints = net.mCoordinator.App().Counters().rejoinHints;
  std::printf("revocation: rejoin hints %u\n", hints);
  EXPECT_GE(hints, 1u);
  EXPECT_LE(hints, static_cast<uint32_t>(3 * kSecond / coordinator::kRejoinHintInterval) + 1u);
  // The others carry on.
  for (size_t i = 0; i < 2; ++i) EXPECT_GE(net.DeliveryPercent(view, i), 99.0);
}

}  // namespace
}  // namespace bsn::security_test

namespace bsn::security_test {
namespace {

// Network-key rotation on removal (docs/security.md "Key rotation"): the
// removed node knows the old key; after the switch its frames under that
// key are refused, the others stream on under the new key, whose octets
// are never on air nor on the host link.
TEST(KeyRotationTest, RemovalRotatesTheNetworkKeyAndTheOthersStreamOn) {
  SecureNetwork net(4);
  net.Start();
  uint8_t oldKey[16];
  std::memcpy(oldKey, net.NetworkKey(), sizeof(oldKey));
  const uint16_t removed = net.mNodes[3]->ShortAddress();
  const uint16_t pan = net.mCoordinator.App().PanId();
  const uint64_t removedSamples = net.DecodeHost().samples.at(removed);
  net.Mark();
  const TimeUs removedAt = net.mScheduler.Now();
  net.mCoordinator.App().RemoveNode(net.mIeee[3]);
  auto& security = *net.mCoordinator.Security();
  while (security.IsRotating() && net.mScheduler.Now() < removedAt + kSecond) net.mScheduler.RunFor(1000);
  const TimeUs switchedAt = net.mScheduler.Now();
  ASSERT_FALSE(security.IsRotating());
  const auto before = net.CoordinatorSecurityCounters();
  // The removed node, deaf to its leave request, keeps sending with the
  // old key (forged with its own address and fresh counters).
  net.mRogue.sent = 0;
  RunAttack(net, 10 * kSecond, 20000, [&](uint32_t aI) {
    const std::vector<uint8_t> payload = RogueNwkPayload(removed, static_cast<uint8_t>(aI));
    const mac::Frame frame = RogueDataFrame(pan, removed, static_cast<uint8_t>(aI), payload);
    net.mRogue.Send(SecuredAs(oldKey, net.mIeee[3], 6000000 + aI, frame));
  });
  net.Mark();
  net.Settle();
  const auto view = net.DecodeHost();
  const auto& after = net.CoordinatorSecurityCounters();
  const uint32_t refused = (after.unavailableKey - before.unavailableKey) + (after.securityError - before.securityError);
  const auto& counters = security.Counters();
  std::printf("rotation: switched %.1f ms after the removal, %u next keys sent (%u failures), old-key frames "
              "of the removed node sent %u, refused %u\n",
              static_cast<double>(switchedAt - removedAt) / 1000.0, counters.nextKeysSent, counters.nextKeySendFailures,
              net.mRogue.sent, refused);
  EXPECT_EQ(counters.keyRotations, 1u);
  EXPECT_EQ(counters.keySwitches, 1u);
  EXPECT_EQ(counters.nextKeysSent, 3u * coordinator::kKeyRotationRounds);
  EXPECT_EQ(security.KeySequenceNumber(), 1);
  EXPECT_NE(std::memcmp(net.NetworkKey(), oldKey, sizeof(oldKey)), 0);
  uint8_t newKey[16];
  std::memcpy(newKey, net.NetworkKey(), sizeof(newKey));
  for (size_t i = 0; i < 3; ++i) {
    const auto& joiner = net.mNodes[i]->Security().Counters();
    std::printf("rotation: node %zu delivered %.2f%% (next keys held %u, switches %u)\n", i,
                net.DeliveryPercent(view, i), joiner.nextKeysHeld, joiner.keySwitches);
    EXPECT_EQ(net.mNodes[i]->Security().KeySequenceNumber(), 1) << "node " << i;
    EXPECT_EQ(joiner.keySwitches, 1u) << "node " << i;
    EXPECT_TRUE(net.mNodes[i]->IsJoined()) << "node " << i;
    EXPECT_GE(net.DeliveryPercent(view, i), 99.0) << "node " << i;
  }
  // The removed node learnt nothing: it could not decrypt the next key.
  EXPECT_EQ(net.mNodes[3]->Security().Counters().nextKeysHeld, 0u);
  EXPECT_EQ(view.samples.at(removed), removedSamples);
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, kMarker, sizeof(kMarker)));
  EXPECT_GE(refused, net.mRogue.sent * 9 / 10);
  // The new key's octets: not on air, not on the host link.
  size_t onAir = 0;
  for (const auto& psdu : net.mRogue.heard) onAir += SecureNetwork::Contains(psdu, newKey, 8);
  EXPECT_EQ(onAir, 0u);
  EXPECT_FALSE(SecureNetwork::Contains(net.mSink.bytes, newKey, 8));
}

// A node that is off during the rotation holds the old key when it comes
// back: it joins again by its install code and is given the current key.
TEST(KeyRotationTest, ANodeOffDuringTheRotationRejoinsByInstallCode) {
  SecureNetwork net(3);
  net.Start();
  net.mNodes[1].reset();  // Powered off.
  net.mCoordinator.App().RemoveNode(net.mIeee[2]);
  net.mScheduler.RunFor(kSecond);
  ASSERT_EQ(net.mCoordinator.Security()->KeySequenceNumber(), 1);
  const TimeUs powerOn = net.mScheduler.Now();
  const size_t hostBytesAtPowerOn = net.mSink.bytes.size();
  net.RebootNode(1, true);
  while (!(net.mNodes[1]->IsJoined() && net.mNodes[1]->Security().HasNetworkKey()) &&
         net.mScheduler.Now() < powerOn + 5 * kSecond) {
    net.mScheduler.RunFor(10000);
  }
  std::printf("rotation: node off during the rotation back with the key %.1f ms after power-on\n",
              static_cast<double>(net.mScheduler.Now() - powerOn) / 1000.0);
  ASSERT_TRUE(net.mNodes[1]->IsJoined());
  EXPECT_LE(net.mScheduler.Now() - powerOn, 2 * kSecond);
  EXPECT_EQ(net.mNodes[1]->Security().KeySequenceNumber(), 1);
  // Both remaining nodes stream under the new key: every sample taken in
  // 5 s reaches the host (node 1's indices restarted at its power-on: the
  // host link is decoded from there).
  net.mScheduler.RunFor(kSecond / 2);
  net.Mark();
  net.mScheduler.RunFor(5 * kSecond);
  net.Mark();
  net.Settle();
  const auto view = net.DecodeHost(hostBytesAtPowerOn);
  for (size_t i = 0; i < 2; ++i) {
    std::printf("rotation: node %zu after the rejoin delivered %.2f%%\n", i, net.DeliveryPercent(view, i));
    EXPECT_GE(net.DeliveryPercent(view, i), 99.0) << "node " << i;
  }
}

}  // namespace
}  // namespace bsn::security_test
