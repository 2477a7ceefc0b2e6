// GTSs through bsn::mac::Mac over the simulated Medium (802.15.4-2006
// 7.1.7, 7.5.7): MLME-GTS.request on a device (the command in the CAP with
// the Mac's ACK wait), the PAN coordinator's Mac answering with descriptors
// in its beacons and MLME-GTS.indication, MCPS-DATA with TxOptions GTS in
// both directions (transmit GTS acknowledged; receive GTS with the device's
// receiver off outside it), deallocation by request and by expiry, the
// refusals (7 GTSs, aMinCAPLength, the primitive's own checks), and
// Wireshark's dissector reading the command and the beacon's GTS fields.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <tuple>
#include <vector>

#include "../mac/mac_sim_util.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "tshark_fields.hpp"

namespace bsn::mac::test {
namespace {

constexpr TimeUs kFirstBeacon = 10000;

GtsCharacteristics Allocate(uint8_t aLength, bool aReceive = false) {
  GtsCharacteristics gts;
  gts.length = aLength;
  gts.receiveOnly = aReceive;
  gts.allocation = true;
  return gts;
}

GtsCharacteristics Deallocate(uint8_t aLength, bool aReceive = false) {
  GtsCharacteristics gts = Allocate(aLength, aReceive);
  gts.allocation = false;
  return gts;
}

// A beacon-enabled star whose coordinator Mac runs GTSs; device i has short
// address 0x0001 + i and tracks the beacon.
struct GtsPan {
  GtsPan(size_t aDevices, uint8_t aBo, uint8_t aSo, uint64_t aSeed = 5)
      : star(aDevices, aSeed), timing(aBo, aSo) {
    MlmeStartParams params = BeaconStart(aBo, aSo, kFirstBeacon);
    params.gtsPermit = true;
    start = star.coordinator->mac.MlmeStartRequest(params);
    for (size_t i = 0; i < aDevices; ++i) star.Join(i);
  }
  Mac& Coordinator() { return star.coordinator->mac; }
  Recorder& CoordinatorUpper() { return star.coordinator->upper; }
  Mac& Device(size_t aIndex) { return star.devices[aIndex]->mac; }
  Recorder& Upper(size_t aIndex) { return star.devices[aIndex]->upper; }
  Status Sync(size_t aIndex) { return Device(aIndex).MlmeSyncRequest(kChannel); }
  TimeUs Interval() const { return timing.BeaconIntervalUs(); }
  // Start of beacon k (they go out on schedule).
  TimeUs Beacon(int64_t aIndex) const { return kFirstBeacon + aIndex * Interval(); }
  int64_t BeaconIndexAt(TimeUs aTime) const { return (aTime - kFirstBeacon) / Interval(); }
  void RunToBeaconOffset(int64_t aIndex, TimeUs aOffset) { star.scheduler.RunUntil(Beacon(aIndex) + aOffset); }
  // Mid-CAP of the superframe after the current one.
  void RunToNextCap() { RunToBeaconOffset(BeaconIndexAt(star.scheduler.Now()) + 1, timing.SlotStartUs(4)); }
  void RunSuperframes(int aCount) { star.scheduler.RunUntil(star.scheduler.Now() + aCount * Interval()); }

