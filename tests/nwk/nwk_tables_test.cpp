// Neighbour table (link cost, parent choice, replacement), broadcast
// transaction table and APS duplicate table, and the ZigBee beacon payload
// against scapy's ZigBeeBeacon bytes.
#include <gtest/gtest.h>

#include "bsn/nwk/aps_duplicate_table.hpp"
#include "bsn/nwk/broadcast_table.hpp"
#include "bsn/nwk/neighbor_table.hpp"
#include "bsn/nwk/nwk_beacon.hpp"

namespace bsn::nwk {
namespace {

TEST(LinkCost, FollowsOneOverPToTheFourth) {
  EXPECT_EQ(CalculateLinkCost(255), 1);  // p = 1
  EXPECT_EQ(CalculateLinkCost(230), 2);  // p = 0.90 -> 1/p^4 = 1.51
  EXPECT_EQ(CalculateLinkCost(200), 3);  // p = 0.78 -> 2.64
  EXPECT_EQ(CalculateLinkCost(180), 4);  // p = 0.71 -> 4.03
  EXPECT_EQ(CalculateLinkCost(160), 6);  // p = 0.63 -> 6.47
  EXPECT_EQ(CalculateLinkCost(100), 7);  // capped
  EXPECT_EQ(CalculateLinkCost(0), 7);
}

Neighbor Candidate(uint64_t aIeee, uint16_t aShort, uint8_t aDepth, uint8_t aLqi) {
  Neighbor n;
  n.extendedAddress = aIeee;
  n.shortAddress = aShort;
  n.extendedPanId = 0xabcd;
  n.deviceType = aDepth == 0 ? DeviceType::kCoordinator : DeviceType::kRouter;
  n.depth = aDepth;
  n.lqi = aLqi;
  n.permitJoining = true;
  n.routerCapacity = true;
  n.endDeviceCapacity = true;
  return n;
}

TEST(NeighborTable, ChoosesGoodLinkAtLowestDepthThenBestLqi) {
  NeighborTable table;
  Neighbor* e = nullptr;
  ASSERT_EQ(table.Update(Candidate(1, 0x0000, 0, 200), e), Error::kNone);  // cost 3, depth 0
  ASSERT_EQ(table.Update(Candidate(2, 0x0001, 1, 250), e), Error::kNone);  // cost 1, depth 1
  ASSERT_EQ(table.Update(Candidate(3, 0x0016, 1, 255), e), Error::kNone);
  EXPECT_EQ(table.ChooseParent(0xabcd, false, 3)->extendedAddress, 1u);  // lowest depth among cost <= 3
  table.FindByExtended(1)->lqi = 150;                                      // coordinator link degrades: cost 7
  EXPECT_EQ(table.ChooseParent(0xabcd, false, 3)->extendedAddress, 3u);  // depth 1, best LQI
  table.FindByExtended(3)->endDeviceCapacity = false;
  EXPECT_EQ(table.ChooseParent(0xabcd, false, 3)->extendedAddress, 2u);  // capacity matters
  EXPECT_EQ(table.ChooseParent(0xabcd, true, 3)->extendedAddress, 3u);   // but it can take routers
  table.FindByExtended(2)->permitJoining = false;
  table.FindByExtended(3)->potentialParent = false;  // a failed join through it
  EXPECT_EQ(table.ChooseParent(0xabcd, false, 3)->extendedAddress, 1u);  // only the weak link is left
  EXPECT_EQ(table.ChooseParent(0x9999, false, 3), nullptr);              // another network
  EXPECT_EQ(table.ChooseParent(0xabcd, false, 0), nullptr);              // depth limit
}

TEST(NeighborTable, FullTableReplacesStalestButKeepsParentAndChildren) {
  NeighborTable table;
  Neighbor* e = nullptr;
  for (uint64_t i = 0; i < kMaxNeighbors; ++i) {
    Neighbor n = Candidate(100 + i, static_cast<uint16_t>(i), 1, 200);
    n.lastHeard = static_cast<TimeUs>(i + 10);
    n.relationship = i == 0 ? Relationship::kParent : (i == 1 ? Relationship::kChild : Relationship::kNone);
    n.lastHeard = i < 2 ? 0 : n.lastHeard;  // parent and child are the stalest of all
    ASSERT_EQ(table.Update(n, e), Error::kNone);
  }
  ASSERT_EQ(table.Update(Candidate(999, 0x7777, 1, 200), e), Error::kNone);
  EXPECT_EQ(table.Count(), kMaxNeighbors);
  EXPECT_NE(table.FindByExtended(100), nullptr);  // parent kept
  EXPECT_NE(table.FindByExtended(101), nullptr);  // child kept
  EXPECT_EQ(table.FindByExtended(102), nullptr);  // stalest plain neighbour replaced
  EXPECT_NE(table.FindByExtended(999), nullptr);
  EXPECT_EQ(table.Parent()->extendedAddress, 100u);
  table.NoteReceived(0x7777, 42, 1234);
  EXPECT_EQ(table.FindByShort(0x7777)->lqi, 42);
  EXPECT_EQ(table.Remove(0x7777), Error::kNone);
  EXPECT_EQ(table.Remove(0x7777), Error::kNotFound);
}

// What a read-only caller (a router's indirect-transmission policy) sees:
// the entry of that short address, none for an unknown one, none once removed.
TEST(NeighborTable, ConstFindByShortHitsMissesAndForgetsARemovedEntry) {
  NeighborTable table;
  Neighbor* e = nullptr;
  ASSERT_EQ(table.Update(Candidate(1, 0x0000, 0, 200), e), Error::kNone);
  Neighbor child = Candidate(2, 0x0001, 1, 250);
  child.relationship = Relationship::kChild;
  child.rxOnWhenIdle = false;
  ASSERT_EQ(table.Update(child, e), Error::kNone);
  ASSERT_EQ(table.Update(Candidate(3, 0x0016, 1, 255), e), Error::kNone);
  const NeighborTable& reader = table;

  const Neighbor* hit = reader.FindByShort(0x0001);
  ASSERT_NE(hit, nullptr);
  EXPECT_EQ(hit->extendedAddress, 2u);
  EXPECT_EQ(hit->relationship, Relationship::kChild);
  EXPECT_FALSE(hit->rxOnWhenIdle);
  EXPECT_EQ(hit, table.FindByShort(0x0001));  // the same entry the writers change
  EXPECT_EQ(reader.FindByShort(0x0016)->extendedAddress, 3u);
  EXPECT_EQ(reader.FindByShort(0x1234), nullptr);
  EXPECT_EQ(reader.FindByShort(0xffff), nullptr);  // no entry is "unassigned"

  ASSERT_EQ(table.Remove(0x0001), Error::kNone);
  EXPECT_EQ(reader.FindByShort(0x0001), nullptr);
  EXPECT_EQ(reader.FindByShort(0x0016)->extendedAddress, 3u);  // the entry moved into its slot is still found
  EXPECT_EQ(reader.FindByShort(0x0000)->extendedAddress, 1u);
}

TEST(BroadcastTable, EachBroadcastOnceUntilItExpires) {
  BroadcastTable btt;
  EXPECT_EQ(btt.Record(0x0001, 7, 0), Error::kNone);
  EXPECT_EQ(btt.Record(0x0001, 7, Milliseconds(10)), Error::kDrop);  // a neighbour's rebroadcast
  EXPECT_EQ(btt.Record(0x0002, 7, Milliseconds(10)), Error::kNone);  // other source, same seq
  EXPECT_EQ(btt.Record(0x0001, 8, Milliseconds(10)), Error::kNone);
  EXPECT_EQ(btt.LiveCount(Milliseconds(10)), 3u);
  EXPECT_EQ(btt.Record(0x0001, 7, kBroadcastDeliveryTime), Error::kNone);  // expired: new again
}

TEST(BroadcastTable, FullOfLiveRecordsRefuses) {
  BroadcastTable btt;
  for (uint8_t i = 0; i < kBroadcastTableSize; ++i) ASSERT_EQ(btt.Record(0x0001, i, 0), Error::kNone);
  EXPECT_EQ(btt.Record(0x0001, 200, 1), Error::kNoBufs);
  EXPECT_EQ(btt.Record(0x0001, 200, kBroadcastDeliveryTime), Error::kNone);
}

TEST(ApsDuplicateTable, RejectsRetriesWithinLifetimeAndNeverBlocksNewFrames) {
  ApsDuplicateTable table;
  EXPECT_EQ(table.Record(0x143e, 5, 0), Error::kNone);
  EXPECT_EQ(table.Record(0x143e, 5, Milliseconds(500)), Error::kDrop);
  EXPECT_EQ(table.Record(0x143f, 5, Milliseconds(500)), Error::kNone);
  EXPECT_EQ(table.Record(0x143e, 5, kApsDuplicateLifetime + 1), Error::kNone);
  for (uint8_t i = 0; i < 2 * kApsDuplicateTableSize; ++i) {
    EXPECT_EQ(table.Record(0x0100, i, Milliseconds(600)), Error::kNone);
  }
}

TEST(BeaconPayload, MatchesScapyZigBeeBeacon) {
  // scapy ZigBeeBeacon(stack_profile=2, nwkc_protocol_version=2, router_capacity=1,
  // device_depth=2, end_device_capacity=1, extended_pan_id=0x00124b0001020304,
  // tx_offset=0xffffff, update_id=5)
  const uint8_t bytes[] = {0x00, 0x22, 0x94, 0x04, 0x03, 0x02, 0x01, 0x00,
                           0x4b, 0x12, 0x00, 0xff, 0xff, 0xff, 0x05};
  BeaconPayload b;
  ASSERT_EQ(ParseBeaconPayload(ByteView(bytes, sizeof(bytes)), b), Error::kNone);
  EXPECT_EQ(b.stackProfile, kStackProfilePro);
  EXPECT_EQ(b.protocolVersion, 2);
  EXPECT_TRUE(b.routerCapacity);
  EXPECT_EQ(b.deviceDepth, 2);
  EXPECT_TRUE(b.endDeviceCapacity);
  EXPECT_EQ(b.extendedPanId, 0x00124b0001020304ULL);
  EXPECT_EQ(b.txOffset, kTxOffsetNonBeacon);
  EXPECT_EQ(b.updateId, 5);
  uint8_t out[kBeaconPayloadLength];
  ByteWriter writer(out, sizeof(out));
  ASSERT_EQ(WriteBeaconPayload(b, writer), Error::kNone);
  EXPECT_TRUE(writer.Written().Equals(ByteView(bytes, sizeof(bytes))));
  FrameDefect defect = FrameDefect::kNone;
  EXPECT_EQ(ParseBeaconPayload(ByteView(bytes, 14), b, &defect), Error::kTruncated);
  const uint8_t notZigbee[15] = {0x01};
  EXPECT_EQ(ParseBeaconPayload(ByteView(notZigbee, 15), b, &defect), Error::kUnsupported);
  ByteWriter small(out, 14);
  EXPECT_EQ(WriteBeaconPayload(BeaconPayload(), small), Error::kNoBufs);
  BeaconPayload deep;
  deep.deviceDepth = 16;
  EXPECT_EQ(WriteBeaconPayload(deep, writer), Error::kInvalidArgs);
}

}  // namespace
}  // namespace bsn::nwk
