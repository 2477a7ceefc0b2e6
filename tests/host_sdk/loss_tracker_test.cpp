// Loss accounting: injected losses, duplicates, reordering and counter
// wraparound give exact counts and burst histograms.
#include "bsn/host/loss_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "bsn/host/node_stats.hpp"

namespace bsn::host {
namespace {

using Verdict = LossTracker::Verdict;
using Histogram = std::map<uint64_t, uint64_t>;

TEST(LossTrackerTest, InOrderStreamHasNoLoss) {
  LossTracker tracker(16);
  for (uint32_t i = 100; i < 1100; ++i) {
    tracker.Add(i);
  }
  EXPECT_EQ(tracker.Counts().samplesReceived, 1000u);
  EXPECT_EQ(tracker.Counts().samplesLost, 0u);
  EXPECT_DOUBLE_EQ(tracker.Counts().LossPercent(), 0.0);
  EXPECT_TRUE(tracker.BurstHistogram().empty());
}

TEST(LossTrackerTest, InjectedGapsGiveExactCountsAndBursts) {
  LossTracker tracker(16);
  // Drop 10..12 (burst 3), 20 (burst 1), 30..31 (burst 2), 40 (burst 1).
  const std::set<uint32_t> dropped = {10, 11, 12, 20, 30, 31, 40};
  for (uint32_t i = 0; i < 50; ++i) {
    if (dropped.count(i) == 0) {
      const auto outcome = tracker.Add(i);
      if (i == 13) {
        EXPECT_EQ(outcome.verdict, Verdict::kAfterGap);
        EXPECT_EQ(outcome.gap, 3u);
      }
    }
  }
  EXPECT_EQ(tracker.Counts().samplesReceived, 43u);
  EXPECT_EQ(tracker.Counts().samplesLost, 7u);
  EXPECT_NEAR(tracker.Counts().LossPercent(), 14.0, 1e-12);
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{1, 2}, {2, 1}, {3, 1}}));
}

TEST(LossTrackerTest, DuplicatesAreCountedNotDoubleReceived) {
  LossTracker tracker(16);
  for (uint32_t i : {0u, 1u, 2u, 2u, 3u, 1u, 4u, 4u, 4u}) {
    tracker.Add(i);
  }
  EXPECT_EQ(tracker.Counts().samplesReceived, 5u);
  EXPECT_EQ(tracker.Counts().duplicates, 4u);
  EXPECT_EQ(tracker.Counts().samplesLost, 0u);
}

TEST(LossTrackerTest, ReorderFillsGapAndSplitsBurst) {
  LossTracker tracker(16);
  for (uint32_t i : {0u, 1u, 6u}) {  // 2..5 missing: one burst of 4
    tracker.Add(i);
  }
  EXPECT_EQ(tracker.Counts().samplesLost, 4u);
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{4, 1}}));
  EXPECT_EQ(tracker.Add(3).verdict, Verdict::kOutOfOrder);  // leaves 2 and 4..5 missing
  EXPECT_EQ(tracker.Counts().samplesLost, 3u);
  EXPECT_EQ(tracker.Counts().outOfOrder, 1u);
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{1, 1}, {2, 1}}));
  EXPECT_EQ(tracker.Add(3).verdict, Verdict::kDuplicate);
  tracker.Add(2);
  tracker.Add(4);
  tracker.Add(5);
  EXPECT_EQ(tracker.Counts().samplesLost, 0u);
  EXPECT_EQ(tracker.Counts().outOfOrder, 4u);
  EXPECT_EQ(tracker.Counts().samplesReceived, 7u);
  EXPECT_TRUE(tracker.BurstHistogram().empty());
}

TEST(LossTrackerTest, WrapsAroundAnEightBitCounter) {
  LossTracker tracker(8, 64);
  // 250..255, then 0..9 with 254 and 3,4 lost: crossing the wrap is no loss.
  std::vector<uint32_t> sent;
  for (uint32_t i = 250; i < 266; ++i) {
    const uint32_t c = i & 0xFF;
    if (c != 254 && c != 3 && c != 4) {
      sent.push_back(c);
    }
  }
  for (uint32_t c : sent) {
    tracker.Add(c);
  }
  EXPECT_EQ(tracker.Highest(), 265u);
  EXPECT_EQ(tracker.Counts().samplesReceived, 13u);
  EXPECT_EQ(tracker.Counts().samplesLost, 3u);
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{1, 1}, {2, 1}}));
}