  Star star;
  SuperframeTiming timing;
  Status start = Status::kInvalidParameter;
};

// Device aIndex gets aRequest through the Mac; true when confirmed SUCCESS.
bool RequestGts(GtsPan& aPan, size_t aIndex, const GtsCharacteristics& aRequest) {
  const size_t before = aPan.Upper(aIndex).gtsConfirms.size();
  if (aPan.Device(aIndex).MlmeGtsRequest(aRequest) != Status::kSuccess) return false;
  aPan.RunSuperframes(kGtsDescPersistenceTime + 1);
  const auto& confirms = aPan.Upper(aIndex).gtsConfirms;
  return confirms.size() == before + 1 && confirms.back().second == Status::kSuccess &&
         confirms.back().first == aRequest;
}

McpsDataRequest InGts(McpsDataRequest aRequest) {
  aRequest.gts = true;
  return aRequest;
}

// Frames of aType sent by aNode, each as its SHR offset from its beacon.
std::vector<TimeUs> OffsetsOf(const GtsPan& aPan, uint32_t aNode, FrameType aType) {
  std::vector<TimeUs> offsets;
  for (const AirLog::Tx& tx : aPan.star.air.OfType(aType)) {
    if (tx.node == aNode) offsets.push_back((tx.start - kFirstBeacon) % aPan.Interval());
  }
  return offsets;
}

TEST(MacGts, AllocationOverTheAirThroughTheMac) {
  GtsPan pan(1, 3, 3);  // slot 7.68 ms, superframe 122.88 ms
  ASSERT_EQ(pan.start, Status::kSuccess);
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(2)), Status::kNoBeacon);  // not synchronised yet
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(pan.Device(0).IsBeaconSynchronised());
  ASSERT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(2)), Status::kSuccess);
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(1, true)), Status::kInvalidParameter);  // one at a time
  pan.RunSuperframes(kGtsDescPersistenceTime + 1);

  // Confirm on the device, indication on the coordinator, the same GTS on both.
  ASSERT_EQ(pan.Upper(0).gtsConfirms.size(), 1u);
  EXPECT_EQ(pan.Upper(0).gtsConfirms[0].second, Status::kSuccess);
  ASSERT_EQ(pan.CoordinatorUpper().gtsIndications.size(), 1u);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications[0].first, 0x0001);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications[0].second, Allocate(2));
  const GtsDescriptor& mine = pan.Device(0).DeviceGts().TransmitGts();
  EXPECT_EQ(mine.startSlot, 14);  // the CFP grows from the superframe's end
  EXPECT_EQ(mine.length, 2);
  const Gts* allocated = pan.Coordinator().GtsAllocations().Find(0x0001, false);
  ASSERT_NE(allocated, nullptr);
  EXPECT_EQ(allocated->startSlot, 14);
  EXPECT_EQ(pan.Device(0).TrackedSync().finalCapSlot, 13);

  // The command: one frame, in the CAP, acknowledged by the coordinator's Mac.
  const uint32_t device = pan.star.NodeId(1);
  const std::vector<TimeUs> commands = OffsetsOf(pan, device, FrameType::kCommand);
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_LT(commands[0], pan.timing.SlotStartUs(14));
  EXPECT_EQ(OffsetsOf(pan, pan.star.NodeId(0), FrameType::kAck).size(), 1u);
  EXPECT_EQ(pan.Device(0).Counters().txRetries, 0u);

  // The descriptor rode in aGTSDescPersistenceTime beacons with final CAP slot 13.
  int withDescriptor = 0;
  for (const AirLog::Tx& tx : pan.star.air.OfType(FrameType::kBeacon)) {
    Frame frame;
    ASSERT_EQ(ParseFrame(ByteView(tx.psdu.data(), tx.psdu.size()), frame), Error::kNone);
    EXPECT_TRUE(frame.beacon.gtsPermit);
    if (frame.beacon.gtsCount == 0) continue;
    ++withDescriptor;
    EXPECT_EQ(frame.beacon.superframe.finalCapSlot, 13);
    EXPECT_EQ(frame.beacon.gts[0].shortAddress, 0x0001);
    EXPECT_EQ(frame.beacon.gts[0].startSlot, 14);
    EXPECT_EQ(frame.beacon.gts[0].length, 2);
    EXPECT_FALSE(frame.beacon.gts[0].receiveOnly);
  }
  EXPECT_EQ(withDescriptor, kGtsDescPersistenceTime);
}

