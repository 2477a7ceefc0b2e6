// A secured BSN schedule on the simulated air: every slot frame is CCM*
// at ENC-MIC-32 with key id mode 0 (5-octet auxiliary header, 802.15.4-2006
// 7.6.2), the coordinator verifies it (MIC and frame counter) before the
// batch enters the reorder pool, and a tampered or replayed frame is
// counted and dropped while the stream still arrives once and in order.
#include <gtest/gtest.h>

#include <cstring>
#include <map>

#include "bsn_star.hpp"
#include "bsn/mac/security/frame_ccm.hpp"

namespace bsn::mac::test {
namespace {

BsnScheduleConfig Secured() {
  BsnScheduleConfig config;
  config.secured = true;
  return config;
}

void ExpectContiguous(const std::vector<Delivery>& aDeliveries, size_t aAtLeast) {
  ASSERT_GE(aDeliveries.size(), aAtLeast);
  for (size_t i = 1; i < aDeliveries.size(); ++i) {
    EXPECT_EQ(aDeliveries[i].sequence, static_cast<uint8_t>(aDeliveries[i - 1].sequence + 1)) << i;
    EXPECT_EQ(aDeliveries[i].first, aDeliveries[i - 1].first + aDeliveries[i - 1].count) << i;
  }
}

// Slot data frames on air (no destination, short source), parsed.
std::vector<std::pair<const AirFrame*, Frame>> DataFrames(const StreamStar& aStar) {
  std::vector<std::pair<const AirFrame*, Frame>> out;
  for (const AirFrame& air : aStar.air.frames) {
    Frame frame;
    if (ParseFrame(ByteView(air.psdu.data(), air.psdu.size()), frame) == Error::kNone && frame.IsData()) {
      out.emplace_back(&air, frame);
    }
  }
  return out;
}

TEST(BsnSecuredAir, EverySlotFrameIsEncMic32WithImplicitKeyAndArrivesInOrder) {
  StreamStar star(4, 100, Secured());
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  const auto frames = DataFrames(star);
  ASSERT_GT(frames.size(), 100u);
  std::map<ShortAddress, uint32_t> lastCounter;
  for (const auto& [air, frame] : frames) {
    ASSERT_TRUE(frame.securityEnabled);
    EXPECT_EQ(frame.version, FrameVersion::k2006);  // auxiliary header needs a 2006 frame
    // Security control octet right after the MHR addressing (FC 2, seq 1,
    // source PAN 2, source short 2): level 5, key id mode 0 (7.6.2.2).
    EXPECT_EQ(air->psdu[7], 0x05);
    EXPECT_EQ(frame.security.level, SecurityLevel::kEncMic32);
    EXPECT_EQ(frame.security.keyIdMode, KeyIdMode::kImplicit);
    EXPECT_EQ(frame.headerLength, 7 + 5);  // the 5-octet auxiliary header
    EXPECT_EQ(frame.mic.size, 4u);
    // MPDU = MHR 12 + batch + MIC 4 + FCS 2: 9 octets more than unsecured.
    EXPECT_EQ(air->psdu.size(), 12u + frame.payload.size + 4u + 2u);
    // The frame counter only grows per node (resends are new frames).
    const ShortAddress source = frame.src.shortAddress;
    if (lastCounter.count(source) != 0) {
      EXPECT_GT(frame.security.frameCounter, lastCounter[source]);
    }
    lastCounter[source] = frame.security.frameCounter;
  }
  EXPECT_EQ(lastCounter.size(), 4u);
  // Encrypted: the batch's first octets (sample index, count, node) are not
  // on air in clear; decrypted with the node's nonce they are.
  size_t clear = 0;
  for (const auto& [air, frame] : frames) {
    std::vector<uint8_t> psdu = air->psdu;
    Frame parsed;
    ASSERT_EQ(ParseFrame(ByteView(psdu.data(), psdu.size()), parsed), Error::kNone);
    const uint32_t node = static_cast<uint32_t>(parsed.src.shortAddress - 0x0100);
    const uint8_t onAir = parsed.payload.data[5];
    crypto::SoftwareAesEngine aes;
    ASSERT_EQ(UnsecureFrame(aes, kStreamKey, StreamNodeExtended(node), MutableByteView(psdu.data(), psdu.size()), parsed),
              Error::kNone);
    EXPECT_EQ(parsed.payload.data[5], node);  // the plaintext carries the node index
    if (onAir == node) ++clear;
  }
  EXPECT_LT(clear, frames.size() / 10);  // ciphertext matches by chance only (1 in 256)
  const BsnCoordinatorCounters& counters = star.coordinator->schedule.Counters();
  EXPECT_EQ(counters.securityFailures, 0u);
  EXPECT_EQ(counters.replayed, 0u);
  for (uint8_t stream = 0; stream < 4; ++stream) ExpectContiguous(star.coordinator->Of(stream), 25);
}

TEST(BsnSecuredAir, TamperedSlotFrameIsCountedDroppedAndResent) {
  StreamStar star(3, 100, Secured());
  // Node 1's batch 5: one ciphertext bit flipped (FCS made valid again).
  int tampered = 0;
  star.coordinator->tamper = [&](std::vector<uint8_t>& aPsdu) {
    Frame frame;
    if (ParseFrame(ByteView(aPsdu.data(), aPsdu.size()), frame) != Error::kNone || !frame.IsData() ||
        frame.src.shortAddress != 0x0101 || frame.sequence != 5 || tampered > 0) {
      return false;
    }
    ++tampered;
    aPsdu[frame.headerLength + 2] ^= 0x10;
    return true;
  };
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(2 * kUsPerSecond);
  ASSERT_EQ(tampered, 1);
  const BsnCoordinatorCounters& counters = star.coordinator->schedule.Counters();
  EXPECT_EQ(counters.securityFailures, 1u);
  EXPECT_EQ(counters.lost, 0u);
  // Not acknowledged, so the node sent batch 5 again; delivered once, in order.
  EXPECT_GE(star.nodes[1]->device.Counters().retransmitted, 1u);
  const std::vector<Delivery> deliveries = star.coordinator->Of(1);
  ExpectContiguous(deliveries, 25);
  size_t fives = 0;
  for (const Delivery& d : deliveries) fives += d.sequence == 5 ? 1 : 0;
  EXPECT_EQ(fives, 1u);
}

TEST(BsnSecuredAir, ReplayedFrameIsRefusedByItsFrameCounter) {
  StreamStar star(2, 100, Secured());
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(kUsPerSecond);
  const auto frames = DataFrames(star);
  ASSERT_FALSE(frames.empty());
  const size_t before = star.coordinator->deliveries.size();
  // A recorded frame played back (valid MIC, old counter).
  const AirFrame& recorded = *frames.front().first;
  phy::RxFrame replay{recorded.psdu.data(), static_cast<uint8_t>(recorded.psdu.size()), -40, 255,
                      star.scheduler.Now(), kStreamChannel};
  EXPECT_TRUE(star.coordinator->schedule.HandleRxFrame(replay));
  EXPECT_EQ(star.coordinator->schedule.Counters().replayed, 1u);
  EXPECT_EQ(star.coordinator->deliveries.size(), before);
  EXPECT_EQ(star.coordinator->schedule.Counters().duplicates, 0u);  // never reached the pool
}

TEST(BsnSecuredAir, UnsecuredFrameOnASecuredScheduleIsDropped) {
  StreamStar star(1, 100, Secured());
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(kUsPerSecond);
  const size_t before = star.coordinator->deliveries.size();
  // A forged unsecured batch with a fresh sequence from the admitted node.
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kData);
  frame.sequence = 200;
  frame.srcPanId = kStreamPan;
  frame.src = MacAddress::Short(0x0100);
  const uint8_t batch[14] = {0xff, 0xff, 0, 0, 1, 0};
  frame.payload = ByteView(batch, sizeof(batch));
  uint8_t psdu[127];
  ByteWriter writer(psdu, sizeof(psdu));
  ASSERT_EQ(WriteFrame(frame, writer), Error::kNone);
  phy::RxFrame forged{psdu, static_cast<uint8_t>(writer.Length()), -40, 255, star.scheduler.Now(), kStreamChannel};
  EXPECT_TRUE(star.coordinator->schedule.HandleRxFrame(forged));
  EXPECT_EQ(star.coordinator->schedule.Counters().securityFailures, 1u);
  EXPECT_EQ(star.coordinator->deliveries.size(), before);
}

TEST(BsnSecuredAir, NodeWithoutKeysStaysSilentOnASecuredSchedule) {
  StreamStar star(2, 100, Secured());
  star.nodes[1]->device.SetSecurity(BsnDeviceSecurity{});  // keys withdrawn
  ASSERT_EQ(star.Start(), Error::kNone);
  star.scheduler.RunUntil(kUsPerSecond);
  EXPECT_GT(star.nodes[1]->device.Counters().securityErrors, 0u);
  EXPECT_EQ(star.nodes[1]->device.Counters().sent, 0u);
  EXPECT_TRUE(star.coordinator->Of(1).empty());
  ExpectContiguous(star.coordinator->Of(0), 10);
}

// A key rotation (docs/streaming.md "After a key rotation"): node 0 takes
// the new key at once, node 1 never does. Node 1 is still heard under the
// old key inside the grace; past it the old key is refused and wiped, while
// node 0's stream goes on under the new key without a gap.
TEST(BsnSecuredAir, RotationGraceEndsAndThePreviousKeyIsWiped) {
  StreamStar star(2, 100, Secured());
  ASSERT_EQ(star.Start(), Error::kNone);
  constexpr TimeUs kRotationAt = kUsPerSecond;
  constexpr TimeUs kGraceUs = 500000;
  star.scheduler.RunUntil(kRotationAt);
  const BsnStreamCoordinator& schedule = star.coordinator->schedule;
  const size_t node1Before = star.coordinator->Of(1).size();
  ASSERT_GT(node1Before, 10u);
  EXPECT_FALSE(schedule.HoldsPreviousKey());

  uint8_t next[crypto::kAesKeySize];
  for (size_t i = 0; i < sizeof(next); ++i) next[i] = static_cast<uint8_t>(kStreamKey[i] ^ 0x5a);
  star.coordinator->schedule.ChangeKey(next, kGraceUs);
  BsnDeviceSecurity switched;
  switched.aes = &star.nodes[0]->aes;
  std::memcpy(switched.key, next, sizeof(next));
  switched.extendedAddress = StreamNodeExtended(0);
  switched.frameCounter = &star.nodes[0]->frameCounter;
  star.nodes[0]->device.SetSecurity(switched);

  star.scheduler.RunUntil(kRotationAt + kGraceUs - 100000);
  EXPECT_EQ(schedule.Counters().keyChanges, 1u);
  EXPECT_GT(schedule.Counters().previousKeyAccepted, 0u);  // node 1, inside the grace
  EXPECT_GT(star.coordinator->Of(1).size(), node1Before);
  EXPECT_TRUE(schedule.HoldsPreviousKey());
  const uint32_t failuresInGrace = schedule.Counters().securityFailures;

  star.scheduler.RunUntil(kRotationAt + kGraceUs + 300000);
  EXPECT_FALSE(schedule.HoldsPreviousKey());
  EXPECT_GT(schedule.Counters().securityFailures, failuresInGrace);  // node 1 refused now
  const size_t node1AfterGrace = star.coordinator->Of(1).size();
  star.scheduler.RunUntil(kRotationAt + kGraceUs + 1300000);
  EXPECT_EQ(star.coordinator->Of(1).size(), node1AfterGrace);  // nothing more under the old key
  // Node 0: every batch once and in order, 40 of them (one a 61.44 ms BI at
  // BO 2) reaching 2.4 s, past the rotation and the grace.
  ExpectContiguous(star.coordinator->Of(0), 40);
}

}  // namespace
}  // namespace bsn::mac::test
