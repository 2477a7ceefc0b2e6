// When a simulated device (sim::NodeDevice, sim::RouterDevice) tries its
// next join. After a failed join, or after it left to join again (told to
// rejoin, or its key wait expired), the next attempt comes a random
// kMinDelayUs + [0, kSpreadUs) later, drawn from the device's own random
// stream: devices whose association frames collided spread apart instead
// of colliding again in step. An attempt the NLME will not start (still
// busy) is tried again kMinDelayUs later, with no draw. Nothing is retried
// before the device first asked to join (Want), nor once it is joined by
// the time the retry is due.
#pragma once

#include <cstdint>

#include "bsn/stack/error.hpp"
#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::sim {

// The device JoinRetry retries for.
class Joinable {
 public:
  virtual bool IsJoined() const = 0;
  // Starts one join attempt: kNone if it is under way (its outcome comes later).
  virtual Error Join() = 0;

 protected:
  ~Joinable() = default;
};

class JoinRetry {
 public:
  static constexpr TimeUs kMinDelayUs = 200000;
  static constexpr uint32_t kSpreadUs = 400000;

  // aRng: the device's stream for its retries (no other draws on it).
  JoinRetry(Scheduler& aScheduler, Rng aRng, Joinable& aDevice)
      : mRng(aRng), mDevice(aDevice), mTimer(aScheduler, &Timer::Member<JoinRetry, &JoinRetry::HandleTimer>, this) {}
  JoinRetry(const JoinRetry&) = delete;
  JoinRetry& operator=(const JoinRetry&) = delete;

  // The device wants to be joined from now on (it called Join once).
  void Want() { mWanted = true; }
  // Its join attempt ended without a network: counted, and tried again.
  void HandleJoinFailed() {
    ++mFailedJoins;
    ScheduleNext();
  }
  // It left the network to join again.
  void HandleLeftToRejoin() { ScheduleNext(); }

  uint32_t FailedJoins() const { return mFailedJoins; }
  bool IsPending() const { return mTimer.IsRunning(); }

 private:
  void ScheduleNext() {
    if (mWanted) mTimer.StartIn(kMinDelayUs + static_cast<TimeUs>(mRng.Uniform(kSpreadUs)));
  }
  void HandleTimer() {
    if (!mDevice.IsJoined() && mWanted && mDevice.Join() != Error::kNone) mTimer.StartIn(kMinDelayUs);
  }

  Rng mRng;
  Joinable& mDevice;
  Timer mTimer;
  bool mWanted = false;
  uint32_t mFailedJoins = 0;
};

}  // namespace bsn::sim
