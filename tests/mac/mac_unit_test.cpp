// MAC unit tests on a scripted radio: CSMA-CA steps from the event trace,
// retransmission counts and timing, duplicate rejection, filtering,
// promiscuous mode, bad input, PIB ranges.
#include <gtest/gtest.h>

#include "bsn/mac/mac.hpp"
#include "bsn/stack/crc16.hpp"
#include "bsn/stack/virtual_scheduler.hpp"
#include "fake_radio.hpp"
#include "frame_test_util.hpp"
#include "mac_sim_util.hpp"

namespace bsn::mac::test {
namespace {

struct Trace : MacTraceObserver {
  struct Backoff {
    uint8_t nb, be;
    uint32_t periods;
    TimeUs time;
  };
  std::vector<Backoff> backoffs;
  std::vector<std::pair<bool, TimeUs>> ccas;
  std::vector<TimeUs> txStarts;
  void HandleCsmaBackoff(uint8_t aNb, uint8_t aBe, uint32_t aPeriods, TimeUs aNow) override {
    backoffs.push_back({aNb, aBe, aPeriods, aNow});
  }
  void HandleCca(bool aClear, TimeUs aNow) override { ccas.emplace_back(aClear, aNow); }
  void HandleTxStart(uint8_t, uint8_t, TimeUs aNow) override { txStarts.push_back(aNow); }
};

struct Fixture {
  Fixture() : scheduler(3), radio(scheduler), mac(scheduler, radio, scheduler.CreateRng(5), 0x00124b00000000aaULL, upper) {
    upper.scheduler = &scheduler;
    mac.SetTraceObserver(&trace);
    EXPECT_EQ(mac.MlmeSet(PibAttribute::kPanId, kPan), Status::kSuccess);
    EXPECT_EQ(mac.MlmeSet(PibAttribute::kShortAddress, 0x0001), Status::kSuccess);
  }
  VirtualScheduler scheduler;
  FakeRadio radio;
  Recorder upper;
  Trace trace;
  Mac mac;
};

const uint8_t kMsdu[20] = {0x55};

std::vector<uint8_t> DataFrame(uint16_t aDstPan, MacAddress aDst, MacAddress aSrc, uint8_t aSeq, bool aAck) {
  Frame frame;
  frame.type = static_cast<uint8_t>(FrameType::kData);
  frame.dst = aDst;
  frame.dstPanId = aDstPan;
  frame.src = aSrc;
  frame.panIdCompression = true;
  frame.sequence = aSeq;
  frame.ackRequest = aAck;
  frame.payload = ByteView(kMsdu, 5);
  return Write(frame);
}

// 802.15.4-2006 7.5.1.4: NB = 0, BE = macMinBE; each busy CCA adds one to
// NB and to BE (up to macMaxBE); NB > macMaxCSMABackoffs ends the attempt.
TEST(MacCsma, BackoffExponentsAndCountsFollowTheStandard) {
  Fixture f;
  f.radio.ccaDefault = false;  // channel always busy
  ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 10), 1)), Status::kSuccess);
  f.scheduler.RunFor(Seconds(1));
  const uint8_t expectedBe[] = {3, 4, 5, 5, 5};
  ASSERT_EQ(f.trace.backoffs.size(), 5u);
  ASSERT_EQ(f.trace.ccas.size(), 5u);
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(f.trace.backoffs[i].nb, i);
    EXPECT_EQ(f.trace.backoffs[i].be, expectedBe[i]);
    EXPECT_LT(f.trace.backoffs[i].periods, 1u << expectedBe[i]);
    // The CCA starts exactly the drawn number of unit backoff periods later.
    ASSERT_EQ(f.radio.ccaTimes.size(), 5u);
    EXPECT_EQ(f.radio.ccaTimes[i] - f.trace.backoffs[i].time,
              static_cast<TimeUs>(f.trace.backoffs[i].periods) * kUnitBackoffUs);
    EXPECT_FALSE(f.trace.ccas[i].first);
  }
  ASSERT_EQ(f.upper.dataConfirms.size(), 1u);
  EXPECT_EQ(f.upper.dataConfirms[0].status, Status::kChannelAccessFailure);
  EXPECT_TRUE(f.radio.sent.empty());
  EXPECT_EQ(f.mac.Counters().ccaBusy, 5u);
  EXPECT_EQ(f.mac.Counters().txChannelAccessFailures, 1u);
}

