// GTS (802.15.4-2006 7.5.7): the coordinator's allocation rules, and GTS
// allocation over the air with devices then transmitting only in their slots.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "beacon_harness.hpp"

namespace bsn::mac::test {
namespace {

GtsCharacteristics Allocate(uint8_t aLength) {
  GtsCharacteristics gts;
  gts.length = aLength;
  gts.allocation = true;
  return gts;
}

GtsCharacteristics Deallocate() {
  GtsCharacteristics gts;
  gts.allocation = false;
  return gts;
}

TEST(GtsManager, CfpGrowsFromTheEndAndKeepsTheMinimumCap) {
  GtsManager gts(SuperframeTiming(3, 0));  // SO 0: slot 960 µs, aMinCAPLength needs 8 slots
  EXPECT_EQ(gts.FinalCapSlot(), 15);
  EXPECT_EQ(gts.HandleRequest(0x0001, Allocate(3)).startSlot, 13);
  EXPECT_EQ(gts.HandleRequest(0x0002, Allocate(2)).startSlot, 11);
  EXPECT_EQ(gts.FinalCapSlot(), 10);
  // A second transmit GTS for 0x0001 is refused.
  EXPECT_EQ(gts.HandleRequest(0x0001, Allocate(1)).status, Status::kDenied);
  // 4 more slots would leave 7 (6.72 ms < 7.04 ms): denied; 3 fit.
  EXPECT_EQ(gts.HandleRequest(0x0003, Allocate(4)).status, Status::kDenied);
  EXPECT_EQ(gts.HandleRequest(0x0003, Allocate(3)).startSlot, 8);
  EXPECT_EQ(gts.FinalCapSlot(), 7);
  // Deallocation compacts the CFP towards the end; the CAP grows back.
  EXPECT_EQ(gts.HandleRequest(0x0001, Deallocate()).status, Status::kSuccess);
  EXPECT_EQ(gts.Find(0x0002, false)->startSlot, 14);
  EXPECT_EQ(gts.Find(0x0003, false)->startSlot, 11);
  EXPECT_EQ(gts.FinalCapSlot(), 10);
  EXPECT_EQ(gts.HandleRequest(0x0009, Deallocate()).status, Status::kInvalidParameter);
}

TEST(GtsManager, AtMostSevenGtsAndNoneWithoutPermit) {
  GtsManager gts(SuperframeTiming(6, 6));
  for (ShortAddress a = 1; a <= 7; ++a) EXPECT_EQ(gts.HandleRequest(a, Allocate(1)).status, Status::kSuccess);
  EXPECT_EQ(gts.HandleRequest(8, Allocate(1)).status, Status::kDenied);
  GtsManager closed(SuperframeTiming(6, 6));
  closed.SetPermit(false);
  EXPECT_EQ(closed.HandleRequest(1, Allocate(1)).status, Status::kDenied);
}

TEST(GtsManager, DescriptorsPersistForFourBeaconsAndIdleGtsExpire) {
  GtsManager gts(SuperframeTiming(7, 7));  // expiry after 2 * 2^(8-7) = 4 idle superframes
  (void)gts.HandleRequest(0x0001, Allocate(2));
  (void)gts.HandleRequest(0x0002, Allocate(16));  // denial is announced too
  for (int beacon = 0; beacon < 4; ++beacon) {
    BeaconFields fields;
    gts.NoteUsed(0x0001, false);
    gts.UpdateBeacon(fields);
    ASSERT_EQ(fields.gtsCount, 2) << beacon;
    EXPECT_EQ(fields.gts[0], (GtsDescriptor{0x0001, 14, 2, false}));
    EXPECT_EQ(fields.gts[1].startSlot, 0);  // denied
    EXPECT_EQ(fields.superframe.finalCapSlot, 13);
    EXPECT_TRUE(fields.gtsPermit);
  }
  BeaconFields fields;
  gts.UpdateBeacon(fields);
  EXPECT_EQ(fields.gtsCount, 0);
  for (int beacon = 0; beacon < 3; ++beacon) gts.UpdateBeacon(fields);
  EXPECT_EQ(gts.Count(), 0);  // 5 superframes unused > 4
  EXPECT_EQ(fields.gtsCount, 1);
  EXPECT_EQ(fields.gts[0], (GtsDescriptor{0x0001, 0, 2, false}));
  EXPECT_EQ(fields.superframe.finalCapSlot, 15);
}

// Beacons of BO = SO = 3 (BI = SD = 122.88 ms, slot 7.68 ms) with the GTS
// manager as their content, the first at 10 ms.
BeaconStartParams StartGtsBeacons(BeaconStar& aStar, GtsManager& aManager) {
  aStar.coordinator->gts = &aManager;
  aStar.coordinator->beacons.SetBeaconContent(&aManager);
  BeaconStartParams params;
  params.panId = kPan;
  params.beaconOrder = 3;
  params.superframeOrder = 3;
  params.firstBeaconTime = 10000;
  EXPECT_EQ(aStar.coordinator->beacons.Start(params), Error::kNone);
  return params;
}

TEST(GtsAir, AllocationOverTheAirAndTransmissionOnlyInTheSlots) {
  BeaconStar star(3, 21);
  GtsManager manager(SuperframeTiming(3, 3));  // BI = SD = 122.88 ms, slot 7.68 ms
  const BeaconStartParams params = StartGtsBeacons(star, manager);
  for (size_t i = 0; i < star.devices.size(); ++i) {
    star.devices[i]->shortAddress = static_cast<ShortAddress>(0x0001 + i);
    star.devices[i]->tracker.Start(kPan, 0x0000);
  }
  star.scheduler.RunUntil(20000);
  DeviceNode& a = *star.devices[0];
  DeviceNode& b = *star.devices[1];
  DeviceNode& c = *star.devices[2];
  ASSERT_EQ(a.gts.Request(Allocate(2), kPan, a.shortAddress, 1, a.csma, a.tracker.Sync()), Error::kNone);
  ASSERT_EQ(b.gts.Request(Allocate(1), kPan, b.shortAddress, 1, b.csma, b.tracker.Sync()), Error::kNone);
  ASSERT_EQ(c.gts.Request(Allocate(15), kPan, c.shortAddress, 1, c.csma, c.tracker.Sync()), Error::kNone);
  star.scheduler.RunUntil(10000 + 2 * 122880 + 5000);
  ASSERT_EQ(a.gtsConfirms, std::vector<Status>{Status::kSuccess});
  ASSERT_EQ(b.gtsConfirms, std::vector<Status>{Status::kSuccess});
  ASSERT_EQ(c.gtsConfirms, std::vector<Status>{Status::kDenied});
  EXPECT_EQ(a.gts.TransmitGts().length, 2);
  // Arrival order decides who sits last: A at 14-15 and B at 13, or B at 15
  // and A at 13-14; either way the CFP is slots 13-15 without overlap.
  const uint8_t aStart = a.gts.TransmitGts().startSlot;
  const uint8_t bStart = b.gts.TransmitGts().startSlot;
  EXPECT_TRUE((aStart == 14 && bStart == 13) || (aStart == 13 && bStart == 15)) << int(aStart) << " " << int(bStart);
  EXPECT_EQ(a.tracker.Sync().finalCapSlot, 12);  // the CAP shrank in the beacon

  // Keep both queues full: 80-octet payloads make 91-octet PSDUs of
  // 3.104 ms on air + LIFS 0.64 ms = 3.744 ms, so A's two slots (15.36 ms)
  // carry 4 a superframe and B's one (7.68 ms) carries 2; the rest waits.
  const size_t before = star.air.frames.size();
  for (int round = 0; round < 8; ++round) {
    while (a.gts.Queued() < GtsDevice::kQueueCapacity) ASSERT_EQ(a.SendData(0, 80, true), Error::kNone);
    while (b.gts.Queued() < GtsDevice::kQueueCapacity) ASSERT_EQ(b.SendData(0, 80, true), Error::kNone);
    star.scheduler.RunFor(122880);
  }
  const SuperframeTiming timing(3, 3);
  size_t inA = 0, inB = 0;
  for (size_t i = before; i < star.air.frames.size(); ++i) {
    const auto& tx = star.air.frames[i];
    if ((tx.psdu[0] & 7) != static_cast<uint8_t>(FrameType::kData)) continue;
    const bool fromA = tx.node == a.radio.NodeId();
    const GtsDescriptor& slot = fromA ? a.gts.TransmitGts() : b.gts.TransmitGts();
    const TimeUs offset = (tx.start - params.firstBeaconTime) % timing.BeaconIntervalUs();
    const TimeUs gtsStart = timing.SlotStartUs(slot.startSlot);
    const TimeUs gtsEnd = gtsStart + timing.SlotDurationUs() * slot.length;
    EXPECT_GE(offset, gtsStart) << "frame before its GTS";
    EXPECT_LE(offset + (tx.end - tx.start) + kMinLifsSymbols * kSymbolUs, gtsEnd) << "frame past its GTS";
    (fromA ? inA : inB)++;
  }
  std::printf("GTS frames: A %zu, B %zu over 8 superframes\n", inA, inB);
  EXPECT_EQ(inA, 8u * 4);
  EXPECT_EQ(inB, 8u * 2);
  EXPECT_EQ(star.coordinator->dataFrames + 0u, inA + inB);  // contention-free: nothing lost
  EXPECT_GT(a.gts.Counters().deferredToNextGts + b.gts.Counters().deferredToNextGts, 0u);

  // The first frame of each GTS starts exactly on its slot boundary.
  bool sawExactStart = false;
  for (size_t i = before; i < star.air.frames.size(); ++i) {
    const auto& tx = star.air.frames[i];
    if (tx.node != a.radio.NodeId()) continue;
    const TimeUs offset = (tx.start - params.firstBeaconTime) % timing.BeaconIntervalUs();
    if (offset == timing.SlotStartUs(a.gts.TransmitGts().startSlot)) sawExactStart = true;
  }
  EXPECT_TRUE(sawExactStart);

  // Deallocation by A: B's GTS moves to the last slot, announced in the beacon.
  ASSERT_EQ(a.gts.Request(Deallocate(), kPan, a.shortAddress, 2, a.csma, a.tracker.Sync()), Error::kNone);
  star.scheduler.RunFor(2 * 122880);
  EXPECT_FALSE(a.gts.HasTransmitGts());
  EXPECT_EQ(b.gts.TransmitGts().startSlot, 15);
  EXPECT_EQ(b.tracker.Sync().finalCapSlot, 14);
}

// A GTS frame that asks for an ACK: when none comes within
// macAckWaitDuration it is sent again inside the same GTS while the
// transaction (frame, ACK aTurnaroundTime later, IFS) still fits, and
// given up after macMaxFrameRetries (3) retries.
TEST(GtsAir, UnacknowledgedFrameIsResentInsideTheGts) {
  BeaconStar star(1, 23);
  GtsManager manager(SuperframeTiming(3, 3));  // slot 7.68 ms
  star.coordinator->sendAcks = true;
  std::map<uint8_t, int> heard;  // attempts per sequence at the coordinator
  star.coordinator->deafTo = [&](uint8_t aSequence) {
    const int attempt = ++heard[aSequence];
    return (aSequence == 7 && attempt <= 2) || aSequence == 9;  // 7 lost twice, 9 every time
  };
  const BeaconStartParams params = StartGtsBeacons(star, manager);
  DeviceNode& device = *star.devices[0];
  device.shortAddress = 0x0001;
  device.tracker.Start(kPan, 0x0000);
  star.scheduler.RunUntil(20000);
  ASSERT_EQ(device.gts.Request(Allocate(2), kPan, device.shortAddress, 1, device.csma, device.tracker.Sync()),
            Error::kNone);
  star.scheduler.RunUntil(10000 + 2 * 122880 + 5000);
  ASSERT_EQ(device.gtsConfirms, std::vector<Status>{Status::kSuccess});
  const size_t before = star.air.frames.size();
  for (uint8_t sequence = 5; sequence <= 9; ++sequence) {
    ASSERT_EQ(device.SendData(sequence, 30, true, true), Error::kNone) << int(sequence);
    if (device.gts.Queued() == GtsDevice::kQueueCapacity) star.scheduler.RunFor(122880);
  }
  star.scheduler.RunFor(3 * 122880);
  EXPECT_EQ(device.gts.Queued(), 0u);
  EXPECT_EQ(heard[5], 1);
  EXPECT_EQ(heard[6], 1);
  EXPECT_EQ(heard[7], 3);  // twice unheard, then acknowledged
  EXPECT_EQ(heard[8], 1);
  EXPECT_EQ(heard[9], 4);  // the first try and 3 retries, then given up
  EXPECT_EQ(device.gts.Counters().retries, 2u + 3u);
  EXPECT_EQ(device.gts.Counters().noAck, 1u);
  EXPECT_EQ(device.gts.Counters().sentInGts, 4u);
  // Every transaction inside the GTS, every retry a full ACK wait after
  // the try before it, every ACK aTurnaroundTime after its frame.
  const SuperframeTiming timing(3, 3);
  const GtsDescriptor& slot = device.gts.TransmitGts();
  const TimeUs gtsStart = timing.SlotStartUs(slot.startSlot);
  const TimeUs gtsEnd = gtsStart + timing.SlotDurationUs() * slot.length;
  TimeUs lastEnd = 0;
  uint8_t lastSequence = 0;
  int acks = 0;
  for (size_t i = before; i < star.air.frames.size(); ++i) {
    const auto& tx = star.air.frames[i];
    const uint8_t type = tx.psdu[0] & 7;
    if (type == static_cast<uint8_t>(FrameType::kAck)) {
      ++acks;
      EXPECT_EQ(tx.start, lastEnd + phy::kTurnaroundUs);
      continue;
    }
    if (type != static_cast<uint8_t>(FrameType::kData)) continue;
    const TimeUs offset = (tx.start - params.firstBeaconTime) % timing.BeaconIntervalUs();
    EXPECT_GE(offset, gtsStart);
    EXPECT_LE(offset + (tx.end - tx.start) + phy::kTurnaroundUs + phy::FrameAirtimeUs(kAckPsduLength) +
                  kMinLifsSymbols * kSymbolUs,
              gtsEnd);
    if (tx.psdu[2] == lastSequence) {
      EXPECT_GE(tx.start, lastEnd + kAckWaitUs);  // a retry
    }
    lastEnd = tx.end;
    lastSequence = tx.psdu[2];
  }
  EXPECT_EQ(acks, 4);
}

}  // namespace
}  // namespace bsn::mac::test
