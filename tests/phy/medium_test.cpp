// The simulated Medium and SimRadio against the Radio contract and the
// channel rules: timing, argument checks, capture, collisions, adjacent
// channel rejection, half duplex, sensitivity, CCA/ED, interference,
// measured vs analytical PER, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "bsn/phy/error_model.hpp"
#include "bsn/phy/trace_hasher.hpp"
#include "bsn/phy/wifi_interferer.hpp"
#include "phy_test_util.hpp"

namespace bsn::phy {
namespace {

using test::MakeFrame;
using test::OutcomeLog;
using test::Recorder;

class MediumTest : public ::testing::Test {
 protected:
  MediumTest() { medium.AddObserver(&log); }

  // A radio with its own recorder, receiver on.
  SimRadio& AddRadio(const Position& aPosition = {}, const SimRadioConfig& aConfig = {}) {
    radios.push_back(std::make_unique<SimRadio>(medium, aPosition, aConfig));
    recorders.push_back(std::make_unique<Recorder>(scheduler));
    radios.back()->SetObserver(recorders.back().get());
    EXPECT_EQ(radios.back()->Receive(), Error::kNone);
    return *radios.back();
  }
  Recorder& Rec(const SimRadio& aRadio) {
    for (size_t i = 0; i < radios.size(); ++i) {
      if (radios[i].get() == &aRadio) return *recorders[i];
    }
    return *recorders.front();
  }
  // Fixes the power received at aRx from aTx (tx power 0 dBm).
  void SetRxPower(const SimRadio& aTx, const SimRadio& aRx, double aDbm) {
    medium.SetLinkPathLoss(aTx.NodeId(), aRx.NodeId(), -aDbm);
  }
  void Send(SimRadio& aRadio, uint8_t aSequence, size_t aPayload) {
    const std::vector<uint8_t> psdu = MakeFrame(aSequence, aPayload);
    ASSERT_EQ(aRadio.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
  }

  VirtualScheduler scheduler{1};
  Medium medium{scheduler, 1};
  OutcomeLog log;
  std::vector<std::unique_ptr<SimRadio>> radios;
  std::vector<std::unique_ptr<Recorder>> recorders;
};

TEST_F(MediumTest, InvalidArgumentsAreRefused) {
  SimRadio& radio = AddRadio();
  uint8_t psdu[128] = {};
  EXPECT_EQ(radio.Transmit(psdu, 0), Error::kInvalidArgs);
  EXPECT_EQ(radio.Transmit(psdu, 128), Error::kInvalidArgs);
  EXPECT_EQ(radio.Transmit(nullptr, 10), Error::kInvalidArgs);
  EXPECT_EQ(radio.SetChannel(27), Error::kInvalidArgs);
  EXPECT_EQ(radio.SetChannel(10), Error::kInvalidArgs);
  EXPECT_EQ(radio.GetChannel(), 11);
  EXPECT_EQ(radio.SetChannel(26), Error::kNone);
  EXPECT_EQ(radio.SetTxPower(11), Error::kInvalidArgs);
  EXPECT_EQ(radio.SetTxPower(-31), Error::kInvalidArgs);
  EXPECT_EQ(radio.EnergyDetect(100), Error::kInvalidArgs);
  EXPECT_EQ(medium.Counters().framesSent, 0u);
}

TEST_F(MediumTest, SecondOperationWhileBusyIsRefused) {
  SimRadio& radio = AddRadio();
  const std::vector<uint8_t> psdu = MakeFrame(1, 10);
  ASSERT_EQ(radio.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
  EXPECT_EQ(radio.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kBusy);
  EXPECT_EQ(radio.Cca(), Error::kBusy);
  EXPECT_EQ(radio.EnergyDetect(128), Error::kBusy);
  EXPECT_EQ(radio.Receive(), Error::kInvalidState);
  EXPECT_FALSE(radio.IsReceiving());
  scheduler.RunAll();
  EXPECT_TRUE(radio.IsReceiving());  // receiver back on after TxDone, as before
  EXPECT_EQ(radio.Cca(), Error::kNone);
}

TEST_F(MediumTest, AirtimeAndSfdTimestampFollowOqpskTiming) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({2, 0, 0});
  SetRxPower(tx, rx, -60);
  scheduler.RunUntil(1000);
  Send(tx, 7, 30);  // PSDU 41 octets
  scheduler.RunAll();
  // SHR starts one turnaround (12 symbols = 192 µs) after the call; SFD ends
  // 5 octets (160 µs) later; the frame is (6 + 41) * 32 µs long.
  ASSERT_EQ(Rec(tx).txStatus.size(), 1u);
  EXPECT_EQ(Rec(tx).txStatus[0], Error::kNone);
  EXPECT_EQ(Rec(tx).txSfd[0], 1000 + 192 + 160);
  EXPECT_EQ(Rec(tx).txAt[0], 1000 + 192 + 47 * 32);
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  const test::ReceivedFrame& frame = Rec(rx).frames[0];
  EXPECT_EQ(frame.sfdTime, 1000 + 192 + 160);
  EXPECT_EQ(frame.at, 1000 + 192 + 47 * 32);
  EXPECT_EQ(frame.psdu, MakeFrame(7, 30));
  EXPECT_TRUE(frame.FcsOk());
  EXPECT_EQ(frame.rssiDbm, -60);
  EXPECT_EQ(frame.lqi, 255);
  EXPECT_EQ(frame.channel, 11);
  EXPECT_EQ(FrameAirtimeUs(127), 133 * 32);
}

TEST_F(MediumTest, StrongerLaterFrameCorruptsTheLockedOneAndIsNotReceived) {
  SimRadio& rx = AddRadio({0, 0, 0});
  SimRadio& wanted = AddRadio({1, 0, 0});
  SimRadio& strong = AddRadio({2, 0, 0});
  SetRxPower(wanted, rx, -70);
  SetRxPower(strong, rx, -50);
  SetRxPower(wanted, strong, -200);  // the two senders cannot hear each other
  Send(wanted, 1, 60);
  scheduler.RunFor(700);  // wanted's SHR began at 192 µs; its PSDU is on air
  Send(strong, 2, 20);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_EQ(Rec(rx).frames[0].psdu.size(), MakeFrame(1, 60).size());
  EXPECT_FALSE(Rec(rx).frames[0].FcsOk());
  EXPECT_EQ(log.For(rx.NodeId(), strong.NodeId()), std::vector<RxOutcome>{RxOutcome::kReceiverBusy});
  EXPECT_GE(medium.Counters().deliveredCorrupt, 1u);
}

TEST_F(MediumTest, MuchWeakerOverlappingFrameDoesNotBreakAStrongOne) {
  SimRadio& rx = AddRadio({0, 0, 0});
  SimRadio& wanted = AddRadio({1, 0, 0});
  SimRadio& weak = AddRadio({2, 0, 0});
  SetRxPower(wanted, rx, -70);
  SetRxPower(weak, rx, -95);  // 25 dB under: SINR stays ~24 dB
  SetRxPower(wanted, weak, -200);
  Send(wanted, 1, 100);
  scheduler.RunFor(600);
  Send(weak, 2, 40);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_TRUE(Rec(rx).frames[0].FcsOk());
  EXPECT_EQ(Rec(rx).frames[0].psdu, MakeFrame(1, 100));
  EXPECT_EQ(log.For(rx.NodeId(), weak.NodeId()), std::vector<RxOutcome>{RxOutcome::kReceiverBusy});
}

TEST_F(MediumTest, StrongerFrameThatStartsFirstIsCaptured) {
  SimRadio& rx = AddRadio({0, 0, 0});
  SimRadio& strong = AddRadio({1, 0, 0});
  SimRadio& weaker = AddRadio({2, 0, 0});
  SetRxPower(strong, rx, -60);
  SetRxPower(weaker, rx, -75);  // 15 dB under
  SetRxPower(strong, weaker, -200);
  Send(strong, 1, 50);
  scheduler.RunFor(400);
  Send(weaker, 2, 50);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_TRUE(Rec(rx).frames[0].FcsOk());
  EXPECT_EQ(Rec(rx).frames[0].psdu[2], 1);  // sequence number of the strong frame
}

TEST(MediumChannelTest, AdjacentChannelRejectionProtectsTheWantedFrame) {
  // Wanted at -80 dBm on channel 15; an interferer 20 dB stronger.
  auto runWith = [](uint8_t aInterfererChannel, const MediumConfig& aConfig) {
    VirtualScheduler scheduler(3);
    Medium medium(scheduler, 3, aConfig);
    SimRadioConfig config;
    config.channel = 15;
    SimRadio rx(medium, {0, 0, 0}, config);
    SimRadio wanted(medium, {1, 0, 0}, config);
    config.channel = aInterfererChannel;
    SimRadio interferer(medium, {2, 0, 0}, config);
    Recorder recorder(scheduler);
    rx.SetObserver(&recorder);
    EXPECT_EQ(rx.Receive(), Error::kNone);
    medium.SetLinkPathLoss(wanted.NodeId(), rx.NodeId(), 80);
    medium.SetLinkPathLoss(interferer.NodeId(), rx.NodeId(), 60);
    const std::vector<uint8_t> psdu = MakeFrame(1, 100);
    const std::vector<uint8_t> noise = MakeFrame(2, 100);
    EXPECT_EQ(wanted.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
    scheduler.RunFor(300);
    EXPECT_EQ(interferer.Transmit(noise.data(), static_cast<uint8_t>(noise.size())), Error::kNone);
    scheduler.RunAll();
    return recorder.frames.size() == 1 && recorder.frames[0].FcsOk();
  };
  const MediumConfig typical;
  const MediumConfig minimum{ChannelRejection::StandardMinimum()};
  EXPECT_FALSE(runWith(15, typical));   // co-channel, 20 dB stronger: destroyed
  EXPECT_TRUE(runWith(16, typical));    // +5 MHz, 30 dB rejection: SINR ~10 dB
  EXPECT_FALSE(runWith(16, minimum));   // a receiver with the standard's 0 dB at +-5 MHz
  EXPECT_TRUE(runWith(17, minimum));    // +-10 MHz, the standard's 30 dB
  EXPECT_TRUE(runWith(14, typical));    // -5 MHz likewise
  EXPECT_DOUBLE_EQ(typical.rejection.For(11, 26), typical.rejection.farDb);
}

TEST_F(MediumTest, HalfDuplexRadioDoesNotReceiveWhileTransmitting) {
  SimRadio& a = AddRadio({0, 0, 0});
  SimRadio& b = AddRadio({1, 0, 0});
  SetRxPower(a, b, -60);
  Send(a, 1, 100);  // A on air 192 .. 192 + 107*32 µs
  scheduler.RunFor(1000);
  Send(b, 2, 20);  // B gives up the frame it was receiving and transmits
  scheduler.RunAll();
  EXPECT_TRUE(Rec(a).frames.empty());
  EXPECT_TRUE(Rec(b).frames.empty());
  EXPECT_EQ(log.For(a.NodeId(), b.NodeId()), std::vector<RxOutcome>{RxOutcome::kHalfDuplex});
  EXPECT_EQ(log.For(b.NodeId(), a.NodeId()), std::vector<RxOutcome>{RxOutcome::kAborted});
}

TEST_F(MediumTest, SensitivityDecidesWhetherAFrameIsHeard) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  ASSERT_DOUBLE_EQ(rx.Config().sensitivityDbm, -103.0);
  SetRxPower(tx, rx, -104);
  Send(tx, 1, 10);
  scheduler.RunAll();
  EXPECT_TRUE(Rec(rx).frames.empty());
  EXPECT_EQ(log.For(rx.NodeId(), tx.NodeId()), std::vector<RxOutcome>{RxOutcome::kBelowSensitivity});
  SetRxPower(tx, rx, -90);
  Send(tx, 2, 10);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_TRUE(Rec(rx).frames[0].FcsOk());
}

TEST_F(MediumTest, SleepingReceiverHearsNothing) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  ASSERT_EQ(rx.Sleep(), Error::kNone);
  Send(tx, 1, 10);
  scheduler.RunAll();
  EXPECT_TRUE(Rec(rx).frames.empty());
  EXPECT_EQ(log.For(rx.NodeId(), tx.NodeId()), std::vector<RxOutcome>{RxOutcome::kReceiverOff});
}

TEST_F(MediumTest, SleepAbortsATransmissionAndTruncatesItAtReceivers) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  SetRxPower(tx, rx, -60);
  Send(tx, 1, 100);
  scheduler.RunFor(800);
  ASSERT_EQ(tx.Sleep(), Error::kNone);
  scheduler.RunAll();
  EXPECT_EQ(Rec(tx).txStatus, std::vector<Error>{Error::kAbort});
  EXPECT_TRUE(Rec(rx).frames.empty());
  EXPECT_EQ(log.For(rx.NodeId(), tx.NodeId()), std::vector<RxOutcome>{RxOutcome::kTruncated});
}

TEST_F(MediumTest, CcaIsBusyDuringATransmissionAndClearOtherwise) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  SetRxPower(tx, rx, -60);
  ASSERT_EQ(rx.Cca(), Error::kNone);
  scheduler.RunAll();
  Send(tx, 1, 100);
  scheduler.RunFor(1000);
  const TimeUs ccaStart = scheduler.Now();
  ASSERT_EQ(rx.Cca(), Error::kNone);
  scheduler.RunFor(200);
  ASSERT_EQ(Rec(rx).cca.size(), 2u);
  EXPECT_TRUE(Rec(rx).cca[0]);
  EXPECT_FALSE(Rec(rx).cca[1]);
  EXPECT_EQ(Rec(rx).ccaAt[1], ccaStart + kCcaDurationUs);  // 8 symbols
  scheduler.RunAll();
  // A frame under the -75 dBm threshold leaves the channel clear.
  SetRxPower(tx, rx, -85);
  Send(tx, 2, 100);
  scheduler.RunFor(1000);
  ASSERT_EQ(rx.Cca(), Error::kNone);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).cca.size(), 3u);
  EXPECT_TRUE(Rec(rx).cca[2]);
}