TEST(LossTrackerTest, ManyWrapsOfSixteenBitCounter) {
  LossTracker tracker(16, 1024);
  uint64_t lost = 0;
  Histogram bursts;
  uint64_t run = 0;
  for (uint64_t i = 0; i < 5 * 65536 + 17; ++i) {
    const bool drop = (i % 1000) >= 995;  // bursts of 5 every 1000
    if (drop && i > 0) {
      ++lost;
      ++run;
      continue;
    }
    if (run > 0) {
      ++bursts[run];
      run = 0;
    }
    tracker.Add(static_cast<uint32_t>(i & 0xFFFF));
  }
  EXPECT_EQ(tracker.Counts().samplesLost, lost);
  EXPECT_EQ(tracker.Counts().duplicates, 0u);
  EXPECT_EQ(tracker.BurstHistogram(), bursts);
}

TEST(LossTrackerTest, GapLongerThanWindowIsOneBurst) {
  LossTracker tracker(32, 64);
  tracker.Add(0);
  tracker.Add(1000);  // 999 lost, far beyond the 64-slot window
  tracker.Add(1001);
  EXPECT_EQ(tracker.Counts().samplesLost, 999u);
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{999, 1}}));
  for (uint32_t i = 1002; i < 1200; ++i) {
    tracker.Add(i);
  }
  EXPECT_EQ(tracker.BurstHistogram(), (Histogram{{999, 1}}));
  EXPECT_EQ(tracker.Add(500).verdict, Verdict::kLate);
  EXPECT_EQ(tracker.Counts().late, 1u);
  EXPECT_EQ(tracker.Counts().samplesLost, 999u);
}

// Random channel: drop, duplicate and locally reorder a stream of 16-bit
// counters; the tracker must agree with ground truth computed from the set
// of distinct indices delivered.
TEST(LossTrackerTest, RandomChannelMatchesGroundTruth) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const uint64_t total = 200000;
  std::vector<uint64_t> delivered;
  for (uint64_t i = 0; i < total; ++i) {
    if (u(rng) < 0.05 && i != 0 && i != total - 1) {
      continue;  // lost
    }
    delivered.push_back(i);
    if (u(rng) < 0.02) {
      delivered.push_back(i);  // duplicate
    }
  }
  // Local reordering: swap neighbours a few positions apart.
  for (size_t k = 1; k + 5 < delivered.size(); ++k) {
    if (u(rng) < 0.01) {
      std::swap(delivered[k], delivered[k + 1 + (rng() % 4)]);
    }
  }
  // Keep the last element the maximum so the truth has a defined end.
  std::iter_swap(std::max_element(delivered.begin(), delivered.end()), delivered.end() - 1);

  LossTracker tracker(16, 4096);
  for (uint64_t index : delivered) {
    tracker.Add(static_cast<uint32_t>(index & 0xFFFF));
  }
  std::set<uint64_t> distinct(delivered.begin(), delivered.end());
  Histogram bursts;
  uint64_t run = 0;
  for (uint64_t i = 0; i < total; ++i) {
    if (distinct.count(i) != 0) {
      if (run > 0) {
        ++bursts[run];
      }
      run = 0;
    } else {
      ++run;
    }
  }
  EXPECT_EQ(tracker.Counts().samplesReceived, distinct.size());
  EXPECT_EQ(tracker.Counts().samplesLost, total - distinct.size());
  EXPECT_EQ(tracker.Counts().duplicates, delivered.size() - distinct.size());
  EXPECT_EQ(tracker.Counts().late, 0u);
  EXPECT_GT(tracker.Counts().outOfOrder, 0u);
  EXPECT_EQ(tracker.BurstHistogram(), bursts);
}

