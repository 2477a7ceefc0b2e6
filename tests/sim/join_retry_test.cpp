// JoinRetry: when a simulated node or router tries to join again. Devices
// whose joins failed together must not retry together (a random
// 0.2-0.6 s from each device's own stream), a join the NLME will not start
// yet is tried again 0.2 s on, and nothing is retried for a device that
// never asked to join or has joined by then.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "bsn/sim/join_retry.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {
namespace {

class FakeDevice final : public Joinable {
 public:
  FakeDevice(VirtualScheduler& aScheduler, uint64_t aStream)
      : mScheduler(aScheduler), retry(aScheduler, aScheduler.CreateRng(aStream), *this) {}
  bool IsJoined() const override { return joined; }
  Error Join() override {
    retry.Want();
    attempts.push_back(mScheduler.Now());
    return answer;
  }

 private:
  VirtualScheduler& mScheduler;

 public:
  JoinRetry retry;
  bool joined = false;
  Error answer = Error::kNone;  // what the NLME says to a join attempt
  std::vector<TimeUs> attempts;
};

TEST(JoinRetryTest, AFailedJoinIsTriedAgainAfterARandomPointTwoToPointSixSeconds) {
  VirtualScheduler scheduler(7);
  FakeDevice device(scheduler, 3);
  ASSERT_EQ(device.Join(), Error::kNone);
  std::vector<TimeUs> delays;
  for (int i = 0; i < 200; ++i) {
    const TimeUs failedAt = scheduler.Now();
    device.retry.HandleJoinFailed();
    ASSERT_TRUE(device.retry.IsPending());
    const size_t before = device.attempts.size();
    scheduler.RunUntil(failedAt + JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
    ASSERT_EQ(device.attempts.size(), before + 1);  // exactly one new attempt
    delays.push_back(device.attempts.back() - failedAt);
  }
  EXPECT_EQ(device.retry.FailedJoins(), 200u);
  const auto [shortest, longest] = std::minmax_element(delays.begin(), delays.end());
  EXPECT_GE(*shortest, JoinRetry::kMinDelayUs);
  EXPECT_LT(*longest, JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
  // Spread over the range, not bunched: 200 uniform draws leave no 100 ms
  // gap at either end (a chance of 0.75^200 each).
  EXPECT_LT(*shortest, JoinRetry::kMinDelayUs + 100000);
  EXPECT_GT(*longest, JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs - 100000);
}

TEST(JoinRetryTest, DevicesThatFailedTogetherRetryApartAndTheSameSeedRepeats) {
  std::vector<TimeUs> firstRetry;
  for (uint64_t stream = 3; stream < 3 + 4 * 8; stream += 8) {  // four nodes' retry streams
    VirtualScheduler own(7);
    FakeDevice device(own, stream);
    ASSERT_EQ(device.Join(), Error::kNone);
    device.retry.HandleJoinFailed();  // the same collision for all, at t = 0
    own.RunUntil(JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
    ASSERT_EQ(device.attempts.size(), 2u);
    firstRetry.push_back(device.attempts[1]);
  }
  std::vector<TimeUs> sorted = firstRetry;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "two devices retried at once";

  VirtualScheduler again(7);
  FakeDevice repeat(again, 3);
  ASSERT_EQ(repeat.Join(), Error::kNone);
  repeat.retry.HandleJoinFailed();
  again.RunUntil(JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
  ASSERT_EQ(repeat.attempts.size(), 2u);
  EXPECT_EQ(repeat.attempts[1], firstRetry[0]);
}

TEST(JoinRetryTest, AJoinTheNlmeWillNotStartIsTriedAgainPointTwoSecondsLater) {
  VirtualScheduler scheduler(7);
  FakeDevice device(scheduler, 3);
  ASSERT_EQ(device.Join(), Error::kNone);
  device.retry.HandleLeftToRejoin();
  device.answer = Error::kInvalidState;  // still busy
  scheduler.RunUntil(JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
  ASSERT_EQ(device.attempts.size(), 2u);
  device.answer = Error::kNone;
  scheduler.RunUntil(device.attempts[1] + JoinRetry::kMinDelayUs);
  ASSERT_EQ(device.attempts.size(), 3u);
  EXPECT_EQ(device.attempts[2] - device.attempts[1], JoinRetry::kMinDelayUs);
  EXPECT_EQ(device.retry.FailedJoins(), 0u);  // leaving to rejoin is no failed join
  scheduler.RunUntil(10 * JoinRetry::kSpreadUs);
  EXPECT_EQ(device.attempts.size(), 3u);  // under way: nothing more until its outcome
}

TEST(JoinRetryTest, NoRetryBeforeTheFirstJoinNorOnceJoined) {
  VirtualScheduler scheduler(7);
  FakeDevice device(scheduler, 3);
  device.retry.HandleLeftToRejoin();  // never asked to join
  device.retry.HandleJoinFailed();
  EXPECT_FALSE(device.retry.IsPending());
  scheduler.RunUntil(10 * JoinRetry::kSpreadUs);
  EXPECT_TRUE(device.attempts.empty());

  ASSERT_EQ(device.Join(), Error::kNone);
  device.retry.HandleJoinFailed();
  device.joined = true;  // joined another way before the retry was due
  scheduler.RunUntil(scheduler.Now() + JoinRetry::kMinDelayUs + JoinRetry::kSpreadUs);
  EXPECT_EQ(device.attempts.size(), 1u);
  EXPECT_FALSE(device.retry.IsPending());
}

}  // namespace
}  // namespace bsn::sim
