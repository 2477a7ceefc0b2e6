// A direct-mapped memo of one function of a double, keyed on the exact bits
// of its argument. The Medium converts between dB and mW for every receiver
// of every frame, and in a network with fixed positions the same few link
// powers, SINRs and RSSI sums recur: a hit costs a multiply and a compare
// where std::pow / std::log10 cost a hundred instructions or more. Results
// are the function's own, so a run is bit-identical with or without it.
#pragma once

#include <array>
#include <cstdint>
#include <cstring>

namespace bsn::phy {

template <double (*Function)(double), size_t kSlots = 512>
class DbMemo {
  static_assert((kSlots & (kSlots - 1)) == 0, "kSlots must be a power of two");

 public:
  DbMemo() {
    for (Slot& slot : mSlots) slot.valid = false;
  }

  double operator()(double aValue) {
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

  struct Slot {
    uint64_t key;
    double result;
    bool valid;
  };
  std::array<Slot, kSlots> mSlots;
};

}  // namespace bsn::phy
