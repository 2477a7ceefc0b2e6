// The simulator's truth of when a node acquired each orientation sample:
// it sits between the node application and its BSN slot batches, notes the
// true (virtual) time of every sample by index, and hands the sample on.
// The application takes a sample when its sample timer fires, so the true
// scheduler's time at the hand-over is the acquisition instant the sensors
// saw. The body network compares the host's decoded stamps with it
// (clock error in mac_mode bsn). Host only.
#pragma once

#include <cstdint>
#include <vector>

#include "bsn/node/app/node_interfaces.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::sim {

class SampleInstants final : public node::OrientationSampleSink {
 public:
  SampleInstants(const Scheduler& aTrue, node::OrientationSampleSink& aNext) : mTrue(aTrue), mNext(aNext) {}

  // The true time sample aIndex was taken; false if it was not (yet).
  bool InstantOf(uint64_t aIndex, TimeUs& aTime) const {
    if (aIndex >= mInstants.size() || mInstants[aIndex] < 0) return false;
    aTime = mInstants[aIndex];
    return true;
  }

  void HandleOrientationSample(uint32_t aIndex, uint64_t aNetworkTimeUs, float aW, float aX, float aY, float aZ,
                               uint32_t aFlags) override {
    if (aIndex >= mInstants.size()) mInstants.resize(static_cast<size_t>(aIndex) + 1, -1);
    mInstants[aIndex] = mTrue.Now();
    mNext.HandleOrientationSample(aIndex, aNetworkTimeUs, aW, aX, aY, aZ, aFlags);
  }

 private:
  const Scheduler& mTrue;
  node::OrientationSampleSink& mNext;
  std::vector<TimeUs> mInstants;  // by sample index; -1: not taken
};

}  // namespace bsn::sim
