// TraceHasher: a Medium observer folding every tx start and rx outcome into
// a 64-bit hash (FNV-1a over frame octets, one multiply-xorshift step per
// 64-bit field, which keeps it off the simulator's profile), so a test can
// say "same seed, same run" with one number. Doubles are hashed after
// rounding to 1e-6 so the hash reflects the run, not the last bit of a libm
// call.
#pragma once

#include <cmath>
#include <cstdint>

#include "bsn/phy/medium.hpp"

namespace bsn::phy {

class TraceHasher final : public MediumObserver {
 public:
  void HandleTxStart(const TxTrace& aTx) override;
  void HandleTxEnd(const TxTrace& aTx, bool aAborted) override;
  void HandleRxOutcome(const RxTrace& aRx) override;

  uint64_t Hash() const { return mHash; }
  uint64_t Events() const { return mEvents; }

 private:
  void Mix(const void* aData, size_t aLength);
  void MixInt(int64_t aValue) {
    mHash = (mHash ^ static_cast<uint64_t>(aValue)) * 0x100000001b3ULL;
    mHash ^= mHash >> 29;
  }
  // Inline: two per rx outcome, at every receiver of every frame.
  void MixDouble(double aValue) {
    if (!std::isfinite(aValue)) {
      MixInt(aValue > 0 ? INT64_MAX : INT64_MIN);
      return;
    }
    // std::llround, inline (the libm call was a third of the hasher's cost):
    // half away from zero. Below 2^52 the truncation and the remainder are exact.
    const double scaled = aValue * 1e6;
    if (!(std::fabs(scaled) < 4.0e15)) {
      MixInt(std::llround(scaled));
      return;
    }
    const int64_t whole = static_cast<int64_t>(scaled);
    const double rest = scaled - static_cast<double>(whole);
    MixInt(rest >= 0.5 ? whole + 1 : (rest <= -0.5 ? whole - 1 : whole));
  }

  uint64_t mHash = 0xcbf29ce484222325ULL;
  uint64_t mEvents = 0;
};

}  // namespace bsn::phy
