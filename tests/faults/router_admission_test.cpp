// Admission through a router under security (docs/security.md "Children
// of a router"): the router reports a joining child to the coordinator
// (Update-Device), the coordinator tunnels the child's Transport-Key to the
// router APS-secured under the child's key-transport key, the router
// relays it unsecured at the MAC, and the network key is never on air in
// clear. A device the coordinator does not know is sent away; one with the
// wrong install code never gets the key.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "../security_attacks/rogue_frames.hpp"
#include "../security_attacks/tshark_pcap.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/coordinator/trust_centre_frames.hpp"
#include "bsn/nwk/nwk_frame.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "fault_network.hpp"

namespace bsn::faults {
namespace {

// Every frame on air, as sent.
struct AirRecorder final : phy::MediumObserver {
  void HandleTxStart(const phy::TxTrace& aTx) override {
    if (aTx.isFrame) frames.emplace_back(aTx.psdu, aTx.psdu + aTx.length);
  }
  std::vector<std::vector<uint8_t>> frames;
};

struct AtRest final : node::TruthProvider {
  node::TruthState GetTruth(TimeUs) const override { return {}; }
};

bool Contains(const std::vector<uint8_t>& aBytes, const uint8_t* aNeedle, size_t aLength) {
  return std::search(aBytes.begin(), aBytes.end(), aNeedle, aNeedle + aLength) != aBytes.end();
}

FaultNetworkConfig TwoBehindTheRouter() {
  FaultNetworkConfig config;
  config.nodes = 4;
  config.routerChildren = 2;
  return config;
}

TEST(RouterAdmissionTest, ChildrenGetTheKeyThroughTheRouterNeverInClear) {
  FaultNetwork network(TwoBehindTheRouter());
  AirRecorder air;
  network.Medium().AddObserver(&air);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(2000000);
  const uint64_t coordinatorIeee = network.Coordinator()->Mac().GetExtendedAddress();
  const uint16_t router = network.Router()->ShortAddress();
  std::vector<uint16_t> children;
  for (size_t i = 0; i < network.NodeCount(); ++i) {
    if (!network.IsRouterChild(i)) continue;
    sim::NodeDevice& node = *network.Node(i);
    children.push_back(node.ShortAddress());
    EXPECT_EQ(node.Nlme().ParentAddress(), router) << "node " << i + 1;
    EXPECT_TRUE(node.Security().HasNetworkKey()) << "node " << i + 1;
    EXPECT_EQ(node.Security().Counters().keysInstalled, 1u) << "node " << i + 1;
    EXPECT_EQ(node.Security().TrustCentreIeee(), coordinatorIeee) << "node " << i + 1;
    EXPECT_GT(network.ReceivedCount(i), 50u) << "node " << i + 1;
  }
  const coordinator::RouterSecurityCounters& relay = network.Router()->ChildAdmission().Counters();
  EXPECT_EQ(relay.updatesSent, 2u);
  EXPECT_GE(relay.keysRelayed, 2u);
  EXPECT_EQ(relay.tunnelsRefused, 0u);
  const coordinator::CoordinatorSecurityCounters& tc = network.Coordinator()->Security()->Counters();
  EXPECT_EQ(tc.updatesReceived, 2u);
  EXPECT_GE(tc.remoteKeysSent, 2u);
  EXPECT_EQ(tc.remoteJoinsCompleted, 2u);
  EXPECT_EQ(tc.remoteJoinsRefused, 0u);
  EXPECT_EQ(network.Coordinator()->Security()->PendingRemoteJoiners(), 0u);
  // The coordinator's node table knows them by IEEE address (the host binds their streams to it).
  for (size_t i = 0; i < network.NodeCount(); ++i) {
    bool known = false;
    for (const coordinator::NodeRecord& record : network.Coordinator()->App().Nodes()) {
      known = known || (record.inUse && record.ieeeAddress == network.NodeIeee(i));
    }
    EXPECT_TRUE(known) << "node " << i + 1 << " not in the coordinator's node table";
  }
  // On air: the network key nowhere; the only unsecured data frames are
  // the router's relayed Transport-Keys to its joining children.
  size_t unsecuredData = 0;
  for (const auto& psdu : air.frames) {
    EXPECT_FALSE(Contains(psdu, network.NetworkKey(), 16));
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame) != Error::kNone || !frame.IsData()) continue;
    if (frame.securityEnabled) {
      EXPECT_TRUE(mac::SecurityLevelAtLeast(frame.security.level, mac::SecurityLevel::kEncMic32));
      continue;
    }
    ++unsecuredData;
    EXPECT_EQ(frame.src.shortAddress, router);
    EXPECT_NE(std::find(children.begin(), children.end(), frame.dst.shortAddress), children.end());
  }
  std::printf("router admission: %zu frames on air, %zu unsecured data frames (relayed keys), %u tunnels sent\n",
              air.frames.size(), unsecuredData, tc.remoteKeysSent);
  EXPECT_GE(unsecuredData, 2u);
  EXPECT_LE(unsecuredData, relay.keysRelayed);
}