TEST(NodeStatsTest, WindowedLossUsesTheLastSecondsSlots) {
  NodeStatsCollector collector(16);
  const int64_t periodUs = 20000;  // 50 Hz
  // 20 s of samples; in the last second (50 slots) 5 are dropped, 10 more
  // dropped more than 10 s ago.
  for (uint32_t i = 0; i < 1000; ++i) {
    const bool lastSecondDrop = i >= 960 && i < 965;
    const bool earlierDrop = i >= 300 && i < 310;  // 14 s to 13.8 s ago
    if (lastSecondDrop || earlierDrop) {
      continue;
    }
    const int64_t t = static_cast<int64_t>(i) * periodUs;
    collector.OnFrame(t + 3000, -60 - static_cast<int>(i % 10), 200 + static_cast<int>(i % 5), t);
    collector.OnSample(i, t, t + 3000);
  }
  collector.OnNodeStatus(42, 3);
  const NodeStats stats = collector.Snapshot();
  EXPECT_NEAR(stats.samplePeriodUs, 20000.0, 1e-9);
  EXPECT_NEAR(stats.lossPct1s, 100.0 * 5 / 50, 1e-9);
  EXPECT_NEAR(stats.lossPct10s, 100.0 * 5 / 500, 1e-9);
  EXPECT_EQ(stats.loss.samplesLost, 15u);
  EXPECT_EQ(stats.rssiDbm.min, -69.0);
  EXPECT_EQ(stats.lqi.min, 200.0);
  EXPECT_NEAR(stats.latencyUs.Mean(), 3000.0, 1e-9);
  EXPECT_NEAR(stats.jitterUs, 0.0, 1e-9);  // constant transit: no jitter
  EXPECT_EQ(stats.macRetries, 42u);
}

TEST(NodeStatsTest, JitterFollowsRfc3550) {
  NodeStatsCollector collector(16);
  // Transit alternates 1 ms / 3 ms: |D| = 2000 every frame after the first.
  double expected = 0.0;
  for (int i = 0; i < 200; ++i) {
    const int64_t t = i * 20000;
    collector.OnFrame(t + (i % 2 == 0 ? 1000 : 3000), -50, 255, t);
    if (i > 0) {
      expected += (2000.0 - expected) / 16.0;
    }
  }
  EXPECT_NEAR(collector.Snapshot().jitterUs, expected, 1e-9);
  EXPECT_NEAR(expected, 2000.0, 1.0);
}

}  // namespace
}  // namespace bsn::host

namespace bsn::host {
namespace {

TEST(LossTrackerTest, SampleBeforeTheFirstMovesTheStartBack) {
  LossTracker tracker(32, 1024);
  tracker.Add(10);  // the first batch was overtaken by the second
  tracker.Add(11);
  const auto outcome = tracker.Add(5);
  EXPECT_EQ(outcome.verdict, LossTracker::Verdict::kOutOfOrder);
  EXPECT_EQ(outcome.gapAfter, 4u);  // 6..9 now lost
  EXPECT_EQ(tracker.Counts().samplesLost, 4u);
  EXPECT_EQ(tracker.First(), 5u);
  for (uint32_t i = 6; i < 10; ++i) {
    EXPECT_EQ(tracker.Add(i).verdict, LossTracker::Verdict::kOutOfOrder);
  }
  EXPECT_EQ(tracker.Counts().samplesLost, 0u);
  EXPECT_EQ(tracker.Counts().samplesReceived, 7u);
  EXPECT_TRUE(tracker.BurstHistogram().empty());
}

}  // namespace
}  // namespace bsn::host

