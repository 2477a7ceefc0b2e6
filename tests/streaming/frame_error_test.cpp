// Medium frame error injection (the benchmarks' per-link frame error rate):
// the rate is what it says, it reaches the receiver as an FCS failure, a
// per-link rate overrides the default, and 0 leaves a run unchanged.
#include <gtest/gtest.h>

#include "bsn/mac/frame.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::mac {
namespace {

struct Listener : phy::RadioObserver {
  uint32_t good = 0, bad = 0;
  void HandleTxDone(Error, TimeUs) override {}
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    Frame frame;
    if (ParseFrame(ByteView(aFrame.psdu, aFrame.length), frame) == Error::kNone) ++good;
    else ++bad;
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
};

struct Link {
  explicit Link(uint64_t aSeed) : scheduler(aSeed), medium(scheduler, aSeed) {
    for (auto* radio : {&tx, &rxA, &rxB}) {
      (void)radio->SetChannel(15);
      (void)radio->Receive();
    }
    rxA.SetObserver(&a);
    rxB.SetObserver(&b);
    tx.SetObserver(&sink);
    medium.SetLinkPathLoss(tx.NodeId(), rxA.NodeId(), 60);
    medium.SetLinkPathLoss(tx.NodeId(), rxB.NodeId(), 60);
    medium.SetLinkPathLoss(rxA.NodeId(), rxB.NodeId(), 60);
  }
  void Send(int aFrames) {
    Frame frame;
    frame.dst = MacAddress::Short(1);
    frame.dstPanId = 7;
    frame.panIdCompression = true;
    frame.src = MacAddress::Short(2);
    uint8_t payload[40] = {};
    frame.payload = ByteView(payload, sizeof(payload));
    uint8_t psdu[127];
    ByteWriter writer(psdu, sizeof(psdu));
    ASSERT_EQ(WriteFrame(frame, writer), Error::kNone);
    for (int i = 0; i < aFrames; ++i) {
      ASSERT_EQ(tx.Transmit(psdu, static_cast<uint8_t>(writer.Length())), Error::kNone);
      scheduler.RunFor(3000);
    }
  }
  VirtualScheduler scheduler;
  phy::Medium medium;
  phy::SimRadio tx{medium, phy::Position{0, 0, 0}};
  phy::SimRadio rxA{medium, phy::Position{1, 0, 0}};
  phy::SimRadio rxB{medium, phy::Position{0, 1, 0}};
  Listener a, b, sink;
};

TEST(FrameErrorRate, LossIsAtTheRateAndSeenAsBadFcs) {
  Link link(3);
  link.medium.SetFrameErrorRate(0.1);
  link.Send(4000);
  for (const Listener* l : {&link.a, &link.b}) {
    EXPECT_EQ(l->good + l->bad, 4000u);  // every frame still arrives, the damaged ones fail their FCS
    // 400 expected; 5 sigma of a binomial(4000, 0.1) is 95.
    EXPECT_NEAR(static_cast<double>(l->bad), 400.0, 95.0);
  }
  EXPECT_EQ(link.medium.Counters().injectedFrameErrors, static_cast<uint64_t>(link.a.bad + link.b.bad));
}

TEST(FrameErrorRate, PerLinkRateOverridesTheDefault) {
  Link link(4);
  link.medium.SetFrameErrorRate(0.0);
  link.medium.SetLinkFrameErrorRate(link.rxA.NodeId(), link.tx.NodeId(), 0.5);  // either order names the link
  link.Send(1000);
  EXPECT_NEAR(static_cast<double>(link.a.bad), 500.0, 80.0);
  EXPECT_EQ(link.b.bad, 0u);
  EXPECT_DOUBLE_EQ(link.medium.FrameErrorRate(link.tx.NodeId(), link.rxA.NodeId()), 0.5);
  EXPECT_DOUBLE_EQ(link.medium.FrameErrorRate(link.tx.NodeId(), link.rxB.NodeId()), 0.0);
}

TEST(FrameErrorRate, ZeroRateDrawsNothing) {
  Link plain(9);
  plain.Send(500);
  Link zero(9);
  zero.medium.SetFrameErrorRate(0.0);
  zero.Send(500);
  EXPECT_EQ(plain.a.bad, 0u);
  EXPECT_EQ(zero.a.bad, 0u);
  EXPECT_EQ(zero.medium.Counters().injectedFrameErrors, 0u);
}

}  // namespace
}  // namespace bsn::mac
