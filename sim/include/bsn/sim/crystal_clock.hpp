// A simulated node's crystal: from the moment the node is powered (its
// epoch) its local time runs at (1 + ppm 1e-6) of true (virtual) time.
// Code given this Scheduler (the node application) sees local time, and its
// timers fire when local time reaches their fire time: each timer is
// carried by a proxy timer on the true scheduler, so ordering and
// determinism are the true scheduler's. Host only (proxies on the heap).
//
// 802.15.4-2006 6.9 (general radio specifications): the transmitted centre
// frequency tolerance is +-40 ppm, so a compliant node's reference crystal
// is within +-40 ppm; kMaxCrystalPpm leaves room for a node out of spec.
#pragma once

#include <cmath>
#include <memory>
#include <unordered_map>

#include "bsn/node/app/simulated_sensor_source.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::sim {

inline constexpr double kMaxCrystalPpm = 200.0;

class CrystalClock final : public Scheduler {
 public:
  CrystalClock(Scheduler& aTrue, double aPpm) : mTrue(aTrue), mRate(aPpm * 1e-6), mEpoch(aTrue.Now()) {}
  CrystalClock(const CrystalClock&) = delete;
  CrystalClock& operator=(const CrystalClock&) = delete;

  TimeUs Now() const override { return ToLocal(mTrue.Now()); }

  // Local time at true time aTrue (never decreases as aTrue grows).
  TimeUs ToLocal(TimeUs aTrue) const {
    const TimeUs elapsed = aTrue - mEpoch;
    return aTrue + static_cast<TimeUs>(std::llround(static_cast<double>(elapsed) * mRate));
  }
  // The first true instant whose local time is at least aLocal: when a
  // timer set for local time aLocal fires.
  TimeUs ToTrue(TimeUs aLocal) const {
    TimeUs t = mEpoch + static_cast<TimeUs>(std::llround(static_cast<double>(aLocal - mEpoch) / (1.0 + mRate)));
    while (ToLocal(t) < aLocal) ++t;
    while (ToLocal(t - 1) >= aLocal) --t;
    return t;
  }
  double Ppm() const { return mRate * 1e6; }
  TimeUs Epoch() const { return mEpoch; }

 protected:
  void Add(Timer& aTimer) override {
    // A Timer destroyed while stopped leaves its proxy behind; a new Timer
    // at the same address takes it over.
    std::unique_ptr<Proxy>& proxy = mProxies[&aTimer];
    if (!proxy) proxy = std::make_unique<Proxy>(mTrue);
    proxy->target = &aTimer;
    proxy->timer.StartAt(ToTrue(aTimer.FireTime()));
  }
  void Remove(Timer& aTimer) override {
    const auto it = mProxies.find(&aTimer);
    if (it != mProxies.end()) mProxies.erase(it);  // stops the proxy
  }

 private:
  struct Proxy {
    explicit Proxy(Scheduler& aTrue) : timer(aTrue, &Proxy::Fire, this) {}
    static void Fire(void* aContext) { static_cast<Proxy*>(aContext)->target->Fire(); }
    Timer timer;
    Timer* target = nullptr;
  };

  Scheduler& mTrue;
  double mRate;  // ppm * 1e-6
  TimeUs mEpoch;
  std::unordered_map<Timer*, std::unique_ptr<Proxy>> mProxies;
};

// Sensors sampled at a local time see the body's motion at the true time
// of that instant.
class LocalTimeTruth final : public node::TruthProvider {
 public:
  LocalTimeTruth(const node::TruthProvider& aTruth, const CrystalClock& aClock) : mTruth(aTruth), mClock(aClock) {}
  node::TruthState GetTruth(TimeUs aLocalTime) const override { return mTruth.GetTruth(mClock.ToTrue(aLocalTime)); }

 private:
  const node::TruthProvider& mTruth;
  const CrystalClock& mClock;
};

}  // namespace bsn::sim