TEST(RouterAdmissionTest, UnknownDeviceIsSentAwayAndWrongInstallCodeGetsNoKey) {
  FaultNetwork network(TwoBehindTheRouter());
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  AtRest truth;
  // Near the router: the coordinator permits no joins, so both try the router.
  sim::NodeDeviceConfig unknown;
  unknown.ieeeAddress = 0x00124b0000d00001ULL;  // never commissioned
  unknown.streamId = 7000;
  unknown.channelMask = 1u << 15;
  sim::NodeDeviceConfig wrongCode = unknown;
  wrongCode.ieeeAddress = 0x00124b0000d00002ULL;
  wrongCode.streamId = 7100;
  wrongCode.hasInstallCode = true;
  sim::MakeSimulatedInstallCode(0x00124b0000d0ffffULL, wrongCode.installCode);  // another device's code
  uint8_t code[coordinator::kInstallCodeLength];
  sim::MakeSimulatedInstallCode(wrongCode.ieeeAddress, code);
  ASSERT_EQ(network.Coordinator()->App().CommissionNode(wrongCode.ieeeAddress, ByteView(code, sizeof(code))),
            Error::kNone);
  sim::NodeDevice a(network.Scheduler(), network.Medium(), phy::Position{0.3, 0.05, 0.3}, truth, unknown);
  sim::NodeDevice b(network.Scheduler(), network.Medium(), phy::Position{0.3, -0.05, 0.3}, truth, wrongCode);
  const coordinator::CoordinatorSecurityCounters& tc = network.Coordinator()->Security()->Counters();
  const uint32_t keysSentBefore = tc.remoteKeysSent;
  ASSERT_EQ(a.Join(), Error::kNone);
  network.RunFor(100000);
  ASSERT_EQ(b.Join(), Error::kNone);
  network.RunFor(3000000);
  EXPECT_GE(tc.remoteJoinsRefused, 1u);
  EXPECT_GE(network.Router()->ChildAdmission().Counters().removals, 1u);
  EXPECT_FALSE(a.Security().HasNetworkKey());
  EXPECT_FALSE(a.IsJoined());  // told to leave by the router
  EXPECT_FALSE(b.Security().HasNetworkKey());
  EXPECT_GE(b.Security().Counters().keysRefused, 1u);  // its Transport-Key fails the APS MIC
  EXPECT_EQ(a.App().GetCounters().samplesTaken, 0u);
  EXPECT_EQ(b.App().GetCounters().samplesTaken, 0u);
  // The coordinator gives the device with the wrong code up after
  // kMaxRemoteKeySends tunneled keys (one per second), freeing its slot,
  // though the device ends its join after each key wait
  // (coordinator::kKeyWaitTimeoutUs) and joins again (a new Update-Device
  // keeps the count). A key sent while it is away (one at most: it is back
  // within a resend interval) is lost, not refused.
  network.RunFor(8000000);
  EXPECT_EQ(network.Coordinator()->Security()->PendingRemoteJoiners(), 0u);
  EXPECT_EQ(tc.remoteJoinsExpired, 1u);
  EXPECT_EQ(tc.remoteKeysSent, keysSentBefore + coordinator::kMaxRemoteKeySends);
  const coordinator::JoinerCounters& joiner = b.Security().Counters();
  EXPECT_GE(joiner.keyWaitsExpired, 1u);
  EXPECT_LE(joiner.keysRefused, coordinator::kMaxRemoteKeySends);
  EXPECT_GE(joiner.keysRefused + joiner.keyWaitsExpired, coordinator::kMaxRemoteKeySends);
  EXPECT_FALSE(b.IsJoined());  // and had its router send it away
  for (const coordinator::NodeRecord& record : network.Coordinator()->App().Nodes()) {
    EXPECT_FALSE(record.inUse && record.ieeeAddress == wrongCode.ieeeAddress) << "its node-table row is kept";
  }
  EXPECT_GE(network.Router()->ChildAdmission().Counters().removals, 2u);
  std::printf("router admission refused: unknown device removed (%u Remove-Device), wrong install code: %u keys "
              "refused, %u key waits expired\n",
              network.Router()->ChildAdmission().Counters().removals, joiner.keysRefused, joiner.keyWaitsExpired);
  // The network's own nodes are unaffected.
  EXPECT_EQ(network.UnattributedSamples(), 0u);
  for (size_t i = 0; i < network.NodeCount(); ++i) EXPECT_GT(network.ReceivedCount(i), 100u) << "node " << i + 1;
}

