// A direct-mapped memo of one function of a double (its result a double or a
// small struct of them), keyed on the exact bits of its argument. The Medium converts between dB and mW for every receiver
// of every frame, and in a network with fixed positions the same few link
// powers, SINRs and RSSI sums recur: a hit costs a multiply and a compare
// where std::pow / std::log10 cost a hundred instructions or more. Results
// are the function's own, so a run is bit-identical with or without it.
//
// The slots come zero-filled from calloc, which is an empty memo (valid
// false): the big BER tables are 100 KB each, and writing them at start-up
// page-faulted every page of them before the first frame (half a
// millisecond of a short run); untouched, the pages are never mapped.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>

namespace bsn::phy {

template <auto Function, size_t kSlots = 512>
class DbMemo {
  using Result = decltype(Function(0.0));
  static_assert((kSlots & (kSlots - 1)) == 0, "kSlots must be a power of two");

 public:
  DbMemo() : mSlots(static_cast<Slot*>(std::calloc(kSlots, sizeof(Slot)))) {
    if (mSlots == nullptr) throw std::bad_alloc();  // host only (the simulator)
  }
  ~DbMemo() { std::free(mSlots); }
  DbMemo(const DbMemo&) = delete;
  DbMemo& operator=(const DbMemo&) = delete;

  Result operator()(double aValue) {
    uint64_t bits;
    std::memcpy(&bits, &aValue, sizeof(bits));
    // Fibonacci hashing: the top bits of the product spread nearby doubles.
    Slot& slot = mSlots[(bits * 0x9e3779b97f4a7c15ULL) >> (64 - kShift)];
    if (slot.valid && slot.key == bits) return slot.result;
    slot.valid = true;
    slot.key = bits;
    slot.result = Function(aValue);
    return slot.result;
  }

 private:
  static constexpr unsigned Log2(size_t aValue) { return aValue <= 1 ? 0 : 1 + Log2(aValue / 2); }
  static constexpr unsigned kShift = Log2(kSlots);

  // Trivial, so zero-filled storage holds valid Slots (all empty).
  struct Slot {
    uint64_t key;
    Result result;
    bool valid;
  };
  Slot* mSlots;
};

}  // namespace bsn::phy