TEST_F(MediumTest, EnergyDetectReportsThePeakPower) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  SetRxPower(tx, rx, -62);
  ASSERT_EQ(rx.EnergyDetect(5000), Error::kNone);  // the frame starts inside the window
  Send(tx, 1, 50);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).ed.size(), 1u);
  EXPECT_EQ(Rec(rx).ed[0], -62);
  ASSERT_EQ(rx.EnergyDetect(128), Error::kNone);
  scheduler.RunAll();
  EXPECT_EQ(Rec(rx).ed[1], static_cast<int8_t>(std::lround(rx.NoiseFloorDbm())));
}

TEST_F(MediumTest, MovingARadioChangesWhatItHears) {
  medium.SetPropagationModel(std::make_unique<FreeSpaceModel>());
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({10, 0, 0});
  Send(tx, 1, 10);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  // Friis at 10 m, 2405 MHz: 60.06 dB.
  EXPECT_EQ(Rec(rx).frames[0].rssiDbm, -60);
  rx.SetPosition({0, 0, 3000});  // 3 km: ~109.6 dB, under the sensitivity
  Send(tx, 2, 10);
  scheduler.RunAll();
  EXPECT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_NEAR(medium.PathLossDb(tx.NodeId(), rx.NodeId(), 11), 109.6, 0.1);
}