TEST(MacGts, DataInTheTransmitGtsIsAcknowledged) {
  GtsPan pan(1, 3, 3);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  const uint8_t msdu[] = {0x11, 0x22, 0x33, 0x44, 0x55};
  const ByteView payload(msdu, sizeof(msdu));
  EXPECT_EQ(pan.Device(0).McpsDataRequest(InGts(DataTo(0x0000, payload, 1))), Status::kInvalidGts);  // none yet
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(2)));
  pan.RunToNextCap();
  const size_t framesBefore = pan.star.air.frames.size();
  for (uint8_t handle = 10; handle < 13; ++handle) {
    ASSERT_EQ(pan.Device(0).McpsDataRequest(InGts(DataTo(0x0000, payload, handle))), Status::kSuccess);
  }
  pan.RunSuperframes(2);

  ASSERT_EQ(pan.Upper(0).dataConfirms.size(), 3u);
  for (uint8_t i = 0; i < 3; ++i) {
    EXPECT_EQ(pan.Upper(0).dataConfirms[i].msduHandle, 10 + i);
    EXPECT_EQ(pan.Upper(0).dataConfirms[i].status, Status::kSuccess);
    EXPECT_EQ(pan.Upper(0).dataConfirms[i].retries, 0);
  }
  ASSERT_EQ(pan.CoordinatorUpper().received.size(), 3u);
  for (const auto& received : pan.CoordinatorUpper().received) {
    EXPECT_EQ(received.msdu, std::vector<uint8_t>(msdu, msdu + sizeof(msdu)));
  }
  // Every data frame and its ACK inside the GTS (slots 14-15), none in the CAP.
  const TimeUs gtsStart = pan.timing.SlotStartUs(14);
  const TimeUs gtsEnd = pan.timing.SuperframeDurationUs();
  int data = 0, acks = 0;
  for (size_t i = framesBefore; i < pan.star.air.frames.size(); ++i) {
    const AirLog::Tx& tx = pan.star.air.frames[i];
    const uint8_t type = tx.psdu[0] & 7;
    if (type == static_cast<uint8_t>(FrameType::kBeacon)) continue;
    const TimeUs offset = (tx.start - kFirstBeacon) % pan.Interval();
    EXPECT_GE(offset, gtsStart) << "frame type " << int{type} << " before the GTS";
    EXPECT_LE(offset + (tx.end - tx.start), gtsEnd);
    data += type == static_cast<uint8_t>(FrameType::kData);
    acks += type == static_cast<uint8_t>(FrameType::kAck);
  }
  EXPECT_EQ(data, 3);
  EXPECT_EQ(acks, 3);
  EXPECT_EQ(pan.Device(0).DeviceGts().Counters().sentInGts, 3u);
}

TEST(MacGts, ReceiveGtsDeliversWithTheReceiverOffOtherwise) {
  GtsPan pan(2, 3, 3);
  ASSERT_EQ(pan.Device(0).MlmeSet(PibAttribute::kRxOnWhenIdle, 0), Status::kSuccess);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(1, true)));
  EXPECT_EQ(pan.Device(0).DeviceGts().ReceiveGts().startSlot, 15);
  EXPECT_FALSE(pan.Device(0).DeviceGts().HasTransmitGts());

  pan.RunToNextCap();
  const uint8_t msdu[] = {0xd0, 0x0d};
  const ByteView payload(msdu, sizeof(msdu));
  EXPECT_EQ(pan.Coordinator().McpsDataRequest(InGts(DataTo(0x0002, payload, 4))), Status::kInvalidGts);
  ASSERT_EQ(pan.Coordinator().McpsDataRequest(InGts(DataTo(0x0001, payload, 5))), Status::kSuccess);
  const int64_t sent = pan.BeaconIndexAt(pan.star.scheduler.Now()) + 1;  // goes in the next superframe's GTS
  pan.RunSuperframes(2);

  ASSERT_EQ(pan.Upper(0).received.size(), 1u);
  EXPECT_EQ(pan.Upper(0).received[0].msdu, std::vector<uint8_t>(msdu, msdu + sizeof(msdu)));
  const TimeUs rxAt = pan.Upper(0).received[0].indication.timestamp;
  EXPECT_EQ(pan.BeaconIndexAt(rxAt), sent);
  const TimeUs offset = rxAt - pan.Beacon(sent);
  EXPECT_GT(offset, pan.timing.SlotStartUs(15));
  EXPECT_LT(offset, pan.timing.SuperframeDurationUs());
  ASSERT_EQ(pan.CoordinatorUpper().dataConfirms.size(), 1u);
  EXPECT_EQ(pan.CoordinatorUpper().dataConfirms[0].msduHandle, 5);
  EXPECT_EQ(pan.CoordinatorUpper().dataConfirms[0].status, Status::kSuccess);  // the device acknowledged it

  // The receiver: off in the CAP (nothing to do), on inside the receive GTS.
  const int64_t later = pan.BeaconIndexAt(pan.star.scheduler.Now()) + 1;
  pan.RunToBeaconOffset(later, pan.timing.SlotStartUs(8));
  EXPECT_FALSE(pan.star.devices[0]->radio.IsReceiving());
  pan.RunToBeaconOffset(later, pan.timing.SlotStartUs(15) + pan.timing.SlotDurationUs() / 2);
  EXPECT_TRUE(pan.star.devices[0]->radio.IsReceiving());
  pan.RunToBeaconOffset(later, pan.timing.SuperframeDurationUs() + 1000);
  EXPECT_FALSE(pan.star.devices[0]->radio.IsReceiving());
}

