// A node's crystal clock: local time runs (1 + ppm 1e-6) of true time, and
// timers set in local time fire when local time reaches them, so a node
// sampling every 20 ms of its own time takes its samples at true instants
// that drift from the nominal grid by ppm x elapsed.
#include <gtest/gtest.h>

#include <vector>

#include "bsn/sim/crystal_clock.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {
namespace {

struct Recorder {
  Recorder(Scheduler& aLocal, VirtualScheduler& aTrue)
      : local(aLocal), truth(aTrue), timer(aLocal, &Timer::Member<Recorder, &Recorder::Fire>, this) {}
  void Fire() {
    trueTimes.push_back(truth.Now());
    localTimes.push_back(local.Now());
    if (periodUs > 0) {
      next += periodUs;
      timer.StartAt(next);
    }
  }
  Scheduler& local;
  VirtualScheduler& truth;
  Timer timer;
  TimeUs periodUs = 0;
  TimeUs next = 0;
  std::vector<TimeUs> trueTimes;
  std::vector<TimeUs> localTimes;
};

TEST(CrystalClockTest, FastCrystalFiresEarlyInTrueTime) {
  VirtualScheduler truth(1);
  CrystalClock clock(truth, 40.0);
  Recorder recorder(clock, truth);
  recorder.timer.StartAt(1000000);  // 1 s of local time
  truth.RunUntil(2000000);
  ASSERT_EQ(recorder.trueTimes.size(), 1u);
  // 1 s / (1 + 40e-6) = 999960.0016 us: the first whole microsecond at
  // which local time has reached 1 s.
  EXPECT_EQ(recorder.trueTimes[0], 999960);
  EXPECT_EQ(recorder.localTimes[0], 1000000);
}

TEST(CrystalClockTest, SamplerDriftsByPpmTimesElapsed) {
  for (const double ppm : {40.0, -40.0}) {
    VirtualScheduler truth(1);
    CrystalClock clock(truth, ppm);
    Recorder recorder(clock, truth);
    recorder.periodUs = 20000;  // 50 Hz on the node's own clock
    recorder.next = 20000;
    recorder.timer.StartAt(recorder.next);
    truth.RunUntil(30000000);  // 30 s of true time
    // 1500 x (1 + ppm 1e-6) periods fit: 1500.06 (fast) or 1499.94 (slow).
    ASSERT_EQ(recorder.trueTimes.size(), ppm > 0 ? 1500u : 1499u) << ppm;
    for (size_t i = 0; i < recorder.localTimes.size(); ++i) {
      ASSERT_EQ(recorder.localTimes[i], static_cast<TimeUs>(20000 * (i + 1))) << ppm;  // stamps on the node's grid
    }
    // The last stamp is ahead of (fast) or behind (slow) true time by
    // 40 ppm of the time elapsed: 1.2 ms after 30 s.
    const size_t last = recorder.trueTimes.size() - 1;
    const double error = static_cast<double>(recorder.localTimes[last] - recorder.trueTimes[last]);
    EXPECT_NEAR(error, ppm * 1e-6 * static_cast<double>(recorder.trueTimes[last]), 1.0) << ppm;
    EXPECT_NEAR(ppm > 0 ? error : -error, 1200.0, 2.0) << ppm;
  }
}

TEST(CrystalClockTest, EpochIsPowerOnAndConversionsInvert) {
  VirtualScheduler truth(1);
  truth.RunUntil(5000000);
  CrystalClock clock(truth, -150.0);
  EXPECT_EQ(clock.Now(), 5000000);  // no error accumulated yet at power-on
  EXPECT_EQ(clock.Epoch(), 5000000);
  for (TimeUs local = 5000000; local < 65000000; local += 7777777) {
    const TimeUs t = clock.ToTrue(local);
    EXPECT_GE(clock.ToLocal(t), local);
    EXPECT_LT(clock.ToLocal(t - 1), local);
  }
  // 60 s after power-on a -150 ppm clock is 9 ms behind.
  EXPECT_EQ(clock.ToLocal(65000000), 65000000 - 9000);
}

TEST(CrystalClockTest, StoppedTimerNeverFiresAndOrderIsKept) {
  VirtualScheduler truth(1);
  CrystalClock clock(truth, 100.0);
  std::vector<int> order;
  struct Tagged {
    std::vector<int>* order;
    int tag;
    static void Fire(void* aContext) {
      auto* self = static_cast<Tagged*>(aContext);
      self->order->push_back(self->tag);
    }
  };
  Tagged a{&order, 1}, b{&order, 2}, c{&order, 3};
  Timer ta(clock, &Tagged::Fire, &a), tb(clock, &Tagged::Fire, &b), tc(clock, &Tagged::Fire, &c);
  tb.StartAt(500000);
  ta.StartAt(500000);
  tc.StartAt(400000);
  tc.Stop();
  EXPECT_FALSE(tc.IsRunning());
  {
    Timer gone(clock, &Tagged::Fire, &c);
    gone.StartAt(450000);
  }  // destroyed while running: never fires
  truth.RunUntil(1000000);
  EXPECT_EQ(order, (std::vector<int>{2, 1}));  // same fire time: the order they were started
  EXPECT_FALSE(ta.IsRunning());
}

// The sensors of a node sampled at a local time read the motion at the
// true instant of that local time.
TEST(CrystalClockTest, LocalTimeTruthReadsTheTrueInstant) {
  struct TimeAsAngle final : node::TruthProvider {
    node::TruthState GetTruth(TimeUs aTime) const override {
      node::TruthState state;
      state.angularRateBody = Eigen::Vector3d(static_cast<double>(aTime), 0, 0);
      return state;
    }
  } truthSource;
  VirtualScheduler truth(1);
  CrystalClock clock(truth, 200.0);
  LocalTimeTruth local(truthSource, clock);
  EXPECT_DOUBLE_EQ(local.GetTruth(10000000).angularRateBody.x(), static_cast<double>(clock.ToTrue(10000000)));
  EXPECT_EQ(clock.ToTrue(10000000), 9998000);  // 10 s / 1.0002
}

}  // namespace
}  // namespace bsn::sim