TEST(MacCsma, PibChangesTheSequence) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kMaxCsmaBackoffs, 2), Status::kSuccess);
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kMaxBe, 3), Status::kSuccess);
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kMinBe, 2), Status::kSuccess);
  f.radio.ccaScript = {false, true};  // busy once, then clear
  ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 10), 1, false)), Status::kSuccess);
  f.scheduler.RunFor(Seconds(1));
  ASSERT_EQ(f.trace.backoffs.size(), 2u);
  EXPECT_EQ(f.trace.backoffs[0].be, 2);
  EXPECT_EQ(f.trace.backoffs[1].be, 3);
  EXPECT_EQ(f.trace.backoffs[1].nb, 1);
  ASSERT_EQ(f.radio.sent.size(), 1u);
  // Unslotted: the frame goes out as soon as the CCA (8 symbols) reports clear.
  EXPECT_EQ(f.radio.sent[0].callTime, f.trace.ccas[1].second);
  EXPECT_EQ(f.trace.ccas[1].second - f.radio.ccaTimes[1], phy::kCcaDurationUs);
  ASSERT_EQ(f.upper.dataConfirms.size(), 1u);
  EXPECT_EQ(f.upper.dataConfirms[0].status, Status::kSuccess);
}

TEST(MacCsma, FirstBackoffIsUniformOverZeroToSeven) {
  Fixture f;
  uint32_t histogram[8] = {};
  for (int i = 0; i < 2000; ++i) {
    ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 4), 0, false)), Status::kSuccess);
    f.scheduler.RunFor(Milliseconds(10));
  }
  ASSERT_EQ(f.trace.backoffs.size(), 2000u);
  for (const Trace::Backoff& b : f.trace.backoffs) {
    ASSERT_EQ(b.be, 3);
    ASSERT_LT(b.periods, 8u);
    ++histogram[b.periods];
  }
  for (uint32_t count : histogram) {
    EXPECT_GT(count, 180u);  // 250 expected each; 4.5 sigma either side
    EXPECT_LT(count, 320u);
  }
}

TEST(MacTx, RetriesUntilMacMaxFrameRetriesThenNoAck) {
  Fixture f;
  ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 10), 4)), Status::kSuccess);
  f.scheduler.RunFor(Seconds(1));
  EXPECT_EQ(f.radio.sent.size(), 4u);  // 1 + macMaxFrameRetries (3)
  ASSERT_EQ(f.upper.dataConfirms.size(), 1u);
  EXPECT_EQ(f.upper.dataConfirms[0].status, Status::kNoAck);
  EXPECT_EQ(f.upper.dataConfirms[0].retries, 3);
  EXPECT_EQ(f.mac.Counters().txRetries, 3u);
  EXPECT_EQ(f.mac.Counters().txNoAck, 1u);
  // Same sequence number on every attempt.
  for (const FakeRadio::Sent& s : f.radio.sent) EXPECT_EQ(s.psdu[2], f.radio.sent[0].psdu[2]);
  // The retry's CSMA starts macAckWaitDuration (54 symbols) after the frame's end.
  const TimeUs firstEnd = f.radio.sent[0].callTime + phy::kTurnaroundUs + phy::FrameAirtimeUs(
                                                                              static_cast<uint8_t>(f.radio.sent[0].psdu.size()));
  EXPECT_EQ(f.trace.backoffs[1].time - firstEnd, 54 * 16);

  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kMaxFrameRetries, 0), Status::kSuccess);
  ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 10), 5)), Status::kSuccess);
  f.scheduler.RunFor(Seconds(1));
  EXPECT_EQ(f.radio.sent.size(), 5u);
}

TEST(MacTx, AckEndsTheTransactionAndPassesFramePending) {
  Fixture f;
  ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 10), 4)), Status::kSuccess);
  while (f.radio.sent.empty()) f.scheduler.RunOne();
  f.scheduler.RunFor(1200);  // TX done (1056 us), waiting for the ACK (864 us more)
  uint8_t ack[5];
  ByteWriter writer(ack, sizeof(ack));
  // A stray ACK with another sequence number is ignored.
  ASSERT_EQ(WriteAck(static_cast<uint8_t>(f.radio.sent[0].psdu[2] + 1), false, writer), Error::kNone);
  f.radio.Inject(std::vector<uint8_t>(ack, ack + 5));
  EXPECT_TRUE(f.upper.dataConfirms.empty());
  writer.Rewind(0);
  ASSERT_EQ(WriteAck(f.radio.sent[0].psdu[2], false, writer), Error::kNone);
  f.radio.Inject(std::vector<uint8_t>(ack, ack + 5));
  ASSERT_EQ(f.upper.dataConfirms.size(), 1u);
  EXPECT_EQ(f.upper.dataConfirms[0].status, Status::kSuccess);
  f.scheduler.RunFor(Seconds(1));
  EXPECT_EQ(f.radio.sent.size(), 1u);
}

