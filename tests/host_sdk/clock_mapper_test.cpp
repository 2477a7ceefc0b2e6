// Clock mapping under drift and delivery jitter over an hour of virtual time.
#include "bsn/host/clock_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace bsn::host {
namespace {

struct Scenario {
  double driftPpm;
  double maxJitterUs;
};

class ClockMapperDriftTest : public ::testing::TestWithParam<Scenario> {};

// The coordinator forwards a frame every 20 ms. The host clock runs at
// (1 + drift) relative to the network clock and starts 1234.5678 s ahead;
// every arrival is late by a fixed 2 ms plus a uniform jitter up to 20 ms.
// Stated bound: after a 10 s warm-up the mapped time of every frame is within
// 1.5 ms of its true host time plus the fixed delay (the constant part of
// the delay cannot be observed from one-way stamps; it is common to every
// node, so samples still share one time base). Before the warm-up, 25 ms.
TEST_P(ClockMapperDriftTest, StaysWithinBoundForOneHour) {
  const Scenario scenario = GetParam();
  // Through int64: a negative drift must not go straight from double to unsigned.
  std::mt19937_64 rng(static_cast<uint64_t>(static_cast<int64_t>(scenario.driftPpm * 1000 + scenario.maxJitterUs)));
  std::uniform_real_distribution<double> jitter(0.0, scenario.maxJitterUs);
  const double rate = 1.0 + scenario.driftPpm * 1e-6;
  const double offsetUs = 1234567800.0;
  const double fixedDelayUs = 2000.0;
  ClockMapper mapper;
  double worstAfterWarmup = 0.0;
  const int64_t periodUs = 20000;
  for (int64_t net = 5000; net < 3600LL * 1000000; net += periodUs) {
    const double trueHost = offsetUs + rate * static_cast<double>(net);
    const auto arrival = static_cast<int64_t>(trueHost + fixedDelayUs + jitter(rng));
    mapper.AddObservation(net, arrival);
    const double error = static_cast<double>(mapper.ToHostUs(net)) - (trueHost + fixedDelayUs);
    if (net > 10000000) {
      worstAfterWarmup = std::max(worstAfterWarmup, std::fabs(error));
    } else {
      ASSERT_LT(std::fabs(error), 25000.0) << "net=" << net;
    }
  }
  EXPECT_LT(worstAfterWarmup, 1500.0);
  EXPECT_NEAR(mapper.DriftPpm(), scenario.driftPpm, 1.0);
  EXPECT_EQ(mapper.Resets(), 0u);
}

INSTANTIATE_TEST_SUITE_P(DriftAndJitter, ClockMapperDriftTest,
                         ::testing::Values(Scenario{50.0, 20000.0}, Scenario{-50.0, 20000.0},
                                           Scenario{0.0, 20000.0}, Scenario{50.0, 1000.0}));

TEST(ClockMapperTest, ReadyAfterFirstObservationWithOffsetOnly) {
  ClockMapper mapper;
  EXPECT_FALSE(mapper.Ready());
  EXPECT_EQ(mapper.ToHostUs(100), 100);
  mapper.AddObservation(1000, 501000);
  EXPECT_TRUE(mapper.Ready());
  EXPECT_EQ(mapper.ToHostUs(2000), 502000);
}

TEST(ClockMapperTest, NetworkClockRestartResetsTheFit) {
  ClockMapper mapper;
  for (int64_t net = 0; net < 60000000; net += 20000) {
    mapper.AddObservation(net, net + 1000000000);
  }
  // Coordinator reboot: network time starts again at 0, host time goes on.
  for (int64_t net = 0; net < 20000000; net += 20000) {
    mapper.AddObservation(net, net + 1060000000);
  }
  EXPECT_EQ(mapper.Resets(), 1u);
  EXPECT_NEAR(static_cast<double>(mapper.ToHostUs(10000000)), 1070000000.0, 10.0);
}

}  // namespace
}  // namespace bsn::host