// An unsecured MAC data frame from aSource to aRouter carrying a BSN
// orientation batch for the coordinator (what a joiner without the key, or
// a forger using its address, would like relayed).
std::vector<uint8_t> UnsecuredBatchVia(uint16_t aPan, uint16_t aSource, uint16_t aRouter, uint8_t aSequence) {
  static constexpr uint8_t kMarker[] = {'N', 'O', '-', 'K', 'E', 'Y'};
  const std::vector<uint8_t> nsdu = rogue::NwkBatchToCoordinator(aSource, aSequence, ByteView(kMarker, sizeof(kMarker)), 2);
  return rogue::Written(rogue::DataFrame(aPan, aSource, aSequence, nsdu, aRouter));
}

// A child still joining through the router (here: one whose install code
// is wrong, so it stays exempt there) is exempt for data requests only:
// unsecured data from its address is refused at the router, never relayed.
TEST(RouterAdmissionTest, JoiningChildsUnsecuredDataIsNeverRelayed) {
  FaultNetwork network(TwoBehindTheRouter());
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  AtRest truth;
  sim::NodeDeviceConfig config;
  config.ieeeAddress = 0x00124b0000d00003ULL;
  config.streamId = 7200;
  config.channelMask = 1u << 15;
  config.hasInstallCode = true;
  sim::MakeSimulatedInstallCode(0x00124b0000d0fffeULL, config.installCode);  // not the commissioned one
  uint8_t code[coordinator::kInstallCodeLength];
  sim::MakeSimulatedInstallCode(config.ieeeAddress, code);
  ASSERT_EQ(network.Coordinator()->App().CommissionNode(config.ieeeAddress, ByteView(code, sizeof(code))),
            Error::kNone);
  sim::NodeDevice joiner(network.Scheduler(), network.Medium(), phy::Position{0.3, 0.0, 0.3}, truth, config);
  ASSERT_EQ(joiner.Join(), Error::kNone);
  ASSERT_GE(network.RunUntil([&] { return joiner.IsJoined(); }, 2000000), 0);
  ASSERT_EQ(joiner.Nlme().ParentAddress(), network.Router()->ShortAddress());
  phy::SimRadio rogue(network.Medium(), phy::Position{0.3, 0.1, 0.3});
  ASSERT_EQ(rogue.SetChannel(15), Error::kNone);
  const uint32_t refusedBefore = network.Router()->Security().Security().Counters().improperSecurityLevel;
  constexpr int kFrames = 50;
  int sent = 0;
  for (int i = 0; i < kFrames; ++i) {
    const auto psdu = UnsecuredBatchVia(network.Coordinator()->App().PanId(), joiner.ShortAddress(),
                                        network.Router()->ShortAddress(), static_cast<uint8_t>(i));
    sent += rogue.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())) == Error::kNone ? 1 : 0;
    network.RunFor(20000);
  }
  network.RunFor(500000);
  const uint32_t refused = network.Router()->Security().Security().Counters().improperSecurityLevel - refusedBefore;
  std::printf("router admission: %d unsecured data frames as a joining child, %u refused at the router\n", sent,
              refused);
  // The rogue sends without CCA: some frames collide with the network's own.
  EXPECT_GE(refused, static_cast<uint32_t>(sent) * 7 / 10);
  EXPECT_FALSE(joiner.Security().HasNetworkKey());
  for (const coordinator::NodeRecord& record : network.Coordinator()->App().Nodes()) {
    if (record.inUse && record.ieeeAddress == config.ieeeAddress) {
      EXPECT_EQ(record.framesReceived, 0u);
    }
    EXPECT_FALSE(record.inUse && record.shortAddress == joiner.ShortAddress() && record.framesReceived > 0);
  }
  EXPECT_EQ(network.UnattributedSamples(), 0u);
}

