// Deterministic discrete-event scheduler for simulation (host only: uses the
// heap for its event queue). Events run in (time, start order) order, so the
// same inputs give the same run. It also hands out independent seeded random
// streams, so adding a consumer of randomness in one device does not shift
// the numbers another device sees.
#pragma once

#include <cstdint>
#include <vector>

#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn {

class VirtualScheduler final : public Scheduler {
 public:
  explicit VirtualScheduler(uint64_t aSeed = 1) : mSeed(aSeed) {}

  TimeUs Now() const override { return mNow; }
  uint64_t Seed() const { return mSeed; }

  // A random stream derived from the seed and a stream id; the same
  // (seed, id) always gives the same sequence.
  Rng CreateRng(uint64_t aStreamId) const { return Rng(mSeed, aStreamId); }

  // Runs the next event; false if none is pending.
  bool RunOne();
  // Runs every event with fire time <= aTime, then sets Now() to aTime.
  void RunUntil(TimeUs aTime);
  void RunFor(TimeUs aDuration) { RunUntil(mNow + aDuration); }
  // Runs until no event is pending or aLimit events ran; returns the count.
  uint64_t RunAll(uint64_t aLimit = UINT64_MAX);

  bool Empty() const { return mQueue.empty(); }
  size_t Pending() const { return mQueue.size(); }
  TimeUs NextEventTime() const { return mQueue.empty() ? kTimeNever : mQueue.back().time; }
  uint64_t EventsRun() const { return mEventsRun; }

 protected:
  void Add(Timer& aTimer) override;
  void Remove(Timer& aTimer) override;

 private:
  // A pending timer and a copy of its fire time (virtual_scheduler.cpp);
  // the start sequence, which breaks ties, is read from the timer.
  struct Entry {
    TimeUs time;
    Timer* timer;
  };
  static bool Later(const Entry& aA, const Entry& aB) {
    return aA.time != aB.time ? aA.time > aB.time : aA.timer->Sequence() > aB.timer->Sequence();
  }

  std::vector<Entry> mQueue;  // latest first: the next to fire is at the back
  TimeUs mNow = 0;
  uint64_t mSeed;
  uint64_t mNextSequence = 0;
  uint64_t mEventsRun = 0;
};

}  // namespace bsn