TEST(MacGts, DeallocationByRequestGivesTheSlotsBack) {
  GtsPan pan(1, 3, 3);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(2)));
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Deallocate(1, true)), Status::kInvalidParameter);  // has none
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Deallocate(2)));

  EXPECT_FALSE(pan.Device(0).DeviceGts().HasTransmitGts());
  EXPECT_EQ(pan.Coordinator().GtsAllocations().Count(), 0);
  ASSERT_EQ(pan.CoordinatorUpper().gtsIndications.size(), 2u);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications[1].first, 0x0001);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications[1].second, Deallocate(2));
  EXPECT_EQ(pan.Device(0).TrackedSync().finalCapSlot, 15);  // the CAP is whole again
  const uint8_t msdu[] = {1};
  EXPECT_EQ(pan.Device(0).McpsDataRequest(InGts(DataTo(0x0000, ByteView(msdu, 1), 1))), Status::kInvalidGts);
  EXPECT_EQ(pan.star.air.OfType(FrameType::kCommand).size(), 2u);
}

// A device that loses the beacon loses its GTSs: frames waiting for the
// transmit GTS end as CAP frames do after SYNC-LOSS.
TEST(MacGts, SyncLossDropsTheGtsAndItsFrames) {
  GtsPan pan(1, 3, 3);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(1)));
  // At the end of a superframe (its GTS has passed): no more beacons.
  pan.RunToBeaconOffset(pan.BeaconIndexAt(pan.star.scheduler.Now()) + 1, pan.timing.SuperframeDurationUs() - 500);
  pan.Coordinator().MlmeResetRequest(true);
  const uint8_t msdu[] = {9};
  for (uint8_t handle = 1; handle <= 2; ++handle) {
    ASSERT_EQ(pan.Device(0).McpsDataRequest(InGts(DataTo(0x0000, ByteView(msdu, 1), handle))), Status::kSuccess);
  }
  pan.RunSuperframes(6);
  EXPECT_EQ(pan.Upper(0).syncLosses, std::vector<Status>{Status::kBeaconLoss});
  ASSERT_EQ(pan.Upper(0).dataConfirms.size(), 2u);
  for (const McpsDataConfirm& confirm : pan.Upper(0).dataConfirms) {
    EXPECT_EQ(confirm.status, Status::kChannelAccessFailure);
  }
  EXPECT_FALSE(pan.Device(0).DeviceGts().HasTransmitGts());
  EXPECT_TRUE(pan.star.air.OfType(FrameType::kData).empty());
}