// Wireshark's ZigBee dissector reads our admission commands as the
// standard's: the router's Update-Device and the coordinator's Tunnel
// (decrypted with the network key, our procedure, and re-framed in clear),
// and the relayed inner frame (unsecured at the MAC, as on air) as an
// APS-secured command under a key-transport key from the coordinator.
TEST(RouterAdmissionTest, TsharkReadsUpdateDeviceTunnelAndTheRelayedKey) {
  if (!tshark::Available()) GTEST_SKIP() << "tshark not installed";
  FaultNetwork network(TwoBehindTheRouter());
  AirRecorder air;
  network.Medium().AddObserver(&air);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(500000);
  crypto::SoftwareAesEngine aes;
  const uint16_t router = network.Router()->ShortAddress();
  const uint64_t coordinatorIeee = network.Coordinator()->Mac().GetExtendedAddress();
  std::vector<std::vector<uint8_t>> frames;
  for (const auto& psdu : air.frames) {
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(psdu.data(), psdu.size()), frame) != Error::kNone || !frame.IsData() ||
        !frame.src.IsShort() || !frame.dst.IsShort()) {
      continue;
    }
    if (!frame.securityEnabled) {
      frames.push_back(psdu);  // the router's relays
      continue;
    }
    const bool up = frame.src.shortAddress == router && frame.dst.shortAddress == 0x0000;
    const bool down = frame.src.shortAddress == 0x0000 && frame.dst.shortAddress == router;
    if (!up && !down) continue;
    std::vector<uint8_t> plain = psdu;
    ASSERT_EQ(mac::ParseFrame(ByteView(plain.data(), plain.size()), frame), Error::kNone);
    if (mac::UnsecureFrame(aes, network.NetworkKey(), up ? network.RouterIeee() : coordinatorIeee,
                           MutableByteView(plain.data(), plain.size()), frame) != Error::kNone) {
      continue;  // under the router's link key (its own admission)
    }
    frame.securityEnabled = false;
    frame.mic = ByteView();
    frames.push_back(rogue::Written(frame));
  }
  const std::string pcap = ::testing::TempDir() + "/bsn_router_admission.pcap";
  tshark::WritePcap(pcap, frames);
  const std::string json = tshark::Run(pcap, "");
  ASSERT_NE(json.find("zbee_aps"), std::string::npos) << json.substr(0, 3000);
  for (size_t i = 0; i < network.NodeCount(); ++i) {
    if (!network.IsRouterChild(i)) continue;
    uint8_t eui[8];
    for (int k = 0; k < 8; ++k) eui[k] = static_cast<uint8_t>(network.NodeIeee(i) >> (8 * (7 - k)));
    const std::string child = tshark::HexColons(eui, 8);
    char address[8];
    std::snprintf(address, sizeof(address), "0x%04x", network.Node(i)->ShortAddress());
    EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.device", child)) << "no Update-Device for " << child;
    EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.addr", address)) << "no Update-Device for " << address;
    EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.dst", child)) << "no Tunnel for " << child;
  }
  EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.id", "0x06"));             // Update-Device
  EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.update_status", "0x01"));  // standard device unsecured join
  EXPECT_TRUE(tshark::HasField(json, "zbee_aps.cmd.id", "0x0e"));             // Tunnel
  // The tunneled (and relayed) frame: APS-secured under a key-transport
  // key (05-3474 Table 4-40 key identifier 0x02), extended nonce from the coordinator.
  uint8_t tc[8];
  for (int k = 0; k < 8; ++k) tc[k] = static_cast<uint8_t>(coordinatorIeee >> (8 * (7 - k)));
  EXPECT_TRUE(tshark::HasField(json, "zbee.sec.key_id", "0x02"));
  EXPECT_TRUE(tshark::HasField(json, "zbee.sec.src64", tshark::HexColons(tc, 8)));
  EXPECT_EQ(json.find("zbee_aps.cmd.key\""), std::string::npos);  // the key itself nowhere readable
  std::printf("tshark: %zu frames, Update-Device, Tunnel and the APS-secured relayed key dissected\n", frames.size());
}