TEST_F(MediumTest, NoiseFloorCanBeSetDirectly) {
  SimRadioConfig config;
  config.noiseFloorDbm = -107.0;
  SimRadio& radio = AddRadio({}, config);
  EXPECT_DOUBLE_EQ(radio.NoiseFloorDbm(), -107.0);
  SimRadio& thermal = AddRadio();
  EXPECT_NEAR(thermal.NoiseFloorDbm(), -100.99, 0.01);  // kTB over 2 MHz + 10 dB NF
}

TEST_F(MediumTest, ChannelChangeInterruptsOperations) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  SetRxPower(tx, rx, -60);
  Send(tx, 1, 100);
  scheduler.RunFor(500);
  ASSERT_EQ(tx.SetChannel(12), Error::kNone);
  EXPECT_EQ(Rec(tx).txStatus, std::vector<Error>{Error::kAbort});
  ASSERT_EQ(rx.Cca(), Error::kNone);
  ASSERT_EQ(rx.SetChannel(13), Error::kNone);
  EXPECT_EQ(Rec(rx).cca, std::vector<bool>{false});
  EXPECT_EQ(rx.SetChannel(13), Error::kNone);  // same channel: nothing to interrupt
  scheduler.RunAll();
  EXPECT_TRUE(Rec(rx).frames.empty());
  EXPECT_EQ(Rec(tx).txStatus.size(), 1u);
  EXPECT_EQ(Rec(rx).cca.size(), 1u);
  // The receiver on its new channel hears a frame sent there.
  ASSERT_EQ(tx.SetChannel(13), Error::kNone);
  Send(tx, 2, 10);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_EQ(Rec(rx).frames[0].channel, 13);
}