// A frame queued for a receive GTS the device gives back before it came.
TEST(MacGts, FrameForAReceiveGtsGivenBackEndsInvalidGts) {
  GtsPan pan(1, 3, 3);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(1, true)));
  pan.RunToNextCap();
  const uint8_t msdu[] = {3};
  ASSERT_EQ(pan.Coordinator().McpsDataRequest(InGts(DataTo(0x0001, ByteView(msdu, 1), 8))), Status::kSuccess);
  ASSERT_EQ(pan.Device(0).MlmeGtsRequest(Deallocate(1, true)), Status::kSuccess);  // in this CAP
  pan.RunSuperframes(2);
  ASSERT_EQ(pan.Upper(0).gtsConfirms.size(), 2u);
  EXPECT_EQ(pan.Upper(0).gtsConfirms[1].second, Status::kSuccess);
  ASSERT_EQ(pan.CoordinatorUpper().dataConfirms.size(), 1u);
  EXPECT_EQ(pan.CoordinatorUpper().dataConfirms[0].status, Status::kInvalidGts);
  EXPECT_TRUE(pan.Upper(0).received.empty());
  EXPECT_TRUE(pan.star.air.OfType(FrameType::kData).empty());
}

// 7.5.7.6: a GTS unused for 2·n superframes (n = 2^(8-BO) = 32 at BO 3)
// is taken back; one used now and then is kept.
TEST(MacGts, UnusedGtsExpiresAndAUsedOneStays) {
  GtsPan pan(2, 3, 3);
  for (size_t i = 0; i < 2; ++i) ASSERT_EQ(pan.Sync(i), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(1)));
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 1, Allocate(1)));
  const uint8_t msdu[] = {7};
  for (int round = 0; round < 8; ++round) {
    pan.RunToNextCap();
    ASSERT_EQ(pan.Device(1).McpsDataRequest(InGts(DataTo(0x0000, ByteView(msdu, 1), 0))), Status::kSuccess);
    pan.RunSuperframes(9);
  }
  // Device 0 never sent: expired, told on both sides; device 1's GTS moved
  // to the last slot.
  ASSERT_EQ(pan.Upper(0).gtsIndications.size(), 1u);
  EXPECT_FALSE(pan.Upper(0).gtsIndications[0].second.allocation);
  EXPECT_FALSE(pan.Device(0).DeviceGts().HasTransmitGts());
  ASSERT_EQ(pan.CoordinatorUpper().gtsIndications.size(), 3u);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications[2].first, 0x0001);
  EXPECT_FALSE(pan.CoordinatorUpper().gtsIndications[2].second.allocation);
  EXPECT_TRUE(pan.Upper(1).gtsIndications.empty());
  ASSERT_TRUE(pan.Device(1).DeviceGts().HasTransmitGts());
  EXPECT_EQ(pan.Device(1).DeviceGts().TransmitGts().startSlot, 15);
  EXPECT_EQ(pan.Coordinator().GtsAllocations().Count(), 1);
  EXPECT_EQ(pan.CoordinatorUpper().received.size(), 8u);
}

TEST(MacGts, SeventhIsTheLastGts) {
  GtsPan pan(8, 3, 3);
  for (size_t i = 0; i < 8; ++i) ASSERT_EQ(pan.Sync(i), Status::kSuccess);
  // One request per superframe, so no descriptor is pushed out of a beacon.
  for (size_t i = 0; i < 8; ++i) {
    pan.RunToNextCap();
    ASSERT_EQ(pan.Device(i).MlmeGtsRequest(Allocate(1)), Status::kSuccess);
  }
  pan.RunSuperframes(kGtsDescPersistenceTime + 1);
  for (size_t i = 0; i < 8; ++i) {
    ASSERT_EQ(pan.Upper(i).gtsConfirms.size(), 1u) << "device " << i;
    EXPECT_EQ(pan.Upper(i).gtsConfirms[0].second, i < 7 ? Status::kSuccess : Status::kDenied) << "device " << i;
  }
  EXPECT_EQ(pan.Coordinator().GtsAllocations().Count(), kMaxGts);
  EXPECT_EQ(pan.CoordinatorUpper().gtsIndications.size(), 7u);  // a denial is not indicated
  EXPECT_EQ(pan.Device(7).TrackedSync().finalCapSlot, 8);
}