// Only a router of the coordinator's may report children: an end device
// that holds the network key (an insider) forging Update-Device commands
// for another node, to move that node's address in the coordinator's
// tables, is refused, and the node streams on.
TEST(RouterAdmissionTest, UpdateDeviceFromAnEndDeviceIsRefused) {
  FaultNetwork network(TwoBehindTheRouter());
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(1000000);
  sim::NodeDevice& insider = *network.Node(0);  // a child of the coordinator
  const size_t victim = 2;                      // a child of the router
  const uint16_t victimShort = network.Node(victim)->ShortAddress();
  const uint16_t pan = network.Coordinator()->App().PanId();
  phy::SimRadio rogue(network.Medium(), phy::Position{0.2, 0.0, -0.3});
  ASSERT_EQ(rogue.SetChannel(15), Error::kNone);
  const coordinator::CoordinatorSecurityCounters& tc = network.Coordinator()->Security()->Counters();
  const uint32_t refusedBefore = tc.updatesRefused;
  const uint32_t receivedBefore = tc.updatesReceived;
  int sent = 0;
  for (int i = 0; i < 20; ++i) {
    coordinator::UpdateDevice update;
    update.deviceIeee = network.NodeIeee(victim);
    update.deviceShort = static_cast<uint16_t>(0x1200 + i);
    uint8_t aps[coordinator::kUpdateDeviceFrameLength] = {};
    ByteWriter apsWriter(aps, sizeof(aps));
    ASSERT_EQ(coordinator::WriteUpdateDeviceFrame(update, static_cast<uint8_t>(i), apsWriter), Error::kNone);
    uint8_t nsdu[64] = {};
    ByteWriter nwkWriter(nsdu, sizeof(nsdu));
    nwk::NwkHeader header;
    header.dst = 0x0000;
    header.src = insider.ShortAddress();
    header.radius = 1;
    header.seq = static_cast<uint8_t>(200 + i);
    ASSERT_EQ(nwk::WriteNwkFrame(header, apsWriter.Written(), nwkWriter), Error::kNone);
    const std::vector<uint8_t> payload(nsdu, nsdu + nwkWriter.Length());
    const auto psdu = rogue::SecuredAs(network.NetworkKey(), network.NodeIeee(0), 5000000 + i,
                                       rogue::DataFrame(pan, insider.ShortAddress(), static_cast<uint8_t>(i), payload));
    sent += rogue.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())) == Error::kNone ? 1 : 0;
    network.RunFor(50000);
  }
  network.RunFor(1000000);
  const uint32_t refused = tc.updatesRefused - refusedBefore;
  std::printf("router admission: %d Update-Device forgeries from an end device, %u refused, %u accepted\n", sent,
              refused, tc.updatesReceived - receivedBefore);
  EXPECT_EQ(tc.updatesReceived, receivedBefore);
  EXPECT_GE(refused, static_cast<uint32_t>(sent) * 7 / 10);  // sent without CCA: some collide
  for (const coordinator::NodeRecord& record : network.Coordinator()->App().Nodes()) {
    if (record.inUse && record.ieeeAddress == network.NodeIeee(victim)) {
      EXPECT_EQ(record.shortAddress, victimShort);
    }
  }
  const uint64_t before = network.ReceivedCount(victim);
  network.RunFor(1000000);
  EXPECT_GE(network.ReceivedCount(victim) - before, 45u);
}

// A removal rotates the network key (docs/security.md "Key rotation"): the
// router's children get the next key through the router (APS-secured for
// each) and switch with the rest, so they keep streaming.
TEST(RouterAdmissionTest, RouterChildrenFollowAKeyRotation) {
  FaultNetwork network(TwoBehindTheRouter());
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(1000000);
  network.Coordinator()->App().RemoveNode(network.NodeIeee(0));
  network.RunFor(1000000);
  std::vector<uint64_t> before;
  for (size_t i = 0; i < network.NodeCount(); ++i) before.push_back(network.ReceivedCount(i));
  network.RunFor(2000000);
  EXPECT_EQ(network.Coordinator()->Security()->KeySequenceNumber(), 1u);
  EXPECT_EQ(network.Router()->Security().KeySequenceNumber(), 1u);
  EXPECT_GE(network.Router()->ChildAdmission().Counters().switchKeysRelayed, 2u);
  for (size_t i = 1; i < network.NodeCount(); ++i) {
    EXPECT_EQ(network.Node(i)->Security().KeySequenceNumber(), 1u) << "node " << i + 1;
    // 2 s at 50 Hz under the new key: at least 90 % delivered.
    EXPECT_GE(network.ReceivedCount(i) - before[i], 90u) << "node " << i + 1;
  }
  std::printf("router children and a rotation: key sequence %u at nodes 3/4 (%u at the router), %u Switch-Key copies "
              "relayed, node 3/4 delivered %llu/%llu samples in the 2 s after\n",
              network.Node(2)->Security().KeySequenceNumber(), network.Router()->Security().KeySequenceNumber(),
              network.Router()->ChildAdmission().Counters().switchKeysRelayed,
              static_cast<unsigned long long>(network.ReceivedCount(2) - before[2]),
              static_cast<unsigned long long>(network.ReceivedCount(3) - before[3]));
}