TEST_F(MediumTest, AckFromRxDoneGoesOutOneTurnaroundAfterTheFrame) {
  SimRadio& a = AddRadio({0, 0, 0});
  SimRadio& b = AddRadio({1, 0, 0});
  SetRxPower(a, b, -60);
  // b answers every frame from inside HandleRxDone, as a MAC sends an ACK.
  struct Acker : Recorder {
    Acker(Scheduler& aScheduler, SimRadio& aRadio) : Recorder(aScheduler), radio(aRadio) {}
    void HandleRxDone(const RxFrame& aFrame) override {
      Recorder::HandleRxDone(aFrame);
      const std::vector<uint8_t> ack = MakeFrame(aFrame.psdu[2], 0);
      EXPECT_EQ(radio.Transmit(ack.data(), static_cast<uint8_t>(ack.size())), Error::kNone);
    }
    SimRadio& radio;
  } acker(scheduler, b);
  b.SetObserver(&acker);
  Send(a, 9, 40);
  scheduler.RunAll();
  const TimeUs frameEnd = 192 + FrameAirtimeUs(51);
  ASSERT_EQ(acker.frames.size(), 1u);
  EXPECT_EQ(acker.frames[0].at, frameEnd);
  ASSERT_EQ(Rec(a).frames.size(), 1u);
  EXPECT_EQ(Rec(a).frames[0].sfdTime, frameEnd + kTurnaroundUs + 160);
  EXPECT_TRUE(Rec(a).frames[0].FcsOk());
}

