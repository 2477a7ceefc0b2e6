// bsn::mac::Mac in a beacon-enabled PAN over the simulated Medium: beacons
// on schedule from MLME-START(BO, SO), MLME-SYNC tracking on the devices,
// association, acknowledged data and polls with slotted CSMA-CA inside the
// CAP, beacon loss -> MLME-SYNC-LOSS -> MLME-SYNC again, and Wireshark's
// dissector reading what the Mac put on the air.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "../mac/mac_sim_util.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "tshark_fields.hpp"

namespace bsn::mac::test {
namespace {

constexpr TimeUs kFirstBeacon = 10000;

// A Star whose coordinator runs a beacon schedule.
struct BeaconPan {
  BeaconPan(size_t aDevices, uint8_t aBo, uint8_t aSo, uint64_t aSeed = 11) : star(aDevices, aSeed), bo(aBo), so(aSo) {
    start = star.coordinator->mac.MlmeStartRequest(BeaconStart(aBo, aSo, kFirstBeacon));
  }
  Mac& Coordinator() { return star.coordinator->mac; }
  Node& Device(size_t aIndex) { return *star.devices[aIndex]; }
  // The device follows the coordinator's beacon (PAN and coordinator known).
  Status Sync(size_t aIndex) {
    Mac& mac = Device(aIndex).mac;
    IgnoreStatus(mac.MlmeSet(PibAttribute::kPanId, kPan));
    IgnoreStatus(mac.MlmeSet(PibAttribute::kCoordShortAddress, 0x0000));
    return mac.MlmeSyncRequest(kChannel);
  }
  static void IgnoreStatus(Status) {}
  TimeUs Interval() const { return SuperframeTiming(bo, so).BeaconIntervalUs(); }
  TimeUs ActiveUs() const { return SuperframeTiming(bo, so).SuperframeDurationUs(); }

