// Per-node link statistics (see node_stats.hpp).
#include "bsn/host/node_stats.hpp"

#include <cmath>

namespace bsn::host {

void RunningStat::Add(double aValue) {
  if (count == 0 || aValue < min) {
    min = aValue;
  }
  if (count == 0 || aValue > max) {
    max = aValue;
  }
  ++count;
  sum += aValue;
}

void NodeStatsCollector::OnFrame(int64_t aRxTimeUs, int aRssiDbm, int aLqi, int64_t aFirstSampleTimeUs) {
  ++mStats.framesReceived;
  mStats.rssiDbm.Add(aRssiDbm);
  mStats.lqi.Add(aLqi);
  // RFC 3550 6.4.1: J += (|D| - J) / 16, D the change in transit time.
  const double transit = static_cast<double>(aRxTimeUs - aFirstSampleTimeUs);
  if (mHaveTransit) {
    const double d = std::fabs(transit - mLastTransitUs);
    mStats.jitterUs += (d - mStats.jitterUs) / 16.0;
  }
  mHaveTransit = true;
  mLastTransitUs = transit;
}

// A counter at or behind the highest one seen is a duplicate or a late
// sample only if its time is not later: within one run, sample time grows
// with the index. Later means the node started counting again.
bool NodeStatsCollector::IsRestart(uint32_t aCounter, int64_t aSampleTimeUs) const {
  if (mTracker.Counts().samplesReceived == 0 || aSampleTimeUs <= mLastTimeUs) {
    return false;
  }
  const uint64_t modulus = uint64_t{1} << mCounterBits;
  const uint64_t diff = (static_cast<uint64_t>(aCounter) - mLastIndex) & (modulus - 1);
  return diff == 0 || diff >= modulus / 2;
}

void NodeStatsCollector::StartNewSequence() {
  const LossCounts counts = mTracker.Counts();
  mPastCounts.samplesReceived += counts.samplesReceived;
  mPastCounts.samplesLost += counts.samplesLost;
  mPastCounts.duplicates += counts.duplicates;
  mPastCounts.outOfOrder += counts.outOfOrder;
  mPastCounts.late += counts.late;
  for (const auto& [length, count] : mTracker.BurstHistogram()) {
    mPastBursts[length] += count;
  }
  mTracker = LossTracker(mCounterBits, mWindow);
  mHavePeriodBase = false;
  mLastIndex = 0;
  ++mStats.sequenceRestarts;
}

LossTracker::Outcome NodeStatsCollector::OnSample(uint32_t aCounter, int64_t aSampleTimeUs, int64_t aRxTimeUs) {
  if (IsRestart(aCounter, aSampleTimeUs)) {
    StartNewSequence();
  }
  const LossTracker::Outcome outcome = mTracker.Add(aCounter);
  if (outcome.verdict == LossTracker::Verdict::kDuplicate || outcome.verdict == LossTracker::Verdict::kLate) {
    return outcome;
  }
  mStats.latencyUs.Add(static_cast<double>(aRxTimeUs - aSampleTimeUs));
  if (outcome.verdict == LossTracker::Verdict::kFirst || outcome.index < mBaseIndex) {
    mHavePeriodBase = true;
    mBaseIndex = outcome.index;
    mBaseTimeUs = aSampleTimeUs;
  }
  if (outcome.index >= mLastIndex || outcome.verdict == LossTracker::Verdict::kFirst) {
    mLastIndex = outcome.index;
    mLastTimeUs = aSampleTimeUs;
  }
  return outcome;
}

bool NodeStatsCollector::OnInOrderRun(uint32_t aCounter, size_t aCount, int64_t aFirstSampleTimeUs, uint32_t aPeriodUs,
                                      int64_t aRxTimeUs, uint64_t& aFirstIndex) {
  // The next counter is never a restart (IsRestart: its distance from the
  // last index is 1), nor a new period base (that needs kFirst or an index
  // below the base).
  if (!mTracker.AddInOrderRun(aCounter, aCount, aFirstIndex)) {
    return false;
  }
  // Latencies fall by one period per sample: the first is the largest, the
  // last the smallest. Whole microseconds, so the sum is exact in one add as
  // it is in aCount adds (below 2^53).
  const int64_t lastTime = aFirstSampleTimeUs + static_cast<int64_t>(aCount - 1) * aPeriodUs;
  const auto first = static_cast<double>(aRxTimeUs - aFirstSampleTimeUs);
  const auto last = static_cast<double>(aRxTimeUs - lastTime);
  RunningStat& latency = mStats.latencyUs;
  if (latency.count == 0 || last < latency.min) latency.min = last;
  if (latency.count == 0 || first > latency.max) latency.max = first;
  latency.count += aCount;
  const int64_t sum = static_cast<int64_t>(aCount) * (aRxTimeUs - aFirstSampleTimeUs) -
                      static_cast<int64_t>(aCount * (aCount - 1) / 2) * aPeriodUs;
  latency.sum += static_cast<double>(sum);
  mLastIndex = aFirstIndex + aCount - 1;
  mLastTimeUs = lastTime;
  return true;
}

void NodeStatsCollector::OnNodeStatus(uint32_t aMacRetries, uint32_t aMacTxFailures) {
  mStats.haveNodeStatus = true;
  mStats.macRetries = aMacRetries;
  mStats.macTxFailures = aMacTxFailures;
}

double NodeStatsCollector::SamplePeriodUs() const {
  if (!mHavePeriodBase || mLastIndex <= mBaseIndex) {
    return 0.0;
  }
  return static_cast<double>(mLastTimeUs - mBaseTimeUs) / static_cast<double>(mLastIndex - mBaseIndex);
}

double NodeStatsCollector::WindowLossPct(int64_t aWindowUs) const {
  const double period = SamplePeriodUs();
  if (period <= 0.0) {
    return 0.0;
  }
  const auto slots = static_cast<uint64_t>(std::llround(static_cast<double>(aWindowUs) / period));
  uint64_t counted = 0;
  const uint64_t missing = mTracker.MissingInLast(slots == 0 ? 1 : slots, &counted);
  return counted == 0 ? 0.0 : 100.0 * static_cast<double>(missing) / static_cast<double>(counted);
}

NodeStats NodeStatsCollector::Snapshot() const {
  NodeStats stats = mStats;
  stats.loss = mTracker.Counts();
  stats.loss.samplesReceived += mPastCounts.samplesReceived;
  stats.loss.samplesLost += mPastCounts.samplesLost;
  stats.loss.duplicates += mPastCounts.duplicates;
  stats.loss.outOfOrder += mPastCounts.outOfOrder;
  stats.loss.late += mPastCounts.late;
  stats.burstHistogram = mTracker.BurstHistogram();
  for (const auto& [length, count] : mPastBursts) {
    stats.burstHistogram[length] += count;
  }
  stats.samplePeriodUs = SamplePeriodUs();
  stats.lossPct1s = WindowLossPct(1000000);
  stats.lossPct10s = WindowLossPct(10000000);
  return stats;
}

}  // namespace bsn::host