namespace bsn::host {
namespace {

// The decoder's batch path (AddInOrderRun / OnInOrderRun, taken when a batch
// continues the sequence) must leave exactly the state of one Add() /
// OnSample() per sample: same counts, bursts, windowed loss, latency and
// period, on a channel with losses, duplicates, reordering, long outages
// and an 8-bit counter that wraps (window 64, so the tail moves every run).
TEST(LossTrackerTest, InOrderRunsEqualOneAddPerSample) {
  std::mt19937 rng(20261214);
  NodeStatsCollector perSample(8, 64);
  NodeStatsCollector batched(8, 64);
  uint32_t counter = 250;
  int64_t time = 1000000;
  constexpr uint32_t kPeriodUs = 10000;
  size_t runsTaken = 0;
  for (int batch = 0; batch < 4000; ++batch) {
    const size_t count = 1 + rng() % 6;
    const uint32_t roll = rng() % 100;
    uint32_t first = counter;
    if (roll < 5) {
      first = counter + 1 + rng() % 40;  // a gap (some longer than the window)
    } else if (roll < 9) {
      first = counter - static_cast<uint32_t>(1 + rng() % 8);  // a repeat or a late batch
    }
    const int64_t firstTime = time + static_cast<int64_t>(static_cast<int32_t>(first - counter)) * kPeriodUs;
    const int64_t rxTime = firstTime + static_cast<int64_t>(count) * kPeriodUs + rng() % 3000;
    for (size_t i = 0; i < count; ++i) {
      perSample.OnSample(first + static_cast<uint32_t>(i), firstTime + static_cast<int64_t>(i) * kPeriodUs, rxTime);
    }
    uint64_t firstIndex = 0;
    if (batched.OnInOrderRun(first, count, firstTime, kPeriodUs, rxTime, firstIndex)) {
      ++runsTaken;
      EXPECT_EQ(firstIndex, perSample.Tracker().Highest() + 1 - count);
    } else {
      for (size_t i = 0; i < count; ++i) {
        batched.OnSample(first + static_cast<uint32_t>(i), firstTime + static_cast<int64_t>(i) * kPeriodUs, rxTime);
      }
    }
    if (static_cast<int32_t>(first + static_cast<uint32_t>(count) - counter) > 0) {
      time = firstTime + static_cast<int64_t>(count) * kPeriodUs;
      counter = first + static_cast<uint32_t>(count);
    }
    const NodeStats a = perSample.Snapshot();
    const NodeStats b = batched.Snapshot();
    ASSERT_EQ(a.loss.samplesReceived, b.loss.samplesReceived) << "batch " << batch;
    ASSERT_EQ(a.loss.samplesLost, b.loss.samplesLost) << "batch " << batch;
    ASSERT_EQ(a.loss.duplicates, b.loss.duplicates);
    ASSERT_EQ(a.loss.outOfOrder, b.loss.outOfOrder);
    ASSERT_EQ(a.loss.late, b.loss.late);
    ASSERT_EQ(a.burstHistogram, b.burstHistogram) << "batch " << batch;
    ASSERT_EQ(a.lossPct1s, b.lossPct1s);
    ASSERT_EQ(a.latencyUs.count, b.latencyUs.count);
    ASSERT_EQ(a.latencyUs.sum, b.latencyUs.sum);
    ASSERT_EQ(a.latencyUs.min, b.latencyUs.min);
    ASSERT_EQ(a.latencyUs.max, b.latencyUs.max);
    ASSERT_EQ(a.samplePeriodUs, b.samplePeriodUs);
    ASSERT_EQ(a.sequenceRestarts, b.sequenceRestarts);
  }
  EXPECT_GT(runsTaken, 3000u);  // the batch path was the usual one
  EXPECT_GT(perSample.Snapshot().loss.samplesLost, 0u);
  EXPECT_GT(perSample.Snapshot().loss.duplicates, 0u);
}

TEST(LossTrackerTest, InOrderRunRefusesAnythingButTheNextIndex) {
  LossTracker tracker(16);
  uint64_t first = 0;
  EXPECT_FALSE(tracker.AddInOrderRun(5, 3, first));  // not started: the first sample goes through Add
  tracker.Add(5);
  EXPECT_FALSE(tracker.AddInOrderRun(7, 3, first));  // a gap
  EXPECT_FALSE(tracker.AddInOrderRun(5, 3, first));  // a duplicate
  EXPECT_EQ(tracker.Counts().samplesReceived, 1u);   // refused runs change nothing
  ASSERT_TRUE(tracker.AddInOrderRun(6, 3, first));
  EXPECT_EQ(first, 6u);
  EXPECT_EQ(tracker.Highest(), 8u);
  EXPECT_EQ(tracker.Counts().samplesReceived, 4u);
  LossTracker narrow(8);  // a run across the counter's wrap continues the unwrapped index
  narrow.Add(254);
  ASSERT_TRUE(narrow.AddInOrderRun(255, 3, first));
  EXPECT_EQ(first, 255u);
  EXPECT_EQ(narrow.Highest(), 257u);
  ASSERT_TRUE(narrow.AddInOrderRun(2, 1, first));  // counter 2 = index 258
  EXPECT_EQ(first, 258u);
  EXPECT_EQ(narrow.Counts().samplesLost, 0u);
}

}  // namespace
}  // namespace bsn::host
