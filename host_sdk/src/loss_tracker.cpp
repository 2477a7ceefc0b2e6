// Loss accounting: unwrap the counter against the highest index, keep a ring
// of received flags for the reorder window, and finalise missing runs into
// the burst histogram as they leave the window.
#include "bsn/host/loss_tracker.hpp"

#include <algorithm>
#include <stdexcept>

namespace bsn::host {

double LossCounts::LossPercent() const {
  const uint64_t expected = samplesReceived + samplesLost;
  return expected == 0 ? 0.0 : 100.0 * static_cast<double>(samplesLost) / static_cast<double>(expected);
}

LossTracker::LossTracker(unsigned aCounterBits, size_t aWindow) {
  if (aCounterBits < 2 || aCounterBits > 32) {
    throw std::invalid_argument("LossTracker: counter width must be 2..32 bits");
  }
  mCounterModulus = uint64_t{1} << aCounterBits;
  mCounterMask = static_cast<uint32_t>(mCounterModulus - 1);
  size_t window = 1;
  while (window < aWindow) {
    window <<= 1;
  }
  // A window wider than half the counter range could not tell "old" from "new".
  mWindow = std::min<uint64_t>(window, mCounterModulus / 2);
  mWindowMask = mWindow - 1;
  mBits.assign(std::max<size_t>(1, mWindow / 64), 0);
}

uint64_t LossTracker::Unwrap(uint32_t aCounter) const {
  const uint64_t counter = aCounter & mCounterMask;
  const uint64_t diff = (counter - (mHighest & mCounterMask)) & mCounterMask;
  if (diff < mCounterModulus / 2) {
    return mHighest + diff;
  }
  const uint64_t back = mCounterModulus - diff;
  // Below index 0 of the unwrapped sequence: report as the oldest possible.
  return back > mHighest ? UINT64_MAX : mHighest - back;
}

void LossTracker::SetBit(uint64_t aIndex, bool aValue) {
  uint64_t& word = mBits[(aIndex & mWindowMask) >> 6];
  const uint64_t bit = uint64_t{1} << (aIndex & 63);
  word = aValue ? (word | bit) : (word & ~bit);
}

void LossTracker::AdvanceTo(uint64_t aIndex) {
  // After the advance the window is (aIndex - window, aIndex].
  const uint64_t newTail = std::max<uint64_t>(mFirst, aIndex + 1 > mWindow ? aIndex + 1 - mWindow : 0);
  while (mFinalizedUpTo < newTail) {
    if (mFinalizedUpTo > mHighest) {
      // Never-seen slots beyond the old highest that skip the window entirely.
      mOpenRun += newTail - mFinalizedUpTo;
      mFinalizedUpTo = newTail;
      break;
    }
    if (Bit(mFinalizedUpTo)) {
      if (mOpenRun > 0) {
        ++mFinalBursts[mOpenRun];
        mOpenRun = 0;
      }
    } else {
      ++mOpenRun;
    }
    ++mFinalizedUpTo;
  }
  for (uint64_t i = std::max(mHighest + 1, newTail); i < aIndex; ++i) {
    SetBit(i, false);
  }
  SetBit(aIndex, true);
  mHighest = aIndex;
}

LossTracker::Outcome LossTracker::Add(uint32_t aCounter) {
  Outcome outcome;
  if (!mStarted) {
    mStarted = true;
    mFirst = aCounter & mCounterMask;
    mHighest = mFirst;
    mFinalizedUpTo = mFirst;
    SetBit(mFirst, true);
    mCounts.samplesReceived = 1;
    outcome.verdict = Verdict::kFirst;
    outcome.index = mFirst;
    return outcome;
  }
  // Nearly every sample is the next index: decided without the unwrap
  // (the same verdict as the general path below, which it would take).
  const uint64_t next = mHighest + 1;
  if (((aCounter ^ static_cast<uint32_t>(next)) & mCounterMask) == 0) {
    outcome.verdict = Verdict::kInOrder;
    outcome.index = next;
    ++mCounts.samplesReceived;
    AdvanceTo(next);
    return outcome;
  }
  const uint64_t index = Unwrap(aCounter);
  outcome.index = index;
  if (index != UINT64_MAX && index > mHighest) {
    outcome.gap = index - mHighest - 1;
    outcome.verdict = outcome.gap == 0 ? Verdict::kInOrder : Verdict::kAfterGap;
    mCounts.samplesLost += outcome.gap;
    ++mCounts.samplesReceived;
    AdvanceTo(index);
    return outcome;
  }
  if (index != UINT64_MAX && index < mFirst && mHighest - index < mWindow) {
    // Nothing has been finalised yet (the window still reaches the start),
    // so the sequence can start earlier.
    outcome.verdict = Verdict::kOutOfOrder;
    outcome.gapAfter = mFirst - index - 1;
    for (uint64_t i = index + 1; i < mFirst; ++i) {
      SetBit(i, false);
    }
    SetBit(index, true);
    mFirst = index;
    mFinalizedUpTo = index;
    mCounts.samplesLost += outcome.gapAfter;
    ++mCounts.samplesReceived;
    ++mCounts.outOfOrder;
    return outcome;
  }
  if (index == UINT64_MAX || index < mFinalizedUpTo || index < mFirst) {
    outcome.verdict = Verdict::kLate;
    ++mCounts.late;
    return outcome;
  }
  if (Bit(index)) {
    outcome.verdict = Verdict::kDuplicate;
    ++mCounts.duplicates;
    return outcome;
  }
  SetBit(index, true);
  outcome.verdict = Verdict::kOutOfOrder;
  --mCounts.samplesLost;
  ++mCounts.samplesReceived;
  ++mCounts.outOfOrder;
  return outcome;
}

bool LossTracker::AddInOrderRun(uint32_t aCounter, size_t aCount, uint64_t& aFirstIndex) {
  if (!mStarted || aCount == 0 || ((aCounter ^ static_cast<uint32_t>(mHighest + 1)) & mCounterMask) != 0) {
    return false;
  }
  aFirstIndex = mHighest + 1;
  for (size_t k = 0; k < aCount; ++k) {
    const uint64_t index = mHighest + 1;
    const uint64_t newTail = std::max<uint64_t>(mFirst, index + 1 > mWindow ? index + 1 - mWindow : 0);
    if (mFinalizedUpTo + 1 < newTail || mFinalizedUpTo > mHighest) {
      AdvanceTo(index);  // more than one slot leaves the window: the general step
      continue;
    }
    if (mFinalizedUpTo < newTail) {  // the one slot at the tail leaves the window
      if (!Bit(mFinalizedUpTo)) {
        ++mOpenRun;
      } else if (mOpenRun > 0) {
        ++mFinalBursts[mOpenRun];
        mOpenRun = 0;
      }
      ++mFinalizedUpTo;
    }
    mBits[(index & mWindowMask) >> 6] |= uint64_t{1} << (index & 63);
    mHighest = index;
  }
  mCounts.samplesReceived += aCount;
  return true;
}

bool LossTracker::WasReceived(uint64_t aIndex) const {
  if (!mStarted || aIndex > mHighest || aIndex < mFinalizedUpTo || aIndex < mFirst) {
    return false;
  }
  return Bit(aIndex);
}

std::map<uint64_t, uint64_t> LossTracker::BurstHistogram() const {
  std::map<uint64_t, uint64_t> bursts = mFinalBursts;
  if (!mStarted) {
    return bursts;
  }
  uint64_t run = mOpenRun;
  for (uint64_t i = mFinalizedUpTo; i <= mHighest; ++i) {
    if (Bit(i)) {
      if (run > 0) {
        ++bursts[run];
        run = 0;
      }
    } else {
      ++run;
    }
  }
  return bursts;  // the highest slot is always received, so no run is left open
}

uint64_t LossTracker::MissingInLast(uint64_t aSlots, uint64_t* aSlotsCounted) const {
  uint64_t missing = 0;
  uint64_t counted = 0;
  if (mStarted && aSlots > 0) {
    const uint64_t available = mHighest - std::max(mFirst, mFinalizedUpTo) + 1;
    counted = std::min<uint64_t>({aSlots, available, mWindow});
    for (uint64_t i = mHighest + 1 - counted; i <= mHighest; ++i) {
      missing += Bit(i) ? 0 : 1;
    }
  }
  if (aSlotsCounted != nullptr) {
    *aSlotsCounted = counted;
  }
  return missing;
}

}  // namespace bsn::host
