// Exact packet-loss accounting from a node's wrapping sample counter: which
// sample indices arrived, which are missing, duplicated or late, and the
// lengths of the missing runs (bursts).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace bsn::host {

// Running totals. A slot is "lost" while it is missing between the first and
// the highest index seen; a late arrival that fills it moves it from lost to
// out_of_order, so the totals stay exact under reordering.
struct LossCounts {
  uint64_t samplesReceived = 0;  // distinct sample indices received
  uint64_t samplesLost = 0;      // missing slots in [first, highest]
  uint64_t duplicates = 0;       // an index received again
  uint64_t outOfOrder = 0;       // arrived after a higher index and filled its gap
  uint64_t late = 0;             // older than the tracking window: cannot be classified
  // A sample below the first index seen (but inside the window) moves the
  // start of the sequence back: it counts as received and out of order, and
  // the slots between it and the old start as lost.

  // Lost / (received + lost) * 100; 0 when nothing was expected.
  double LossPercent() const;
};

class LossTracker {
 public:
  enum class Verdict : uint8_t {
    kFirst,       // the first sample: starts the sequence
    kInOrder,     // exactly the next index
    kAfterGap,    // a higher index; the slots in between are now lost
    kDuplicate,   // already received
    kOutOfOrder,  // older than the highest, filled a missing slot
    kLate,        // older than the window: cannot be classified, not counted
  };

  struct Outcome {
    Verdict verdict = Verdict::kFirst;
    uint64_t index = 0;  // the unwrapped (extended) sample index
    uint64_t gap = 0;       // slots newly declared lost before this one (kAfterGap)
    uint64_t gapAfter = 0;  // kOutOfOrder below the first index seen: slots newly lost
                            // between this one and that first index
  };

  // aCounterBits: width of the node's counter (1..32); it wraps modulo
  // 2^bits. aWindow: how many recent indices are remembered for duplicate and
  // reorder detection (rounded up to a power of two, at most 2^(bits-1)).
  explicit LossTracker(unsigned aCounterBits = 32, size_t aWindow = 16384);

  Outcome Add(uint32_t aCounter);

  // aCount samples with consecutive counters from aCounter, if aCounter is
  // the next index (the usual batch): the same as aCount Add() calls that
  // all answer kInOrder, in one call. Sets aFirstIndex to the unwrapped index
  // of the first. False (and nothing changed) when the run does not start at
  // the next index: then Add() each sample.
  bool AddInOrderRun(uint32_t aCounter, size_t aCount, uint64_t& aFirstIndex);

  const LossCounts& Counts() const { return mCounts; }
  bool Started() const { return mStarted; }
  uint64_t First() const { return mFirst; }
  uint64_t Highest() const { return mHighest; }
  size_t Window() const { return mWindow; }

  // Burst length -> number of bursts, counting every maximal run of missing
  // slots between received ones (the runs still in the window included).
  std::map<uint64_t, uint64_t> BurstHistogram() const;

  // Missing slots among the last aSlots indices up to the highest (aSlots is
  // capped at the window and at the slots since the first).
  uint64_t MissingInLast(uint64_t aSlots, uint64_t* aSlotsCounted = nullptr) const;

  // Whether an unwrapped index inside the window was received.
  bool WasReceived(uint64_t aIndex) const;

 private:
  uint64_t Unwrap(uint32_t aCounter) const;
  void AdvanceTo(uint64_t aIndex);
  bool Bit(uint64_t aIndex) const { return (mBits[(aIndex & mWindowMask) >> 6] >> (aIndex & 63)) & 1u; }
  void SetBit(uint64_t aIndex, bool aValue);

  uint32_t mCounterMask;
  uint64_t mCounterModulus;
  size_t mWindow;
  uint64_t mWindowMask;
  std::vector<uint64_t> mBits;  // ring of received flags for (highest - window, highest]

  bool mStarted = false;
  uint64_t mFirst = 0;
  uint64_t mHighest = 0;
  uint64_t mFinalizedUpTo = 0;  // indices below this have left the window
  uint64_t mOpenRun = 0;        // missing run in progress at the finalised edge
  std::map<uint64_t, uint64_t> mFinalBursts;
  LossCounts mCounts;
};

}  // namespace bsn::host