TEST(MacGts, CapKeepsAMinCapLength) {
  GtsPan pan(1, 1, 1);  // slot 1.92 ms: aMinCAPLength (7.04 ms) needs 4 CAP slots
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  ASSERT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(13)), Status::kSuccess);
  pan.RunSuperframes(kGtsDescPersistenceTime + 1);
  ASSERT_EQ(pan.Upper(0).gtsConfirms.size(), 1u);
  EXPECT_EQ(pan.Upper(0).gtsConfirms[0].second, Status::kDenied);
  EXPECT_FALSE(pan.Device(0).DeviceGts().HasTransmitGts());
  pan.RunToNextCap();
  ASSERT_TRUE(RequestGts(pan, 0, Allocate(12)));
  EXPECT_EQ(pan.Device(0).TrackedSync().finalCapSlot, 3);
}

TEST(MacGts, PrimitiveAndStartRefusals) {
  GtsPan pan(2, 3, 3);
  ASSERT_EQ(pan.Device(1).MlmeSet(PibAttribute::kShortAddress, 0xfffe), Status::kSuccess);
  ASSERT_EQ(pan.Sync(1), Status::kSuccess);
  ASSERT_EQ(pan.Sync(0), Status::kSuccess);
  pan.RunToNextCap();
  EXPECT_EQ(pan.Device(1).MlmeGtsRequest(Allocate(1)), Status::kNoShortAddress);
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(0)), Status::kInvalidParameter);
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Allocate(16)), Status::kInvalidParameter);
  EXPECT_EQ(pan.Device(0).MlmeGtsRequest(Deallocate(1)), Status::kInvalidParameter);
  EXPECT_TRUE(pan.star.air.OfType(FrameType::kCommand).empty());

  // The Mac's GTSs and a beacon content hook both lay out the CFP.
  struct NoContent : BeaconContent {
    void UpdateBeacon(BeaconFields&) override {}
  } hook;
  EXPECT_EQ(pan.Coordinator().SetBeaconContent(&hook), Status::kInvalidParameter);
  Star other(0);
  ASSERT_EQ(other.coordinator->mac.SetBeaconContent(&hook), Status::kSuccess);
  MlmeStartParams params = BeaconStart(3, 3, 0);
  params.gtsPermit = true;
  EXPECT_EQ(other.coordinator->mac.MlmeStartRequest(params), Status::kInvalidParameter);
  params.gtsPermit = false;
  EXPECT_EQ(other.coordinator->mac.MlmeStartRequest(params), Status::kSuccess);
}

// Allocation in both directions and data each way; the air as (node, SHR
// time, octets).
using Air = std::vector<std::tuple<uint32_t, TimeUs, std::vector<uint8_t>>>;
Air GtsRunAir(uint64_t aSeed) {
  GtsPan pan(2, 3, 3, aSeed);
  for (size_t i = 0; i < 2; ++i) EXPECT_EQ(pan.Sync(i), Status::kSuccess);
  pan.RunToNextCap();
  EXPECT_TRUE(RequestGts(pan, 0, Allocate(2)));
  EXPECT_TRUE(RequestGts(pan, 1, Allocate(1, true)));
  const uint8_t msdu[] = {1, 2, 3};
  for (uint8_t k = 0; k < 3; ++k) {
    EXPECT_EQ(pan.Device(0).McpsDataRequest(InGts(DataTo(0x0000, ByteView(msdu, 3), k))), Status::kSuccess);
    EXPECT_EQ(pan.Coordinator().McpsDataRequest(InGts(DataTo(0x0002, ByteView(msdu, 3), k))), Status::kSuccess);
    pan.RunSuperframes(1);
  }
  pan.RunSuperframes(2);
  EXPECT_EQ(pan.CoordinatorUpper().received.size(), 3u);
  EXPECT_EQ(pan.Upper(1).received.size(), 3u);
  Air air;
  for (const AirLog::Tx& tx : pan.star.air.frames) air.emplace_back(tx.node, tx.start, tx.psdu);
  return air;
}