  Star star;
  uint8_t bo;
  uint8_t so;
  Status start = Status::kInvalidParameter;
};

struct Placement {
  TimeUs beaconStart;
  TimeUs offset;  // of the frame's SHR from the beacon's
};

// The last coordinator beacon that started at or before aTime.
Placement PlaceInSuperframe(const AirLog& aAir, uint32_t aCoordinatorNode, TimeUs aTime) {
  Placement placement{-1, 0};
  for (const AirLog::Tx& beacon : aAir.OfType(FrameType::kBeacon)) {
    if (beacon.node == aCoordinatorNode && beacon.start <= aTime) placement.beaconStart = beacon.start;
  }
  placement.offset = aTime - placement.beaconStart;
  return placement;
}

// Every frame other than beacons starts and ends inside the CAP of its
// superframe; frames sent with slotted CSMA-CA (all but ACKs) start on a
// backoff boundary counted from the beacon (7.5.1.4.1). Returns the number
// of frames checked.
int ExpectAllInCap(BeaconPan& aPan) {
  const uint32_t coordinator = aPan.star.coordinator->radio.NodeId();
  int checked = 0;
  for (const AirLog::Tx& tx : aPan.star.air.frames) {
    const uint8_t type = tx.psdu[0] & 7;
    if (type == static_cast<uint8_t>(FrameType::kBeacon)) continue;
    const Placement placement = PlaceInSuperframe(aPan.star.air, coordinator, tx.start);
    EXPECT_GE(placement.beaconStart, kFirstBeacon) << "a frame before the first beacon at " << tx.start;
    // After the beacon (at least its airtime) and ending before the active portion does.
    EXPECT_GT(placement.offset, phy::FrameAirtimeUs(20)) << "frame at " << tx.start;
    EXPECT_LE(tx.end - placement.beaconStart, aPan.ActiveUs()) << "frame past the CAP at " << tx.start;
    if (type != static_cast<uint8_t>(FrameType::kAck)) {
      EXPECT_EQ(placement.offset % kUnitBackoffUs, 0) << "frame off the backoff grid at " << tx.start;
    }
    ++checked;
  }
  return checked;
}

TEST(MacBeaconMode, StartValidatesOrdersAndRole) {
  Star star(1);
  MlmeStartParams params;
  params.panId = kPan;
  params.channel = kChannel;
  params.beaconOrder = 3;
  params.superframeOrder = 4;  // SO > BO
  EXPECT_EQ(star.coordinator->mac.MlmeStartRequest(params), Status::kInvalidParameter);
  params.beaconOrder = 15;  // nonbeacon with SO != 15
  EXPECT_EQ(star.coordinator->mac.MlmeStartRequest(params), Status::kInvalidParameter);
  params.beaconOrder = 4;
  params.panCoordinator = false;
  EXPECT_EQ(star.coordinator->mac.MlmeStartRequest(params), Status::kInvalidParameter);
  EXPECT_FALSE(star.coordinator->mac.BeaconSchedule().IsRunning());
  // MLME-SYNC needs the PAN and the coordinator's short address.
  EXPECT_EQ(star.devices[0]->mac.MlmeSyncRequest(kChannel), Status::kInvalidParameter);
  EXPECT_EQ(star.devices[0]->mac.MlmeSyncRequest(3), Status::kInvalidParameter);
}

TEST(MacBeaconMode, BeaconsOnScheduleCarryPibAndPayload) {
  BeaconPan pan(0, 4, 3);
  ASSERT_EQ(pan.start, Status::kSuccess);
  const uint8_t payload[] = {0xb5, 0x01, 0x02};
  ASSERT_EQ(pan.Coordinator().SetBeaconPayload(ByteView(payload, sizeof(payload))), Status::kSuccess);
  pan.star.scheduler.RunUntil(kFirstBeacon + 5 * pan.Interval() + 1000);
  const std::vector<AirLog::Tx> beacons = pan.star.air.OfType(FrameType::kBeacon);
  ASSERT_EQ(beacons.size(), 6u);
  for (size_t i = 0; i < beacons.size(); ++i) {
    EXPECT_EQ(beacons[i].start, kFirstBeacon + static_cast<TimeUs>(i) * pan.Interval());
    Frame frame;
    ASSERT_EQ(ParseFrame(ByteView(beacons[i].psdu.data(), beacons[i].psdu.size()), frame), Error::kNone);
    EXPECT_EQ(frame.beacon.superframe.beaconOrder, 4);
    EXPECT_EQ(frame.beacon.superframe.superframeOrder, 3);
    EXPECT_TRUE(frame.beacon.superframe.panCoordinator);
    EXPECT_TRUE(frame.beacon.superframe.associationPermit);  // macAssociationPermit set after MLME-START
    EXPECT_EQ(std::vector<uint8_t>(frame.payload.begin(), frame.payload.end()),
              std::vector<uint8_t>(payload, payload + sizeof(payload)));
    if (i > 0) {
      EXPECT_EQ(static_cast<uint8_t>(beacons[i].psdu[2] - beacons[i - 1].psdu[2]), 1);  // macBSN + 1
    }
  }
  EXPECT_EQ(pan.Coordinator().Counters().txBeacons, 6u);
}

TEST(MacBeaconMode, AssociationAndAcknowledgedDataInTheCap) {
  BeaconPan pan(1, 4, 4);  // BO = SO: no inactive portion
  ASSERT_EQ(pan.start, Status::kSuccess);
  pan.star.coordinator->upper.nextAddress = 0x0021;
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.star.scheduler.RunUntil(kFirstBeacon + 1000);
  Mac& device = pan.Device(0).mac;
  ASSERT_TRUE(device.IsBeaconSynchronised());
  EXPECT_EQ(device.Pib().beaconOrder, 4);  // taken from the beacon

  CapabilityInfo capability;
  capability.allocateAddress = true;
  ASSERT_EQ(device.MlmeAssociateRequest(kChannel, kPan, MacAddress::Short(0x0000), capability), Status::kSuccess);
  pan.star.scheduler.RunUntil(pan.star.scheduler.Now() + 4 * pan.Interval());
  ASSERT_EQ(pan.Device(0).upper.associateConfirms.size(), 1u);
  EXPECT_EQ(pan.Device(0).upper.associateConfirms[0], std::make_pair(ShortAddress{0x0021}, Status::kSuccess));
  EXPECT_EQ(pan.star.coordinator->upper.associateIndications.size(), 1u);

  const uint8_t msdu[] = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_EQ(device.McpsDataRequest(DataTo(0x0000, ByteView(msdu, sizeof(msdu)), 7)), Status::kSuccess);
  pan.star.scheduler.RunUntil(pan.star.scheduler.Now() + 2 * pan.Interval());
  ASSERT_EQ(pan.Device(0).upper.dataConfirms.size(), 1u);
  EXPECT_EQ(pan.Device(0).upper.dataConfirms[0].status, Status::kSuccess);
  ASSERT_EQ(pan.star.coordinator->upper.received.size(), 1u);
  EXPECT_EQ(pan.star.coordinator->upper.received[0].msdu, std::vector<uint8_t>(msdu, msdu + sizeof(msdu)));
  EXPECT_EQ(pan.star.coordinator->upper.received[0].indication.src, MacAddress::Short(0x0021));

  // Association request, its ACK, the data request, its ACK, the response,
  // its ACK, the data frame and its ACK: all in the CAP, on the grid.
  EXPECT_GE(ExpectAllInCap(pan), 8);
  EXPECT_GE(device.SlottedCounters().sent, 3u);
  EXPECT_GE(pan.Coordinator().SlottedCounters().sent, 1u);  // the association response
  EXPECT_EQ(device.Counters().txRetries, 0u);
}

TEST(MacBeaconMode, ContendingDevicesStayInsideTheCap) {
  BeaconPan pan(3, 6, 3);  // active 122.88 ms of a 983.04 ms interval
  ASSERT_EQ(pan.start, Status::kSuccess);
  for (size_t i = 0; i < 3; ++i) {
    pan.star.Join(i);
    ASSERT_EQ(pan.Sync(i), Status::kSuccess);
  }
  pan.star.scheduler.RunUntil(kFirstBeacon + pan.ActiveUs() / 2);  // mid-CAP, synchronised
  uint8_t msdu[60] = {};
  for (size_t i = 0; i < 3; ++i) {
    for (uint8_t k = 0; k < 8; ++k) {
      msdu[0] = k;
      ASSERT_EQ(pan.Device(i).mac.McpsDataRequest(DataTo(0x0000, ByteView(msdu, sizeof(msdu)), k)), Status::kSuccess);
    }
  }
  pan.star.scheduler.RunUntil(kFirstBeacon + 4 * pan.Interval());
  // A saturated CAP (24 frames of 75 octets queued at once): slotted
  // CSMA-CA may give up on a few (CHANNEL_ACCESS_FAILURE after
  // macMaxCSMABackoffs busy CCAs), but every request is confirmed, every
  // SUCCESS was acknowledged by a coordinator that got the frame once, and
  // no frame needed a retry (no collisions on the boundary grid).
  size_t delivered = 0;
  for (size_t i = 0; i < 3; ++i) {
    ASSERT_EQ(pan.Device(i).upper.dataConfirms.size(), 8u);
    for (const McpsDataConfirm& confirm : pan.Device(i).upper.dataConfirms) {
      EXPECT_TRUE(confirm.status == Status::kSuccess || confirm.status == Status::kChannelAccessFailure);
      delivered += confirm.status == Status::kSuccess;
    }
    EXPECT_EQ(pan.Device(i).mac.Counters().txNoAck, 0u);
  }
  EXPECT_GE(delivered, 20u);
  EXPECT_EQ(pan.star.coordinator->upper.received.size(), delivered);
  EXPECT_EQ(ExpectAllInCap(pan), static_cast<int>(2 * delivered));  // each data frame and its ACK
  uint32_t deferred = 0;
  for (size_t i = 0; i < 3; ++i) deferred += pan.Device(i).mac.SlottedCounters().deferredToNextCap;
  EXPECT_GT(deferred, 0u);  // the first CAP was half over: some waited for the next one
}

TEST(MacBeaconMode, PollForIndirectDataInTheCap) {
  BeaconPan pan(1, 4, 4);
  ASSERT_EQ(pan.start, Status::kSuccess);
  pan.star.Join(0);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.star.scheduler.RunUntil(kFirstBeacon + 1000);
  const uint8_t msdu[] = {0xca, 0xfe};
  McpsDataRequest request = DataTo(0x0001, ByteView(msdu, sizeof(msdu)), 3);
  request.indirect = true;
  ASSERT_EQ(pan.Coordinator().McpsDataRequest(request), Status::kSuccess);
  ASSERT_EQ(pan.Device(0).mac.MlmePollRequest(MacAddress::Short(0x0000), kPan), Status::kSuccess);
  pan.star.scheduler.RunUntil(kFirstBeacon + 3 * pan.Interval());
  EXPECT_EQ(pan.Device(0).upper.polls, std::vector<Status>{Status::kSuccess});
  ASSERT_EQ(pan.Device(0).upper.received.size(), 1u);
  EXPECT_EQ(pan.Device(0).upper.received[0].msdu, std::vector<uint8_t>(msdu, msdu + sizeof(msdu)));
  ASSERT_EQ(pan.star.coordinator->upper.dataConfirms.size(), 1u);
  EXPECT_EQ(pan.star.coordinator->upper.dataConfirms[0].status, Status::kSuccess);
  EXPECT_GE(ExpectAllInCap(pan), 4);
}

TEST(MacBeaconMode, BeaconLossSyncLossAndResync) {
  BeaconPan pan(1, 4, 2);
  ASSERT_EQ(pan.start, Status::kSuccess);
  pan.star.Join(0);
  Node& node = pan.Device(0);
  ASSERT_FALSE(node.mac.Pib().rxOnWhenIdle);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.star.scheduler.RunUntil(kFirstBeacon + 3 * pan.Interval() + 1000);
  EXPECT_EQ(node.mac.Counters().rxTrackedBeacons, 4u);
  // macRxOnWhenIdle false: between beacons the receiver is off.
  pan.star.scheduler.RunUntil(kFirstBeacon + 3 * pan.Interval() + pan.Interval() / 2);
  EXPECT_FALSE(node.radio.IsReceiving());

  // Two beacons lost: the schedule holds and the next beacon resynchronises.
  const uint32_t a = pan.star.coordinator->radio.NodeId();
  const uint32_t b = node.radio.NodeId();
  pan.star.medium.SetLinkPathLoss(a, b, 250.0);
  pan.star.scheduler.RunUntil(kFirstBeacon + 5 * pan.Interval() + 1000);
  pan.star.medium.SetLinkPathLoss(a, b, 60.0);
  pan.star.scheduler.RunUntil(kFirstBeacon + 7 * pan.Interval() + 1000);
  EXPECT_TRUE(node.upper.syncLosses.empty());
  EXPECT_TRUE(node.mac.IsBeaconSynchronised());
  EXPECT_EQ(node.mac.Tracker().Counters().resyncs, 1u);

  // Four in a row: MLME-SYNC-LOSS(BEACON_LOSS); frames fail until MLME-SYNC.
  pan.star.medium.SetLinkPathLoss(a, b, 250.0);
  pan.star.scheduler.RunUntil(kFirstBeacon + 12 * pan.Interval() + 1000);
  EXPECT_EQ(node.upper.syncLosses, std::vector<Status>{Status::kBeaconLoss});
  EXPECT_FALSE(node.mac.IsBeaconSynchronised());
  EXPECT_EQ(node.mac.Counters().syncLosses, 1u);
  const uint8_t msdu[] = {9, 9};
  ASSERT_EQ(node.mac.McpsDataRequest(DataTo(0x0000, ByteView(msdu, sizeof(msdu)), 1)), Status::kSuccess);
  pan.star.scheduler.RunUntil(pan.star.scheduler.Now() + 1000);
  ASSERT_EQ(node.upper.dataConfirms.size(), 1u);
  EXPECT_EQ(node.upper.dataConfirms[0].status, Status::kChannelAccessFailure);

  pan.star.medium.SetLinkPathLoss(a, b, 60.0);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  ASSERT_EQ(node.mac.McpsDataRequest(DataTo(0x0000, ByteView(msdu, sizeof(msdu)), 2)), Status::kSuccess);
  pan.star.scheduler.RunUntil(pan.star.scheduler.Now() + 2 * pan.Interval());
  EXPECT_TRUE(node.mac.IsBeaconSynchronised());
  ASSERT_EQ(node.upper.dataConfirms.size(), 2u);
  EXPECT_EQ(node.upper.dataConfirms[1].status, Status::kSuccess);  // waited for the beacon, then the CAP
  EXPECT_EQ(pan.star.coordinator->upper.received.size(), 1u);
  EXPECT_GE(ExpectAllInCap(pan), 2);
}

TEST(MacBeaconMode, SameSeedSameAir) {
  auto run = [](uint64_t aSeed) {
    BeaconPan pan(2, 5, 4, aSeed);
    for (size_t i = 0; i < 2; ++i) {
      pan.star.Join(i);
      (void)pan.Sync(i);
    }
    pan.star.scheduler.RunUntil(kFirstBeacon + 1000);
    uint8_t msdu[20] = {};
    for (size_t i = 0; i < 2; ++i) {
      for (uint8_t k = 0; k < 4; ++k) (void)pan.Device(i).mac.McpsDataRequest(DataTo(0, ByteView(msdu, 20), k));
    }
    pan.star.scheduler.RunUntil(kFirstBeacon + 2 * pan.Interval());
    std::vector<TimeUs> starts;
    for (const AirLog::Tx& tx : pan.star.air.frames) starts.push_back(tx.start);
    return starts;
  };
  EXPECT_EQ(run(5), run(5));
  EXPECT_NE(run(5), run(6));
}

// tshark (Wireshark's dissector, not ours) reads the Mac's beacons and the
// association commands sent in the CAP.
TEST(MacBeaconMode, TsharkReadsTheMacBeaconsAndCommands) {
  if (std::system("tshark -v > /dev/null 2>&1") != 0) GTEST_SKIP() << "tshark not installed (tools/setup.sh)";
  const std::string path = testing::TempDir() + "/bsn_mac_beacon_mode.pcap";
  {
    BeaconPan pan(1, 5, 4);
    ASSERT_EQ(pan.start, Status::kSuccess);
    phy::PcapSniffer sniffer(pan.star.medium, path);
    ASSERT_TRUE(sniffer.Ok());
    pan.star.coordinator->upper.nextAddress = 0x0033;
    ASSERT_EQ(pan.Sync(0), Status::kSuccess);
    pan.star.scheduler.RunUntil(kFirstBeacon + 1000);
    CapabilityInfo capability;
    capability.allocateAddress = true;
    ASSERT_EQ(pan.Device(0).mac.MlmeAssociateRequest(kChannel, kPan, MacAddress::Short(0), capability),
              Status::kSuccess);
    pan.star.scheduler.RunUntil(kFirstBeacon + 4 * pan.Interval() + 1000);
    ASSERT_EQ(pan.Device(0).upper.associateConfirms.size(), 1u);
    sniffer.Flush();
  }
  const std::string fields =
      " -e wpan.frame_type -e wpan.beacon_order -e wpan.superframe_order -e wpan.cap -e wpan.bcn_coord"
      " -e wpan.assoc_permit -e wpan.cmd -e wpan.asoc.addr -e _ws.malformed";
  const auto rows =
      Rows(RunCapture("tshark -r '" + path + "' -T fields -E occurrence=f" + fields + " 2>/dev/null"), 9);
  int beacons = 0;
  std::vector<int> commands;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 9u) << "unexpected tshark output";
    EXPECT_TRUE(row[8].empty()) << "malformed packet";
    const int type = std::stoi(row[0], nullptr, 0);
    if (type == 0) {
      ++beacons;
      EXPECT_EQ(std::stoi(row[1], nullptr, 0), 5);
      EXPECT_EQ(std::stoi(row[2], nullptr, 0), 4);
      EXPECT_EQ(std::stoi(row[3], nullptr, 0), 15);
      EXPECT_TRUE(row[4] == "1" || row[4] == "True") << row[4];
      EXPECT_TRUE(row[5] == "1" || row[5] == "True") << row[5];
    } else if (type == 3) {
      commands.push_back(std::stoi(row[6], nullptr, 0));
      if (commands.back() == 2) {
        EXPECT_EQ(std::stoi(row[7], nullptr, 0), 0x0033);
      }
    }
  }
  EXPECT_GE(beacons, 5);
  // Association request (1), data request (4), association response (2).
  EXPECT_EQ(commands, (std::vector<int>{1, 4, 2}));
}

}  // namespace
}  // namespace bsn::mac::test
