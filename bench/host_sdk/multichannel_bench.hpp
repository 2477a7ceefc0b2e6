// bsn bench multichannel (issue 9 acceptance): several coordinators on
// different channels, each with its own crystal error and delivery jitter,
// merged by the host SDK (StreamMerger) into one host time base; how well
// the samples of all coordinators line up against the truth.
#pragma once

#include <cstdint>
#include <ostream>
#include <vector>

namespace bsn::bench {

struct MultichannelOptions {
  unsigned coordinators = 3;
  unsigned nodes = 24;              // per coordinator
  unsigned rateHz = 100;
  double seconds = 300.0;
  double maxJitterUs = 20000.0;     // uniform host delivery jitter per record
  double frameLoss = 0.01;
  double warmupSeconds = 10.0;      // clock fits settle; not counted in the errors
  uint64_t seed = 1;
};

struct MultichannelCoordinator {
  double driftPpm = 0;              // true crystal error of this coordinator against the host clock
  double estimatedDriftPpm = 0;     // what its ClockMapper found
  uint64_t samples = 0;             // samples of this coordinator in the merged output (lost slots excluded)
  uint64_t lostSlots = 0;
  uint64_t expectedSamples = 0;     // what reached the host according to the generator
};

struct MultichannelResult {
  std::vector<MultichannelCoordinator> coordinators;
  uint64_t mergedEvents = 0;
  uint64_t late = 0;                // merged out of host-time order
  uint64_t orderViolations = 0;     // consecutive merged events going back in time
  // |mapped host time - true host time| of every sample after the warm-up, us.
  double errorP50Us = 0, errorP99Us = 0, errorMaxUs = 0;
  // Per sample slot (node, index): spread of the error across coordinators, us.
  double crossP50Us = 0, crossP99Us = 0, crossMaxUs = 0;
};

MultichannelResult RunMultichannel(const MultichannelOptions& aOptions);
int PrintMultichannelBench(const MultichannelOptions& aOptions, bool aJson, std::ostream& aOut);

}  // namespace bsn::bench