TEST_F(MediumTest, LqiAndRssiGrowWithSignalStrength) {
  SimRadio& tx = AddRadio({0, 0, 0});
  SimRadio& rx = AddRadio({1, 0, 0});
  int previousLqi = -1;
  int previousRssi = -128;
  for (double dbm : {-101.0, -99.0, -96.0, -92.0, -88.0, -80.0}) {
    SetRxPower(tx, rx, dbm);
    Send(tx, 1, 5);
    scheduler.RunAll();
    ASSERT_FALSE(Rec(rx).frames.empty());
    const test::ReceivedFrame& frame = Rec(rx).frames.back();
    EXPECT_GT(frame.lqi, previousLqi) << dbm;
    EXPECT_GE(frame.rssiDbm, previousRssi) << dbm;
    previousLqi = frame.lqi;
    previousRssi = frame.rssiDbm;
  }
  EXPECT_EQ(previousLqi, 255);
}

TEST_F(MediumTest, DestroyingRadiosAndSourcesMidAirIsSafe) {
  SimRadio& rx = AddRadio({0, 0, 0});
  auto doomed = std::make_unique<SimRadio>(medium, Position{1, 0, 0});
  medium.SetLinkPathLoss(doomed->NodeId(), rx.NodeId(), 60);
  const std::vector<uint8_t> psdu = MakeFrame(1, 80);
  ASSERT_EQ(doomed->Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
  auto wifi = std::make_unique<WifiInterferer>(medium, WifiInterfererConfig{}, 1);
  wifi->Start();
  scheduler.RunFor(1000);
  doomed.reset();
  wifi.reset();
  scheduler.RunAll();
  EXPECT_TRUE(Rec(rx).frames.empty());
  EXPECT_EQ(medium.Counters().missed[static_cast<size_t>(RxOutcome::kTruncated)], 1u);
  // The medium keeps working for the radios that remain.
  SimRadio& tx = AddRadio({2, 0, 0});
  SetRxPower(tx, rx, -60);
  Send(tx, 2, 10);
  scheduler.RunAll();
  ASSERT_EQ(Rec(rx).frames.size(), 1u);
  EXPECT_TRUE(Rec(rx).frames[0].FcsOk());
}

// Measured PER over many frames at a fixed SINR against the analytical PER:
// within 4.5 standard deviations of a binomial with that probability.
// One link at a fixed SINR over a -100 dBm noise floor, receiver on.
struct FixedSinrLink {
  FixedSinrLink(double aSinrDb, uint64_t aSeed, const SimRadioConfig& aConfig)
      : scheduler(aSeed), medium(scheduler, aSeed), tx(medium, {0, 0, 0}, aConfig), rx(medium, {1, 0, 0}, aConfig),
        recorder(scheduler) {
    rx.SetObserver(&recorder);
    EXPECT_EQ(rx.Receive(), Error::kNone);
    medium.SetLinkPathLoss(tx.NodeId(), rx.NodeId(), 100.0 - aSinrDb);  // rx power = -100 + SINR dBm
  }
  static SimRadioConfig Config() {
    SimRadioConfig config;
    config.noiseFloorDbm = -100.0;
    return config;
  }
  VirtualScheduler scheduler;
  Medium medium;
  SimRadio tx;
  SimRadio rx;
  Recorder recorder;
};

void ExpectMeasuredPerMatches(double aSinrDb, size_t aPayload, int aFrames, uint64_t aSeed) {
  FixedSinrLink link(aSinrDb, aSeed, FixedSinrLink::Config());
  VirtualScheduler& scheduler = link.scheduler;
  SimRadio& tx = link.tx;
  Recorder& recorder = link.recorder;
  for (int i = 0; i < aFrames; ++i) {
    const std::vector<uint8_t> psdu = MakeFrame(static_cast<uint8_t>(i), aPayload);
    ASSERT_EQ(tx.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
    scheduler.RunAll();
  }
  int good = 0;
  for (const test::ReceivedFrame& frame : recorder.frames) good += frame.FcsOk() ? 1 : 0;
  ASSERT_EQ(recorder.frames.size(), static_cast<size_t>(aFrames));  // all detected (SINR above -2 dB)
  const double measured = 1.0 - static_cast<double>(good) / aFrames;
  const double expected = PacketErrorRate(aSinrDb, static_cast<uint16_t>(aPayload + 11));
  const double sigma = std::sqrt(expected * (1.0 - expected) / aFrames);
  EXPECT_NEAR(measured, expected, 4.5 * sigma) << "SINR " << aSinrDb << " dB, PSDU " << aPayload + 11;
  EXPECT_GT(sigma, 0.0);
}

// Dense errors (a strong interferer's SINR): the Medium draws bit errors up
// to the first one only (the FCS fails on it). The delivered PSDU differs
// from the sent one in exactly that bit, which is the trace's bitErrors, and
// its position is geometric with the Annex E BER: the first error is bit 0
// with probability BER, and, when it is not, bit 1 with probability BER
// again (each within a binomial 4.5 sigma).
void ExpectFirstBitErrorMatchesTheBer(double aSinrDb, size_t aPayload, int aFrames, uint64_t aSeed) {
  SimRadioConfig config = FixedSinrLink::Config();
  config.minShrSinrDb = -30.0;  // lock on anyway, to sample the errors
  config.sensitivityDbm = -130.0;
  FixedSinrLink link(aSinrDb, aSeed, config);
  OutcomeLog log;
  link.medium.AddObserver(&log);
  VirtualScheduler& scheduler = link.scheduler;
  SimRadio& tx = link.tx;
  Recorder& recorder = link.recorder;
  int firstAtBit0 = 0;
  int firstAfterBit0 = 0;
  int firstAtBit1 = 0;
  for (int i = 0; i < aFrames; ++i) {
    const std::vector<uint8_t> psdu = MakeFrame(static_cast<uint8_t>(i), aPayload);
    ASSERT_EQ(tx.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())), Error::kNone);
    scheduler.RunAll();
    ASSERT_EQ(recorder.frames.size(), static_cast<size_t>(i + 1));
    const std::vector<uint8_t>& got = recorder.frames.back().psdu;
    ASSERT_EQ(got.size(), psdu.size());
    int frameFlips = 0;
    int firstBit = -1;
    for (size_t octet = 0; octet < psdu.size(); ++octet) {
      const unsigned diff = got[octet] ^ psdu[octet];
      frameFlips += __builtin_popcount(diff);
      if (diff != 0 && firstBit < 0) firstBit = static_cast<int>(octet) * 8 + __builtin_ctz(diff);  // LSB first
    }
    ASSERT_FALSE(log.outcomes.empty());
    EXPECT_EQ(log.outcomes.back().bitErrors, frameFlips);
    EXPECT_LE(frameFlips, 1);
    firstAtBit0 += firstBit == 0 ? 1 : 0;
    if (firstBit != 0) {
      ++firstAfterBit0;
      firstAtBit1 += firstBit == 1 ? 1 : 0;
    }
  }
  const double ber = OqpskBitErrorRateDb(aSinrDb);
  ASSERT_GE(ber, 0.02);
  const double sigma0 = std::sqrt(ber * (1.0 - ber) / aFrames);
  EXPECT_NEAR(static_cast<double>(firstAtBit0) / aFrames, ber, 4.5 * sigma0) << "SINR " << aSinrDb << " dB";
  ASSERT_GT(firstAfterBit0, 0);
  const double sigma1 = std::sqrt(ber * (1.0 - ber) / firstAfterBit0);
  EXPECT_NEAR(static_cast<double>(firstAtBit1) / firstAfterBit0, ber, 4.5 * sigma1) << "SINR " << aSinrDb << " dB";
}