TEST(MacRx, DuplicateIsAcknowledgedButDeliveredOnce) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kRxOnWhenIdle, 1), Status::kSuccess);
  const std::vector<uint8_t> frame = DataFrame(kPan, MacAddress::Short(0x0001), MacAddress::Short(0x0009), 77, true);
  f.radio.Inject(frame);
  f.scheduler.RunFor(Milliseconds(5));
  f.radio.Inject(frame);  // the retransmission after a lost ACK
  f.scheduler.RunFor(Milliseconds(5));
  EXPECT_EQ(f.upper.received.size(), 1u);
  EXPECT_EQ(f.mac.Counters().rxDuplicates, 1u);
  ASSERT_EQ(f.radio.sent.size(), 2u);  // both acknowledged
  for (const FakeRadio::Sent& s : f.radio.sent) {
    EXPECT_EQ(s.psdu.size(), kAckPsduLength);
    EXPECT_EQ(s.psdu[2], 77);
  }
  // A new sequence number from the same source is delivered.
  f.radio.Inject(DataFrame(kPan, MacAddress::Short(0x0001), MacAddress::Short(0x0009), 78, true));
  EXPECT_EQ(f.upper.received.size(), 2u);
}

// Two scanning devices may pick the same sequence number; a beacon request
// has no source address, so both must be answered.
TEST(MacRx, BeaconRequestsWithTheSameSequenceAreBothAnswered) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kShortAddress, 0x0000), Status::kSuccess);
  ASSERT_EQ(f.mac.MlmeStartRequest(kPan, 11), Status::kSuccess);
  Frame request;
  request.type = static_cast<uint8_t>(FrameType::kCommand);
  request.command.id = CommandId::kBeaconRequest;
  request.sequence = 42;
  request.dst = MacAddress::Short(kBroadcastShortAddress);
  request.dstPanId = kBroadcastPanId;
  const std::vector<uint8_t> bytes = Write(request);
  f.radio.Inject(bytes);
  f.scheduler.RunFor(Milliseconds(20));
  f.radio.Inject(bytes);
  f.scheduler.RunFor(Milliseconds(20));
  size_t beacons = 0;
  for (const FakeRadio::Sent& s : f.radio.sent) beacons += (s.psdu[0] & 7) == 0;
  EXPECT_EQ(beacons, 2u);
  EXPECT_EQ(f.mac.Counters().rxDuplicates, 0u);
}

TEST(MacRx, FilteringByPanAddressAndBroadcast) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kRxOnWhenIdle, 1), Status::kSuccess);
  const MacAddress other = MacAddress::Short(0x0009);
  f.radio.Inject(DataFrame(0x1111, MacAddress::Short(0x0001), other, 1, true));  // other PAN
  f.radio.Inject(DataFrame(kPan, MacAddress::Short(0x0002), other, 2, true));    // other device
  f.radio.Inject(DataFrame(kPan, MacAddress::Extended(0x1122), other, 3, true)); // other EUI-64
  EXPECT_EQ(f.mac.Counters().rxFiltered, 3u);
  EXPECT_TRUE(f.upper.received.empty());
  f.radio.Inject(DataFrame(kPan, MacAddress::Short(kBroadcastShortAddress), other, 4, false));  // broadcast
  f.scheduler.RunFor(Milliseconds(5));
  f.radio.Inject(DataFrame(kBroadcastPanId, MacAddress::Extended(0x00124b00000000aaULL), other, 5, true));
  f.scheduler.RunFor(Milliseconds(5));
  ASSERT_EQ(f.upper.received.size(), 2u);
  EXPECT_TRUE(f.upper.received[0].indication.dst.IsBroadcast());
  EXPECT_EQ(f.radio.sent.size(), 1u);  // only the unicast one was acknowledged
}

TEST(MacRx, PromiscuousModeSeesEverythingAndAcksNothing) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kPromiscuousMode, 1), Status::kSuccess);
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kRxOnWhenIdle, 1), Status::kSuccess);
  f.radio.Inject(DataFrame(0x1111, MacAddress::Short(0x0005), MacAddress::Short(0x0009), 1, true));
  f.scheduler.RunFor(Milliseconds(5));
  ASSERT_EQ(f.upper.received.size(), 1u);
  EXPECT_EQ(f.upper.received[0].indication.dstPanId, 0x1111);
  EXPECT_TRUE(f.radio.sent.empty());
}

