// TraceHasher: a Medium observer folding every tx start and rx outcome into
// a 64-bit hash (FNV-1a over frame octets, one multiply-xorshift step per
// 64-bit field, which keeps it off the simulator's profile), so a test can
// say "same seed, same run" with one number. Doubles are hashed after
// rounding to 1e-6 so the hash reflects the run, not the last bit of a libm
// call.
#pragma once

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
  void MixDouble(double aValue);

  uint64_t mHash = 0xcbf29ce484222325ULL;
  uint64_t mEvents = 0;
};

}  // namespace bsn::phy