TEST(MediumPerTest, DenseBitErrorsStopAtTheFirstWhosePlaceFollowsTheBer) {
  ExpectFirstBitErrorMatchesTheBer(-5.0, 20, 3000, 21);   // BER ~ 0.05
  ExpectFirstBitErrorMatchesTheBer(-9.0, 57, 1500, 22);   // BER ~ 0.2
  ExpectFirstBitErrorMatchesTheBer(-25.0, 10, 800, 23);   // BER clamped at 0.5
}

TEST(MediumPerTest, MeasuredPerMatchesAnalyticalAtMidSinr) {
  ExpectMeasuredPerMatches(-0.5, 20, 4000, 11);  // PER ~ 0.11
  ExpectMeasuredPerMatches(-1.5, 40, 3000, 12);  // PER ~ 0.6
  ExpectMeasuredPerMatches(0.5, 116, 3000, 13);  // PER ~ 0.05, near-maximal frame
}

TEST_F(MediumTest, WifiBurstsOnAnOverlappingChannelDestroyFrames) {
  // Receiver on channel 17 (2435 MHz) inside Wi-Fi channel 6 (2427-2447 MHz);
  // continuous bursts put 15 - 85 - 10 = -80 dBm in band over a -85 dBm frame.
  SimRadioConfig config;
  config.channel = 17;
  SimRadio& tx = AddRadio({0, 0, 0}, config);
  SimRadio& rx = AddRadio({1, 0, 0}, config);
  SetRxPower(tx, rx, -85);
  WifiInterfererConfig wifi;
  wifi.dutyCycle = 1.0;
  wifi.powerDbm = 15.0;
  WifiInterferer interferer(medium, wifi, 5);
  medium.SetLinkPathLoss(interferer.NodeId(), rx.NodeId(), 85.0);
  EXPECT_NEAR(WifiInterferer::InBandFraction(2437.0, 20.0, 17), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(WifiInterferer::InBandFraction(2437.0, 20.0, 26), 0.0);
  interferer.Start();
  scheduler.RunFor(100);
  for (int i = 0; i < 20; ++i) {
    Send(tx, static_cast<uint8_t>(i), 20);
    scheduler.RunFor(3000);
  }
  int good = 0;
  for (const test::ReceivedFrame& frame : Rec(rx).frames) good += frame.FcsOk() ? 1 : 0;
  EXPECT_EQ(good, 0);

  // The same on channel 26 (2480 MHz), outside the Wi-Fi channel: all clean.
  ASSERT_EQ(tx.SetChannel(26), Error::kNone);
  ASSERT_EQ(rx.SetChannel(26), Error::kNone);
  Rec(rx).frames.clear();
  for (int i = 0; i < 20; ++i) {
    Send(tx, static_cast<uint8_t>(i), 20);
    scheduler.RunFor(3000);
  }
  good = 0;
  for (const test::ReceivedFrame& frame : Rec(rx).frames) good += frame.FcsOk() ? 1 : 0;
  EXPECT_EQ(good, 20);
  interferer.Stop();
}

TEST_F(MediumTest, WifiDutyCycleIsHonoured) {
  WifiInterfererConfig wifi;
  wifi.dutyCycle = 0.3;
  wifi.burstUs = 1000;
  WifiInterferer interferer(medium, wifi, 9);
  interferer.Start();
  scheduler.RunFor(Seconds(20));
  interferer.Stop();
  const double onTime = static_cast<double>(interferer.Bursts()) * wifi.burstUs;
  EXPECT_NEAR(onTime / static_cast<double>(Seconds(20)), 0.3, 0.02);
}

// A busy little network: four radios at mid range with shadowing,
// transmitting at random times so frames collide and bit errors occur.
// An observer of frame starts only (as the airtime meter and the pcap
// sniffer are): it must never be handed an rx outcome.
class TxStartCounter final : public MediumObserver {
 public:
  void HandleTxStart(const TxTrace& aTx) override { starts += aTx.isFrame ? 1 : 0; }
  void HandleRxOutcome(const RxTrace&) override { ++outcomes; }
  bool ObservesRxOutcomes() const override { return false; }
  uint64_t starts = 0;
  uint64_t outcomes = 0;
};

// aCounters: the Medium's counters at the end. aHash false: no TraceHasher,
// a TxStartCounter instead, so no observer wants rx outcomes.
uint64_t RunScenario(uint64_t aSeed, uint64_t* aCorrupt = nullptr, bool aHash = true,
                     MediumCounters* aCounters = nullptr, TxStartCounter* aTxOnly = nullptr) {
  VirtualScheduler scheduler(aSeed);
  Medium medium(scheduler, aSeed);
  TraceHasher hasher;
  if (aHash) medium.AddObserver(&hasher);
  if (aTxOnly != nullptr) medium.AddObserver(aTxOnly);
  std::vector<std::unique_ptr<SimRadio>> radios;
  const Position positions[] = {{0, 0, 0}, {60, 0, 0}, {0, 70, 0}, {45, 45, 10}};
  for (const Position& position : positions) {
    radios.push_back(std::make_unique<SimRadio>(medium, position));
    EXPECT_EQ(radios.back()->Receive(), Error::kNone);
  }
  Rng timing = scheduler.CreateRng(77);
  for (int i = 0; i < 400; ++i) {
    scheduler.RunFor(static_cast<TimeUs>(timing.Uniform(3000)));
    SimRadio& radio = *radios[timing.Uniform(static_cast<uint32_t>(radios.size()))];
    const std::vector<uint8_t> psdu = MakeFrame(static_cast<uint8_t>(i), 10 + timing.Uniform(80));
    IgnoreError(radio.Transmit(psdu.data(), static_cast<uint8_t>(psdu.size())));
  }
  scheduler.RunAll();
  if (aCorrupt != nullptr) *aCorrupt = medium.Counters().deliveredCorrupt;
  if (aCounters != nullptr) *aCounters = medium.Counters();
  return hasher.Hash();
}

TEST(MediumDeterminismTest, SameSeedSameTraceDifferentSeedDifferentTrace) {
  uint64_t corrupt = 0;
  const uint64_t first = RunScenario(1, &corrupt);
  EXPECT_GT(corrupt, 0u);  // the scenario exercises bit errors, so the seed matters
  EXPECT_EQ(first, RunScenario(1));
  EXPECT_NE(first, RunScenario(2));
}

// Without an observer of rx outcomes the Medium builds no traces (the star
// bench runs so); every outcome is still counted, and the run is the same.
TEST(MediumDeterminismTest, RunWithoutRxTracesCountsTheSameOutcomes) {
  MediumCounters traced;
  MediumCounters untraced;
  TxStartCounter txOnly;
  (void)RunScenario(1, nullptr, true, &traced);
  (void)RunScenario(1, nullptr, false, &untraced, &txOnly);
  EXPECT_EQ(untraced.framesSent, traced.framesSent);
  EXPECT_EQ(untraced.delivered, traced.delivered);
  EXPECT_EQ(untraced.deliveredCorrupt, traced.deliveredCorrupt);
  EXPECT_EQ(untraced.bitErrors, traced.bitErrors);
  uint64_t missed = 0;
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(untraced.missed[i], traced.missed[i]) << RxOutcomeToString(static_cast<RxOutcome>(i));
    missed += untraced.missed[i];
  }
  EXPECT_GT(missed, 0u);  // the scenario has receptions that never lock
  EXPECT_GT(untraced.deliveredCorrupt, 0u);
  EXPECT_EQ(txOnly.starts, untraced.framesSent);
  EXPECT_EQ(txOnly.outcomes, 0u);
}

}  // namespace
}  // namespace bsn::phy
