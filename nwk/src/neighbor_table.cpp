// Neighbour table bookkeeping, LQI link cost and parent choice
// (05-3474 3.6.1.5, 3.6.3.1, 3.6.1.4.1.1).
#include "bsn/nwk/neighbor_table.hpp"

namespace bsn::nwk {

uint8_t CalculateLinkCost(uint8_t aLqi) {
  if (aLqi == 0) return 7;
  // round(1 / p^4) with p = lqi / 255, in integers: (255^4 + lqi^4 / 2) / lqi^4.
  const uint64_t lqi4 = static_cast<uint64_t>(aLqi) * aLqi * aLqi * aLqi;
  const uint64_t full4 = 255ull * 255 * 255 * 255;
  const uint64_t cost = (full4 + lqi4 / 2) / lqi4;
  return static_cast<uint8_t>(cost > 7 ? 7 : (cost < 1 ? 1 : cost));
}

const Neighbor* NeighborTable::FindByShort(uint16_t aShortAddress) const {
  for (size_t i = 0; i < mCount; ++i) {
    if (mEntries[i].shortAddress == aShortAddress) return &mEntries[i];
  }
  return nullptr;
}

Neighbor* NeighborTable::FindByShort(uint16_t aShortAddress) {
  // One search for both: the entry is ours to change when the table is.
  return const_cast<Neighbor*>(static_cast<const NeighborTable&>(*this).FindByShort(aShortAddress));
}

Neighbor* NeighborTable::FindByExtended(uint64_t aExtendedAddress) {
  for (size_t i = 0; i < mCount; ++i) {
    if (mEntries[i].extendedAddress == aExtendedAddress) return &mEntries[i];
  }
  return nullptr;
}

const Neighbor* NeighborTable::Parent() const {
  for (size_t i = 0; i < mCount; ++i) {
    if (mEntries[i].relationship == Relationship::kParent) return &mEntries[i];
  }
  return nullptr;
}

Error NeighborTable::Update(const Neighbor& aNeighbor, Neighbor*& aEntry) {
  aEntry = aNeighbor.extendedAddress != 0 ? FindByExtended(aNeighbor.extendedAddress)
                                          : FindByShort(aNeighbor.shortAddress);
  if (aEntry == nullptr && mCount < kMaxNeighbors) aEntry = &mEntries[mCount++];
  if (aEntry == nullptr) {
    // Full: replace the stalest entry that carries no relationship we depend on.
    for (size_t i = 0; i < mCount; ++i) {
      Neighbor& e = mEntries[i];
      if (e.relationship == Relationship::kParent || e.relationship == Relationship::kChild) continue;
      if (aEntry == nullptr || e.lastHeard < aEntry->lastHeard) aEntry = &e;
    }
    if (aEntry == nullptr) return Error::kNoBufs;
  }
  *aEntry = aNeighbor;
  return Error::kNone;
}

Error NeighborTable::Remove(uint16_t aShortAddress) {
  for (size_t i = 0; i < mCount; ++i) {
    if (mEntries[i].shortAddress != aShortAddress) continue;
    mEntries[i] = mEntries[--mCount];
    return Error::kNone;
  }
  return Error::kNotFound;
}

void NeighborTable::NoteReceived(uint16_t aShortAddress, uint8_t aLqi, TimeUs aNow) {
  Neighbor* entry = FindByShort(aShortAddress);
  if (entry == nullptr) return;
  entry->lqi = aLqi;
  entry->lastHeard = aNow;
}

const Neighbor* NeighborTable::ChooseParent(uint64_t aExtendedPanId, bool aAsRouter, uint8_t aMaxDepth,
                                            bool aRequirePermitJoining) const {
  const Neighbor* bestGood = nullptr;  // link cost <= 3: lowest depth, then highest LQI
  const Neighbor* bestAny = nullptr;   // fallback: highest LQI
  for (size_t i = 0; i < mCount; ++i) {
    const Neighbor& e = mEntries[i];
    const bool capacity = aAsRouter ? e.routerCapacity : e.endDeviceCapacity;
    const bool permit = e.permitJoining || !aRequirePermitJoining;
    if (e.extendedPanId != aExtendedPanId || !permit || !e.potentialParent) continue;
    if (aRequirePermitJoining && !capacity) continue;
    if (e.deviceType == DeviceType::kEndDevice || e.depth >= aMaxDepth) continue;
    if (bestAny == nullptr || e.lqi > bestAny->lqi) bestAny = &e;
    if (CalculateLinkCost(e.lqi) > 3) continue;
    if (bestGood == nullptr || e.depth < bestGood->depth || (e.depth == bestGood->depth && e.lqi > bestGood->lqi)) {
      bestGood = &e;
    }
  }
  return bestGood != nullptr ? bestGood : bestAny;
}

}  // namespace bsn::nwk