// A lost Update-Device (05-3474 4.6.3.2): the trust centre never hears of
// the child, so no key is ever tunneled to it. The child's key wait
// (apsSecurityTimeOutPeriod, coordinator::kKeyWaitTimeoutUs) ends its join:
// it leaves, associates with the router again, and the router's second
// Update-Device gets it its key. Without the key wait it stays joined
// with no key for ever.
TEST(RouterAdmissionTest, LostUpdateDeviceChildJoinsAgainAndGetsItsKey) {
  FaultNetwork network(TwoBehindTheRouter());
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(1000000);
  const size_t child = 3;
  ASSERT_TRUE(network.IsRouterChild(child));
  const coordinator::CoordinatorSecurityCounters& tc = network.Coordinator()->Security()->Counters();
  const coordinator::RouterSecurityCounters& relay = network.Router()->ChildAdmission().Counters();
  network.NodeOff(child);
  network.RunFor(100000);
  // Every frame between the router and the coordinator lost (both ways,
  // MAC retries included) from the child's power-on until it is joined
  // and the router has sent its Update-Device.
  const uint32_t router = network.Router()->Radio().NodeId();
  const uint32_t coordinator = network.CoordinatorRadio()->NodeId();
  const uint32_t updatesSent = relay.updatesSent;
  const uint32_t updatesReceived = tc.updatesReceived;
  network.Medium().SetLinkFrameErrorRate(router, coordinator, 1.0);
  network.NodeOn(child);
  ASSERT_GE(network.RunUntil([&] { return network.Node(child)->IsJoined() && relay.updatesSent > updatesSent; },
                             3000000),
            0)
      << network.JoinReport();
  network.RunFor(100000);  // the Update-Device's MAC retries fail too
  network.Medium().SetLinkFrameErrorRate(router, coordinator, 0.0);
  const TimeUs lostAt = network.Now();
  sim::NodeDevice& node = *network.Node(child);
  ASSERT_EQ(relay.updatesSent, updatesSent + 1);
  ASSERT_EQ(tc.updatesReceived, updatesReceived) << "the Update-Device got through: nothing was lost";
  EXPECT_EQ(node.Nlme().ParentAddress(), network.Router()->ShortAddress());
  EXPECT_FALSE(node.Security().HasNetworkKey());
  EXPECT_TRUE(node.Security().IsWaitingForKey());
  // Bound: the key wait, the join retry (0.2-0.6 s), association and one
  // tunneled key, with a second to spare.
  const TimeUs bound = coordinator::kKeyWaitTimeoutUs + 2000000;
  const TimeUs keyed = network.RunUntil([&] { return node.Security().HasNetworkKey(); }, bound);
  ASSERT_GE(keyed, 0) << "no key " << bound / 1000 << " ms after the Update-Device was lost";
  std::printf("router admission: Update-Device lost, child keyed %.0f ms later (%u key wait expired, %u Update-Devices)\n",
              keyed / 1000.0, node.Security().Counters().keyWaitsExpired, relay.updatesSent - updatesSent);
  EXPECT_GE(network.Now() - lostAt, static_cast<TimeUs>(coordinator::kKeyWaitTimeoutUs) - 200000);
  EXPECT_EQ(node.Security().Counters().keyWaitsExpired, 1u);
  EXPECT_EQ(node.Security().Counters().keysInstalled, 1u);
  EXPECT_EQ(relay.updatesSent, updatesSent + 2);
  EXPECT_EQ(tc.updatesReceived, updatesReceived + 1);
  EXPECT_EQ(node.Nlme().ParentAddress(), network.Router()->ShortAddress());
  // It streams again (after its application's start), and the host
  // knows it by its EUI-64.
  network.RunFor(500000);
  const uint64_t before = network.ReceivedCount(child);
  network.RunFor(1000000);
  EXPECT_GE(network.ReceivedCount(child) - before, 45u);
  EXPECT_EQ(network.UnattributedSamples(), 0u);
  EXPECT_EQ(network.Coordinator()->Security()->PendingRemoteJoiners(), 0u);
}

}  // namespace
}  // namespace bsn::faults
