// Fixed-capacity transaction queue for indirect transmission.
#include "bsn/mac/indirect_queue.hpp"

#include <cstring>

namespace bsn::mac {

Error IndirectQueue::Add(const MacAddress& aDst, TimeUs aExpiry, TransactionKind aKind, uint8_t aHandle,
                         ByteView aPsdu) {
  if (aPsdu.size > sizeof(Transaction::psdu)) return Error::kInvalidArgs;
  for (uint8_t i = 0; i < kIndirectQueueCapacity; ++i) {
    if (mUsed[i]) continue;
    Transaction& t = mEntries[i];
    t.dst = aDst;
    t.expiry = aExpiry;
    t.kind = aKind;
    t.handle = aHandle;
    t.inFlight = false;
    t.length = static_cast<uint8_t>(aPsdu.size);
    std::memcpy(t.psdu, aPsdu.data, aPsdu.size);
    mUsed[i] = true;
    mOrder[i] = mNextOrder++;
    ++mCount;
    return Error::kNone;
  }
  return Error::kNoBufs;
}

int IndirectQueue::FindFirst(const MacAddress& aDst) const {
  int best = -1;
  for (uint8_t i = 0; i < kIndirectQueueCapacity; ++i) {
    if (mUsed[i] && !mEntries[i].inFlight && mEntries[i].dst == aDst && (best < 0 || mOrder[i] < mOrder[best])) best = i;
  }
  return best;
}

uint8_t IndirectQueue::CountFor(const MacAddress& aDst) const {
  uint8_t count = 0;
  for (uint8_t i = 0; i < kIndirectQueueCapacity; ++i) {
    if (mUsed[i] && mEntries[i].dst == aDst) ++count;
  }
  return count;
}

void IndirectQueue::Remove(int aIndex) {
  if (aIndex < 0 || aIndex >= kIndirectQueueCapacity || !mUsed[aIndex]) return;
  mUsed[aIndex] = false;
  --mCount;
}

int IndirectQueue::FindExpired(TimeUs aNow) const {
  for (uint8_t i = 0; i < kIndirectQueueCapacity; ++i) {
    if (mUsed[i] && !mEntries[i].inFlight && mEntries[i].expiry <= aNow) return i;
  }
  return -1;
}

TimeUs IndirectQueue::EarliestExpiry() const {
  TimeUs earliest = kTimeNever;
  for (uint8_t i = 0; i < kIndirectQueueCapacity; ++i) {
    // A transaction in flight ends with its transmission (FindExpired skips
    // it too): counting its expiry would re-arm the timer in the past forever.
    if (mUsed[i] && !mEntries[i].inFlight && mEntries[i].expiry < earliest) earliest = mEntries[i].expiry;
  }
  return earliest;
}

}  // namespace bsn::mac
