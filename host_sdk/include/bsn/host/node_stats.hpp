// Per-node link statistics: the loss accounting of LossTracker plus what the
// frames themselves say about the link (RSSI, LQI, timing) and what the node
// reports about its MAC (retries, from NodeStatus).
#pragma once

#include <cstdint>
#include <map>

#include "bsn/host/loss_tracker.hpp"

namespace bsn::host {

// Running mean, minimum and maximum of a scalar.
struct RunningStat {
  uint64_t count = 0;
  double sum = 0.0;
  double min = 0.0;
  double max = 0.0;

  void Add(double aValue);
  double Mean() const { return count == 0 ? 0.0 : sum / static_cast<double>(count); }
};

// A snapshot of everything known about one node's link. Times in µs of the
// network clock unless named otherwise.
struct NodeStats {
  LossCounts loss;
  uint64_t framesReceived = 0;
  std::map<uint64_t, uint64_t> burstHistogram;  // missing-run length -> count
  double lossPct1s = 0.0;    // loss over the slots of the last second
  double lossPct10s = 0.0;   // loss over the slots of the last ten seconds
  RunningStat rssiDbm;
  RunningStat lqi;
  double jitterUs = 0.0;     // RFC 3550 interarrival jitter of the frames
  RunningStat latencyUs;     // coordinator rx time minus sample time
  double samplePeriodUs = 0.0;  // estimated from sample times over indices
  uint32_t macRetries = 0;      // the node's own count, from its last NodeStatus
  uint32_t macTxFailures = 0;
  bool haveNodeStatus = false;
  // Times the node's sample counter started over (a reboot: the counter
  // went back while the sample time went forward). The loss counts and the
  // burst histogram add up every run; sample indices restart with it.
  uint32_t sequenceRestarts = 0;
};

class NodeStatsCollector {
 public:
  explicit NodeStatsCollector(unsigned aCounterBits = 32, size_t aWindow = 16384)
      : mTracker(aCounterBits, aWindow), mCounterBits(aCounterBits), mWindow(aWindow) {}

  // One frame from the node as the coordinator received it. aFirstSampleTimeUs
  // is the network time of the frame's first sample (for jitter).
  void OnFrame(int64_t aRxTimeUs, int aRssiDbm, int aLqi, int64_t aFirstSampleTimeUs);

  // One sample of the frame; returns the tracker's verdict.
  LossTracker::Outcome OnSample(uint32_t aCounter, int64_t aSampleTimeUs, int64_t aRxTimeUs);
  // A whole batch of aCount samples (counters from aCounter, times
  // aFirstSampleTimeUs + i * aPeriodUs) when it continues the sequence
  // exactly: the same statistics as aCount OnSample() calls that all answer
  // kInOrder. aFirstIndex: the first sample's index. False (and nothing
  // changed) otherwise: then OnSample() each sample.
  bool OnInOrderRun(uint32_t aCounter, size_t aCount, int64_t aFirstSampleTimeUs, uint32_t aPeriodUs,
                    int64_t aRxTimeUs, uint64_t& aFirstIndex);

  void OnNodeStatus(uint32_t aMacRetries, uint32_t aMacTxFailures);

  NodeStats Snapshot() const;
  const LossTracker& Tracker() const { return mTracker; }
  double SamplePeriodUs() const;

 private:
  double WindowLossPct(int64_t aWindowUs) const;
  bool IsRestart(uint32_t aCounter, int64_t aSampleTimeUs) const;
  void StartNewSequence();

  LossTracker mTracker;
  unsigned mCounterBits;
  size_t mWindow;
  LossCounts mPastCounts;  // the runs before the last restart
  std::map<uint64_t, uint64_t> mPastBursts;
  NodeStats mStats;
  bool mHaveTransit = false;
  double mLastTransitUs = 0.0;
  bool mHavePeriodBase = false;
  uint64_t mBaseIndex = 0;
  int64_t mBaseTimeUs = 0;
  uint64_t mLastIndex = 0;
  int64_t mLastTimeUs = 0;
};

}  // namespace bsn::host
