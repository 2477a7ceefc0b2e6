// GTS allocation, deallocation, layout and expiry (802.15.4-2006 7.5.7).
#include "bsn/mac/beacon/gts_manager.hpp"

namespace bsn::mac {

void GtsManager::Reset(const SuperframeTiming& aTiming) {
  mTiming = aTiming;
  mPermit = true;
  mCount = 0;
  mAnnouncementCount = 0;
}

GtsIndication GtsManager::HandleRequest(ShortAddress aDevice, const GtsCharacteristics& aCharacteristics) {
  GtsIndication indication{aDevice, aCharacteristics, Status::kSuccess, 0};
  const bool rx = aCharacteristics.receiveOnly;
  if (!aCharacteristics.allocation) {
    for (uint8_t i = 0; i < mCount; ++i) {
      if (mGts[i].device == aDevice && mGts[i].receiveOnly == rx) {
        indication.startSlot = mGts[i].startSlot;
        Remove(i);
        return indication;
      }
    }
    indication.status = Status::kInvalidParameter;
    return indication;
  }
  // New GTSs go just before the current CFP (7.5.7.2: the CFP grows
  // towards the CAP); the CAP must keep aMinCAPLength.
  const uint8_t cfpStart = static_cast<uint8_t>(FinalCapSlot() + 1);
  const uint8_t length = aCharacteristics.length;
  const bool duplicate = Find(aDevice, rx) != nullptr;
  const bool fits = length > 0 && length < cfpStart &&
                    mTiming.CapEndUs(static_cast<uint8_t>(cfpStart - length - 1)) >= kMinCapUs;
  if (!mPermit || mCount == kMaxGts || duplicate || !fits) {
    indication.status = Status::kDenied;
    Announce(aDevice, rx, 0, length);
    return indication;
  }
  Gts& gts = mGts[mCount++];
  gts = Gts{aDevice, rx, static_cast<uint8_t>(cfpStart - length), length, 0};
  indication.startSlot = gts.startSlot;
  Announce(aDevice, rx, gts.startSlot, length);
  return indication;
}

void GtsManager::NoteUsed(ShortAddress aDevice, bool aReceiveOnly) {
  for (uint8_t i = 0; i < mCount; ++i) {
    if (mGts[i].device == aDevice && mGts[i].receiveOnly == aReceiveOnly) mGts[i].idleSuperframes = 0;
  }
}

uint16_t GtsManager::ExpirySuperframes() const {
  const uint8_t bo = mTiming.BeaconOrder();
  const uint16_t n = bo <= 8 ? static_cast<uint16_t>(1u << (8 - bo)) : 1;
  return static_cast<uint16_t>(2 * n);
}

uint8_t GtsManager::HandleSuperframeStart() {
  uint8_t expired = 0;
  for (uint8_t i = 0; i < mCount;) {
    if (++mGts[i].idleSuperframes > ExpirySuperframes()) {
      Announce(mGts[i].device, mGts[i].receiveOnly, 0, mGts[i].length);
      const Gts gone = mGts[i];
      Remove(i);
      ++expired;
      if (mExpiryObserver != nullptr) mExpiryObserver->HandleGtsExpired(gone);
    } else {
      ++i;
    }
  }
  return expired;
}

// The remaining GTSs move towards the end of the superframe so the CFP
// stays contiguous and the CAP grows back (7.5.7.5 GTS reallocation).
void GtsManager::Remove(uint8_t aIndex) {
  for (uint8_t i = aIndex; i + 1 < mCount; ++i) mGts[i] = mGts[i + 1];
  --mCount;
  Relayout();
}

void GtsManager::Relayout() {
  uint8_t next = kNumSuperframeSlots;
  for (uint8_t i = 0; i < mCount; ++i) {
    next = static_cast<uint8_t>(next - mGts[i].length);
    if (mGts[i].startSlot != next) {
      mGts[i].startSlot = next;
      Announce(mGts[i].device, mGts[i].receiveOnly, next, mGts[i].length);
    }
  }
}

uint8_t GtsManager::FinalCapSlot() const {
  uint8_t start = kNumSuperframeSlots;
  for (uint8_t i = 0; i < mCount; ++i) {
    if (mGts[i].startSlot < start) start = mGts[i].startSlot;
  }
  return static_cast<uint8_t>(start - 1);
}

const Gts* GtsManager::Find(ShortAddress aDevice, bool aReceiveOnly) const {
  for (uint8_t i = 0; i < mCount; ++i) {
    if (mGts[i].device == aDevice && mGts[i].receiveOnly == aReceiveOnly) return &mGts[i];
  }
  return nullptr;
}

void GtsManager::Announce(ShortAddress aDevice, bool aReceiveOnly, uint8_t aStartSlot, uint8_t aLength) {
  // One descriptor per (device, direction): a newer one replaces it.
  for (uint8_t i = 0; i < mAnnouncementCount; ++i) {
    GtsDescriptor& d = mAnnouncements[i].descriptor;
    if (d.shortAddress == aDevice && d.receiveOnly == aReceiveOnly) {
      d.startSlot = aStartSlot;
      d.length = aLength;
      mAnnouncements[i].remaining = kGtsDescPersistenceTime;
      return;
    }
  }
  if (mAnnouncementCount == kMaxGtsDescriptors) {
    // Full: the oldest announcement gives way.
    for (uint8_t i = 0; i + 1 < mAnnouncementCount; ++i) mAnnouncements[i] = mAnnouncements[i + 1];
    --mAnnouncementCount;
  }
  mAnnouncements[mAnnouncementCount++] = {GtsDescriptor{aDevice, aStartSlot, aLength, aReceiveOnly},
                                          kGtsDescPersistenceTime};
}

void GtsManager::UpdateBeacon(BeaconFields& aFields) {
  static_cast<void>(HandleSuperframeStart());  // the count is for callers that tick it themselves
  aFields.superframe.finalCapSlot = FinalCapSlot();
  aFields.gtsPermit = mPermit;
  aFields.gtsCount = 0;
  for (uint8_t i = 0; i < mAnnouncementCount; ++i) aFields.gts[aFields.gtsCount++] = mAnnouncements[i].descriptor;
  // Each announcement rides in aGTSDescPersistenceTime beacons.
  uint8_t kept = 0;
  for (uint8_t i = 0; i < mAnnouncementCount; ++i) {
    if (--mAnnouncements[i].remaining > 0) mAnnouncements[kept++] = mAnnouncements[i];
  }
  mAnnouncementCount = kept;
}

}  // namespace bsn::mac
