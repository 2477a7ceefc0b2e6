// Pieces every simulated run shares: the channel-utilisation meter, the
// timed fault edge, and the scenario's interference sources started on
// schedule. Host only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "bsn/phy/medium.hpp"
#include "bsn/phy/wifi_interferer.hpp"
#include "bsn/sim/channel_setup.hpp"
#include "bsn/sim/scenario.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::sim {

// Sums the airtime of every 802.15.4 frame (ACKs included) on one channel,
// or on every channel when aChannel is 0: channel utilisation = airtime /
// simulated time.
class AirtimeMeter final : public phy::MediumObserver {
 public:
  explicit AirtimeMeter(uint8_t aChannel = 0) : mChannel(aChannel) {}
  void HandleTxStart(const phy::TxTrace& aTx) override {
    if (!aTx.isFrame || (mChannel != 0 && aTx.channel != mChannel)) return;
    mAirtime += aTx.end - aTx.start;
    ++mFrames;
  }
  bool ObservesRxOutcomes() const override { return false; }
  TimeUs Airtime() const { return mAirtime; }
  uint64_t Frames() const { return mFrames; }

 private:
  uint8_t mChannel;
  TimeUs mAirtime = 0;
  uint64_t mFrames = 0;
};

// A fault fires once (down edge, aAction(true)) and again after its
// duration (up edge, aAction(false)).
class FaultAction {
 public:
  FaultAction(Scheduler& aScheduler, std::function<void(bool)> aAction)
      : mTimer(aScheduler, &Timer::Member<FaultAction, &FaultAction::Fire>, this), mAction(std::move(aAction)) {}
  void Schedule(TimeUs aDown, TimeUs aUp) {
    mUp = aUp;
    mTimer.StartAt(aDown);
  }

 private:
  void Fire() {
    mAction(!mIsDown);
    mIsDown = !mIsDown;
    if (mIsDown) mTimer.StartAt(mUp);
  }
  Timer mTimer;
  std::function<void(bool)> mAction;
  TimeUs mUp = 0;
  bool mIsDown = false;
};

// The scenario's [[interference]] sources, each started at its `start`
// time on its own random stream (aStreamBase + index).
class InterferenceSources {
 public:
  InterferenceSources(Scheduler& aScheduler, phy::Medium& aMedium, const std::vector<InterferenceConfig>& aSources,
                      uint64_t aSeed, uint64_t aStreamBase) {
    for (size_t i = 0; i < aSources.size(); ++i) {
      const InterferenceConfig& source = aSources[i];
      phy::WifiInterfererConfig config;
      config.centreMhz = source.centreMhz;
      config.bandwidthMhz = source.bandwidthMhz;
      config.dutyCycle = source.dutyCycle;
      config.burstUs = source.burstUs;
      config.powerDbm = source.powerDbm;
      config.position = ToPosition(source.position);
      mSources.push_back(std::make_unique<phy::WifiInterferer>(aMedium, config, aSeed, aStreamBase + i));
      mStarts.push_back(std::make_unique<Timer>(
          aScheduler, [](void* aContext) { static_cast<phy::WifiInterferer*>(aContext)->Start(); },
          mSources.back().get()));
      mStarts.back()->StartAt(static_cast<TimeUs>(source.start * 1e6));
    }
  }
  void StopAll() {
    for (auto& start : mStarts) start->Stop();
    for (auto& source : mSources) source->Stop();
  }

 private:
  std::vector<std::unique_ptr<phy::WifiInterferer>> mSources;
  std::vector<std::unique_ptr<Timer>> mStarts;
};

}  // namespace bsn::sim
