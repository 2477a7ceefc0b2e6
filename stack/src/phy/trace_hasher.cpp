// FNV-1a (64-bit) over the fields of every medium event.
#include "bsn/phy/trace_hasher.hpp"

#include <cmath>

namespace bsn::phy {

void TraceHasher::Mix(const void* aData, size_t aLength) {
  const uint8_t* bytes = static_cast<const uint8_t*>(aData);
  for (size_t i = 0; i < aLength; ++i) {
    mHash ^= bytes[i];
    mHash *= 0x100000001b3ULL;
  }
}

void TraceHasher::HandleTxStart(const TxTrace& aTx) {
  ++mEvents;
  MixInt(1);
  MixInt(aTx.signalId);
  MixInt(aTx.node);
  MixInt(aTx.isFrame);
  MixInt(aTx.channel);
  MixDouble(aTx.powerDbm);
  MixInt(aTx.start);
  MixInt(aTx.end);
  if (aTx.psdu != nullptr) Mix(aTx.psdu, aTx.length);
}

void TraceHasher::HandleTxEnd(const TxTrace& aTx, bool aAborted) {
  ++mEvents;
  MixInt(2);
  MixInt(aTx.signalId);
  MixInt(aAborted);
}

void TraceHasher::HandleRxOutcome(const RxTrace& aRx) {
  ++mEvents;
  MixInt(3);
  MixInt(aRx.signalId);
  MixInt(aRx.rxNode);
  MixInt(static_cast<int64_t>(aRx.outcome));
  MixInt(aRx.time);
  MixDouble(aRx.rxPowerDbm);
  MixDouble(aRx.sinrDb);
  MixInt(aRx.bitErrors);
  MixInt(aRx.rssiDbm);
  MixInt(aRx.lqi);
}

}  // namespace bsn::phy