TEST(MacGts, SameSeedSameAir) {
  const auto first = GtsRunAir(9);
  EXPECT_EQ(first, GtsRunAir(9));
  EXPECT_NE(first, GtsRunAir(10));  // the seed matters (CSMA-CA backoffs, DSN)
}


TEST(MacGts, TsharkReadsTheRequestCommandsAndTheBeaconGtsFields) {
  if (std::system("tshark -v > /dev/null 2>&1") != 0) GTEST_SKIP() << "tshark not installed (tools/setup.sh)";
  const std::string path = testing::TempDir() + "/bsn_mac_gts.pcap";
  {
    GtsPan pan(2, 3, 3);
    phy::PcapSniffer sniffer(pan.star.medium, path);
    ASSERT_TRUE(sniffer.Ok());
    for (size_t i = 0; i < 2; ++i) ASSERT_EQ(pan.Sync(i), Status::kSuccess);
    pan.RunToNextCap();
    ASSERT_TRUE(RequestGts(pan, 0, Allocate(3)));
    pan.RunToNextCap();
    ASSERT_TRUE(RequestGts(pan, 1, Allocate(1, true)));
    sniffer.Flush();
  }
  const std::string fields =
      " -e wpan.frame_type -e wpan.cap -e wpan.gts.permit -e wpan.gts.count -e wpan.gts.address"
      " -e wpan.gts.direction -e wpan.gtsreq.length -e wpan.gtsreq.direction -e wpan.gtsreq.type -e _ws.malformed";
  const auto rows = Rows(
      RunCapture("tshark -r '" + path + "' -T fields -E occurrence=a -E aggregator=, " + fields + " 2>/dev/null"), 10);
  int commands = 0, txDescriptors = 0, rxDescriptors = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 10u) << "unexpected tshark output";
    EXPECT_TRUE(row[9].empty()) << "malformed packet";
    if (row[0] == "0x0003" || row[0] == "3") {
      ++commands;
      EXPECT_EQ(std::stoi(row[6], nullptr, 0), commands == 1 ? 3 : 1);
      EXPECT_EQ(IsSet(row[7]), commands == 2) << "direction (receive only): " << row[7];
      EXPECT_TRUE(IsSet(row[8])) << "allocation: " << row[8];
    } else if ((row[0] == "0x0000" || row[0] == "0") && !row[3].empty() && std::stoi(row[3], nullptr, 0) > 0) {
      EXPECT_TRUE(IsSet(row[2])) << "GTS permit: " << row[2];
      const int cap = std::stoi(row[1], nullptr, 0);
      // One descriptor per beacon here: the requests came four superframes apart.
      ASSERT_EQ(std::stoi(row[3], nullptr, 0), 1) << row[4];
      if (std::stoi(row[4], nullptr, 0) == 0x0001) {
        ++txDescriptors;
        EXPECT_EQ(cap, 12);  // 3 slots from the end
        EXPECT_FALSE(IsSet(row[5])) << "direction: " << row[5];
      } else {
        EXPECT_EQ(std::stoi(row[4], nullptr, 0), 0x0002);
        ++rxDescriptors;
        EXPECT_EQ(cap, 11);
        EXPECT_TRUE(IsSet(row[5])) << "direction: " << row[5];
      }
    }
  }
  EXPECT_EQ(commands, 2);
  EXPECT_EQ(txDescriptors, kGtsDescPersistenceTime);
  EXPECT_EQ(rxDescriptors, kGtsDescPersistenceTime);
}

}  // namespace
}  // namespace bsn::mac::test
