// The Scheduler: the only source of time in the core, and the place where
// deferred work runs. Virtual time in simulation (VirtualScheduler),
// wall-clock time in real time (sim/'s RealTimeScheduler); core code cannot
// tell them apart. Work is posted through Timer objects owned by the caller,
// so the scheduler itself needs no heap for the core's own timers.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/stack/time.hpp"

namespace bsn {

class Timer;

class Scheduler {
 public:
  // Current time. Never decreases.
  virtual TimeUs Now() const = 0;

 protected:
  ~Scheduler() = default;  // never deleted through the interface: no heap in the core

  friend class Timer;
  // Called by Timer::StartAt with the timer's fire time already set; the
  // timer is not currently scheduled.
  virtual void Add(Timer& aTimer) = 0;
  // Called by Timer::Stop for a scheduled timer.
  virtual void Remove(Timer& aTimer) = 0;
};

// A one-shot timer. Handler runs in scheduler context at or after the fire
// time; restarting from inside the handler is allowed. Timers that fire at
// the same time run in the order they were started (stable ordering).
class Timer {
 public:
  using Handler = void (*)(void* aContext);

  Timer(Scheduler& aScheduler, Handler aHandler, void* aContext)
      : mScheduler(aScheduler), mHandler(aHandler), mContext(aContext) {}
  ~Timer() { Stop(); }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;

  // Adapter so an owner's member function can be the handler:
  //   Timer mTimer{sched, &Timer::Member<Mac, &Mac::HandleTimer>, this};
  template <typename Owner, void (Owner::*Method)()>
  static void Member(void* aContext) {
    (static_cast<Owner*>(aContext)->*Method)();
  }

  // Fire at absolute time aTime (a time in the past fires at once, in order).
  void StartAt(TimeUs aTime);
  // Fire aDelay microseconds from now.
  void StartIn(TimeUs aDelay) { StartAt(mScheduler.Now() + aDelay); }
  void Stop();
  bool IsRunning() const { return mRunning; }
  TimeUs FireTime() const { return mFireTime; }
  Scheduler& GetScheduler() const { return mScheduler; }

  // Used by scheduler implementations.
  void Fire() {
    mRunning = false;
    mHandler(mContext);
  }
  uint64_t Sequence() const { return mSequence; }
  void SetSequence(uint64_t aSequence) { mSequence = aSequence; }

 private:
  Scheduler& mScheduler;
  Handler mHandler;
  void* mContext;
  TimeUs mFireTime = 0;
  uint64_t mSequence = 0;
  bool mRunning = false;
};

}  // namespace bsn
