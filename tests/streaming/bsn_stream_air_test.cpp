// The BSN schedule over the simulated air: frames on their slots, batches
// delivered once and in order through losses, retransmissions, lost ACKs
// and missed beacons, admission refusal, determinism.
#include <gtest/gtest.h>

#include <map>

#include "bsn_star.hpp"

namespace bsn::mac::test {
namespace {

constexpr TimeUs kBi = 61440;  // BO 2

// Every batch of the stream exactly once, in sequence order, and the
// samples in them contiguous from the first.
void ExpectContiguous(const std::vector<Delivery>& aDeliveries, size_t aAtLeast) {
  ASSERT_GE(aDeliveries.size(), aAtLeast);
  for (size_t i = 1; i < aDeliveries.size(); ++i) {
    EXPECT_EQ(aDeliveries[i].sequence, static_cast<uint8_t>(aDeliveries[i - 1].sequence + 1)) << i;
    EXPECT_EQ(aDeliveries[i].first, aDeliveries[i - 1].first + aDeliveries[i - 1].count) << i;
  }
}

// The schedule of the last beacon before aTime, parsed from the air.
struct AirSchedule {
  TimeUs beaconShr;
  BsnSchedule schedule;
};

std::vector<AirSchedule> BeaconsOnAir(const StreamStar& aStar) {
  std::vector<AirSchedule> out;
  for (const AirFrame& frame : aStar.air.frames) {
    Frame parsed;
    if (ParseFrame(ByteView(frame.psdu.data(), frame.psdu.size()), parsed) != Error::kNone || !parsed.IsBeacon()) continue;
    AirSchedule entry{frame.start, {}};
    EXPECT_GE(parsed.payload.size, kBeaconTimestampLength);
    EXPECT_EQ(ParseBsnSchedule(parsed.payload.Subview(kBeaconTimestampLength, parsed.payload.size - kBeaconTimestampLength),
                               entry.schedule),
              Error::kNone);
    out.push_back(entry);
  }
  return out;
}

TEST(BsnStreamAir, DataFramesSitExactlyInTheirSlots) {
  StreamStar star(6, 100);
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  const std::vector<AirSchedule> beacons = BeaconsOnAir(star);
  ASSERT_GE(beacons.size(), 30u);
  for (size_t i = 1; i < beacons.size(); ++i) EXPECT_EQ(beacons[i].beaconShr - beacons[i - 1].beaconShr, kBi);
  int data = 0;
  for (const AirFrame& frame : star.air.frames) {
    Frame parsed;
    ASSERT_EQ(ParseFrame(ByteView(frame.psdu.data(), frame.psdu.size()), parsed), Error::kNone);
    if (!parsed.IsData()) continue;
    ++data;
    EXPECT_TRUE(parsed.dst.IsNone());      // to the PAN coordinator
    EXPECT_FALSE(parsed.ackRequest);       // acknowledged in the next beacon instead
    const uint8_t stream = static_cast<uint8_t>(parsed.src.shortAddress - 0x0100);
    const AirSchedule* last = nullptr;
    for (const AirSchedule& beacon : beacons) {
      if (beacon.beaconShr < frame.start) last = &beacon;
    }
    ASSERT_NE(last, nullptr);
    const BsnSchedule& s = last->schedule;
    bool inSlot = false;
    for (uint8_t slot = 0; slot < s.SlotCount(); ++slot) {
      if (s.OwnerOf(slot) != stream) continue;
      const TimeUs start = last->beaconShr + s.SlotOffsetUs(slot);
      if (frame.start == start) {
        inSlot = true;
        EXPECT_LE(frame.end + 192 + 32, start + s.SlotLengthUs());  // gap aTurnaroundTime + guard inside the slot
      }
    }
    EXPECT_TRUE(inSlot) << "frame from stream " << int(stream) << " at " << frame.start;
    EXPECT_LT(frame.end, last->beaconShr + kBi - 192);  // ends before the next beacon's transmit call
  }
  EXPECT_GE(data, 6 * 30);
  for (uint8_t stream = 0; stream < 6; ++stream) ExpectContiguous(star.coordinator->Of(stream), 30);
  EXPECT_TRUE(star.coordinator->lost.empty());
  EXPECT_EQ(star.coordinator->schedule.Counters().duplicates, 0u);
  EXPECT_EQ(star.coordinator->schedule.Counters().outOfSlot, 0u);
  // Every batch was acknowledged by the group ACK (the ring holds only the last one).
  for (auto& node : star.nodes) EXPECT_LE(node->device.Unacknowledged(), 1);
}

TEST(BsnStreamAir, RetransmittedBatchIsDeliveredOnceAndInOrder) {
  StreamStar star(4, 100);
  // The coordinator misses node 0's batch 5 twice: the resend in the next
  // superframe's retransmission slot is lost too, so batch 6 arrives first.
  int dropped = 0;
  star.coordinator->drop = [&](const Frame& aFrame) {
    if (aFrame.src.shortAddress == 0x0100 && aFrame.sequence == 5 && dropped < 2) {
      ++dropped;
      return true;
    }
    return false;
  };
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  EXPECT_EQ(dropped, 2);
  const std::vector<Delivery> node0 = star.coordinator->Of(0);
  ExpectContiguous(node0, 25);
  EXPECT_GE(star.nodes[0]->device.Counters().retransmitted, 2u);
  EXPECT_GE(star.coordinator->schedule.Counters().reordered, 1u);  // batch 6 waited for 5
  EXPECT_TRUE(star.coordinator->lost.empty());
  // Batch 6 was handed up right after 5, not before.
  for (size_t i = 0; i + 1 < node0.size(); ++i) {
    if (node0[i].sequence == 5) {
      EXPECT_EQ(node0[i + 1].time, node0[i].time);
    }
  }
  for (uint8_t stream = 1; stream < 4; ++stream) ExpectContiguous(star.coordinator->Of(stream), 25);
}

TEST(BsnStreamAir, LostGroupAckMeansAResendThatIsDroppedAsDuplicate) {
  StreamStar star(3, 60);
  star.nodes[1]->dropBeacon = [](uint32_t aBeacon) { return aBeacon == 10; };
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  EXPECT_GE(star.nodes[1]->device.Counters().predictedSlots, 1u);  // sent in its slot without the beacon
  EXPECT_GE(star.coordinator->schedule.Counters().duplicates, 1u);
  ExpectContiguous(star.coordinator->Of(1), 25);
  EXPECT_TRUE(star.coordinator->lost.empty());
}

TEST(BsnStreamAir, NodeMissingBeaconsResynchronisesAndItsBufferedBatchesArrive) {
  StreamStar star(4, 100);
  // Six beacons in a row lost at node 2: four of them end in
  // MLME-SYNC-LOSS; the node searches again and finds beacon 16.
  star.nodes[2]->dropBeacon = [](uint32_t aBeacon) { return aBeacon >= 10 && aBeacon < 16; };
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(3 * kUsPerSecond);
  const StreamNode& node = *star.nodes[2];
  EXPECT_EQ(node.syncLosses, 1u);
  EXPECT_TRUE(node.tracker.IsSynchronised());
  EXPECT_GE(node.device.Counters().silentSlots, 1u);  // batches closed while out of sync
  EXPECT_EQ(node.device.Counters().overflow, 0u);
  const std::vector<Delivery> deliveries = star.coordinator->Of(2);
  ExpectContiguous(deliveries, 40);
  EXPECT_TRUE(star.coordinator->lost.empty());
  // The samples acquired while the node was silent came late, but came.
  EXPECT_EQ(deliveries.back().first + deliveries.back().count, node.next);
  EXPECT_LE(node.device.Unacknowledged(), 1);
}

TEST(BsnStreamAir, RefusedNodeStaysOffTheAir) {
  // Default turnaround gap: 25 nodes fit at 100 Hz (TurnaroundGapIsTheDefault).
  StreamStar star(26, 100);
  for (size_t i = 0; i < 25; ++i) ASSERT_EQ(star.admissions[i].status, BsnAdmissionStatus::kAdmitted) << i;
  const BsnAdmission& refused = star.admissions[25];
  EXPECT_EQ(refused.status, BsnAdmissionStatus::kSuperframeFull);
  EXPECT_EQ(refused.shortfallUs, 192);
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(kUsPerSecond);
  const uint32_t refusedRadio = star.nodes[25]->radio.NodeId();
  for (const AirFrame& frame : star.air.frames) EXPECT_NE(frame.node, refusedRadio);
  for (uint8_t stream = 0; stream < 25; ++stream) ExpectContiguous(star.coordinator->Of(stream), 12);
}

// Slots of different nodes are only aTurnaroundTime apart, but a node's own
// successive frames keep their IFS (7.5.1.3: LIFS after a frame over 18
// octets), also when it resends in retransmission slots under frame errors.
TEST(BsnStreamAir, OwnSuccessiveFramesKeepTheirIfs) {
  StreamStar star(8, 100);
  star.medium.SetFrameErrorRate(0.05);
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(3 * kUsPerSecond);
  std::map<uint32_t, const AirFrame*> last;
  for (const AirFrame& frame : star.air.frames) {
    auto it = last.find(frame.node);
    if (it != last.end()) {
      const TimeUs ifs = it->second->psdu.size() > 18 ? 640 : 192;
      EXPECT_GE(frame.start - it->second->end, ifs) << "node " << frame.node << " at " << frame.start;
    }
    last[frame.node] = &frame;
  }
  uint32_t retransmitted = 0;
  for (auto& node : star.nodes) retransmitted += node->device.Counters().retransmitted;
  EXPECT_GT(retransmitted, 0u);  // the retransmission slots were used
  for (uint8_t stream = 0; stream < 8; ++stream) ExpectContiguous(star.coordinator->Of(stream), 40);
}

// Overflow rule: admission sized node 0's slot for 4 octets per sample, but
// its batches need 7 (fast motion). What does not fit the slot stays in the
// node and goes in spare retransmission slots: every sample arrives once and
// in order, no frame outgrows the slot.
TEST(BsnStreamAir, OverflowingBatchSendsTheRemainderInSpareSlots) {
  StreamStar star(4, 100);
  star.nodes[0]->sampleOctets = 7;
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(3 * kUsPerSecond);
  const StreamNode& node = *star.nodes[0];
  // Filled to the slot's room (within one sample), never more.
  EXPECT_LE(node.largestBatch, star.admissions[0].msduOctets);
  EXPECT_GT(node.largestBatch + 7, star.admissions[0].msduOctets);
  EXPECT_GT(node.device.Counters().spareBatches, 0u);
  const std::vector<Delivery> node0 = star.coordinator->Of(0);
  ExpectContiguous(node0, 40);
  ASSERT_FALSE(node0.empty());
  EXPECT_EQ(node0.front().first, 0u);
  // Everything acquired up to 2 BIs before the end has been delivered.
  const uint32_t delivered = node0.back().first + node0.back().count;
  const uint32_t acquiredEarlier =
      static_cast<uint32_t>((3 * kUsPerSecond - 2 * kBi - node.phase) / node.period + 1);
  EXPECT_GE(delivered, acquiredEarlier);
  EXPECT_TRUE(star.coordinator->lost.empty());
  EXPECT_EQ(star.coordinator->schedule.Counters().duplicates, 0u);
  // Without the spare slots the backlog would grow by 3 octets a sample:
  // 7 samples a BI need 14 + 6 * 7 = 56 octets in a 38-octet room.
  EXPECT_LE(node.acquired - node.next, 2u * star.admissions[0].samplesPerBatch);
  for (uint8_t stream = 1; stream < 4; ++stream) ExpectContiguous(star.coordinator->Of(stream), 40);
}

TEST(BsnStreamAir, LostBatchGetsTheRetransmissionSlotBeforeABacklog) {
  // One retransmission slot, three nodes that always flag frame pending (a
  // backlog: their batches overflow the slot) and node 3 losing a batch now
  // and then. The lost batch's oldest samples are already one BI old, a
  // backlog's are the newest: the coordinator must give the slot to the
  // lost batch, whatever its round-robin cursor says.
  BsnScheduleConfig config;
  config.retxSlots = 1;
  StreamStar star(4, 100, config);
  for (size_t i = 0; i < 3; ++i) star.nodes[i]->sampleOctets = 7;
  const std::vector<uint8_t> lost{5, 9, 14, 20, 27};
  std::map<uint8_t, int> dropped;
  star.coordinator->drop = [&](const Frame& aFrame) {
    if (aFrame.src.shortAddress != 0x0103) return false;
    for (uint8_t sequence : lost) {
      if (aFrame.sequence == sequence && dropped[sequence]++ == 0) return true;
    }
    return false;
  };
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(3 * kUsPerSecond);
  const std::vector<Delivery> node3 = star.coordinator->Of(3);
  ExpectContiguous(node3, 40);
  EXPECT_TRUE(star.coordinator->lost.empty());
  for (uint8_t sequence : lost) {
    EXPECT_EQ(dropped[sequence], 2) << int(sequence);  // lost once, resent once
    for (size_t i = 1; i < node3.size(); ++i) {
      if (node3[i].sequence != sequence) continue;
      // Resent in the next superframe's retransmission slot: less than two
      // BIs after the batch before it (a later grant would add a BI).
      EXPECT_LT(node3[i].time - node3[i - 1].time, 2 * kBi) << int(sequence);
    }
  }
  // The backlogs did get the slot when no batch was lost (node 0 never:
  // the slot lies right before its data slot, closer than its IFS).
  EXPECT_GT(star.nodes[1]->device.Counters().spareBatches + star.nodes[2]->device.Counters().spareBatches, 10u);
}

std::vector<std::pair<uint8_t, uint8_t>> RunLossy(uint64_t aSeed) {
  StreamStar star(8, 100, BsnScheduleConfig{}, aSeed);
  star.medium.SetFrameErrorRate(0.05);
  EXPECT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  std::vector<std::pair<uint8_t, uint8_t>> log;
  for (const Delivery& d : star.coordinator->deliveries) log.emplace_back(d.stream, d.sequence);
  for (uint8_t stream = 0; stream < 8; ++stream) ExpectContiguous(star.coordinator->Of(stream), 20);
  return log;
}

TEST(BsnStreamAir, SameSeedSameDeliveriesUnderFrameErrors) {
  const auto a = RunLossy(11);
  EXPECT_EQ(a, RunLossy(11));
  EXPECT_NE(a, RunLossy(12));  // delivery order across nodes differs with the losses
}

}  // namespace
}  // namespace bsn::mac::test