TEST(MacRx, CorruptAndMalformedFramesAreCountedAndDropped) {
  Fixture f;
  ASSERT_EQ(f.mac.MlmeSet(PibAttribute::kRxOnWhenIdle, 1), Status::kSuccess);
  std::vector<uint8_t> frame = DataFrame(kPan, MacAddress::Short(0x0001), MacAddress::Short(0x0009), 1, true);
  frame[9] ^= 0x10;  // a bit error
  f.radio.Inject(frame);
  std::vector<uint8_t> reserved = Hex("41 04 01 cd ab");  // reserved addressing mode
  const uint16_t fcs = Crc16Itu(reserved.data(), reserved.size());
  reserved.push_back(static_cast<uint8_t>(fcs));
  reserved.push_back(static_cast<uint8_t>(fcs >> 8));
  f.radio.Inject(reserved);
  f.scheduler.RunFor(Milliseconds(5));
  EXPECT_EQ(f.mac.Counters().rxFcsErrors, 1u);
  EXPECT_EQ(f.mac.Counters().rxMalformed, 1u);
  EXPECT_TRUE(f.upper.received.empty());
  EXPECT_TRUE(f.radio.sent.empty());
}

TEST(MacPib, DefaultsAndRangesOfTable86) {
  Fixture f;
  uint32_t value = 0;
  EXPECT_EQ(f.mac.MlmeGet(PibAttribute::kAckWaitDuration, value), Status::kSuccess);
  EXPECT_EQ(value, 54u);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kAckWaitDuration, 60), Status::kReadOnly);
  EXPECT_EQ(f.mac.MlmeGet(PibAttribute::kMaxFrameTotalWaitTime, value), Status::kSuccess);
  EXPECT_EQ(value, 1986u);  // (8 + 16 + 31 * 2) * 20 + 266 symbols with the defaults
  const MacPib defaults;
  EXPECT_EQ(defaults.minBe, 3);
  EXPECT_EQ(defaults.maxBe, 5);
  EXPECT_EQ(defaults.maxCsmaBackoffs, 4);
  EXPECT_EQ(defaults.maxFrameRetries, 3);
  EXPECT_EQ(defaults.responseWaitTime, 32);
  EXPECT_EQ(defaults.transactionPersistenceTime, 0x01f4);
  EXPECT_EQ(defaults.ResponseWaitUs(), 32 * 960 * 16);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMaxBe, 9), Status::kInvalidParameter);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMaxBe, 2), Status::kInvalidParameter);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMinBe, 6), Status::kInvalidParameter);  // above macMaxBE
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMaxCsmaBackoffs, 6), Status::kInvalidParameter);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMaxFrameRetries, 8), Status::kInvalidParameter);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kResponseWaitTime, 1), Status::kInvalidParameter);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kBeaconOrder, 16), Status::kInvalidParameter);  // 0..15 (Table 86)
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kBeaconOrder, 15), Status::kSuccess);
  EXPECT_EQ(f.mac.MlmeSet(PibAttribute::kMaxFrameRetries, 7), Status::kSuccess);
  EXPECT_EQ(f.mac.Pib().maxFrameRetries, 7);
  EXPECT_STREQ(StatusToString(Status::kTransactionExpired), "TRANSACTION_EXPIRED");
  EXPECT_EQ(static_cast<int>(Status::kNoAck), 0xe9);
}

TEST(MacTx, RequestsThatCannotBeSentAreRefusedAtOnce) {
  Fixture f;
  uint8_t big[120] = {};
  EXPECT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(big, sizeof(big)), 1)), Status::kFrameTooLong);
  f.radio.ccaDefault = false;  // hold the queue
  for (uint8_t i = 0; i < kTxQueueCapacity + 1; ++i) {
    ASSERT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 4), i)), Status::kSuccess);
  }
  EXPECT_EQ(f.mac.McpsDataRequest(DataTo(0x0000, ByteView(kMsdu, 4), 99)), Status::kTransactionOverflow);
  EXPECT_EQ(f.mac.Counters().txQueueOverflows, 1u);
  McpsDataRequest indirect = DataTo(0x0002, ByteView(kMsdu, 4), 1);
  indirect.indirect = true;
  EXPECT_EQ(f.mac.McpsDataRequest(indirect), Status::kInvalidParameter);  // not a coordinator
}

}  // namespace
}  // namespace bsn::mac::test
