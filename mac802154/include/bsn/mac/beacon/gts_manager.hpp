// Guaranteed time slots on the PAN coordinator (802.15.4-2006 7.5.7):
// allocation and deallocation from GTS request commands, the CFP laid out
// from the end of the active superframe towards the CAP, the CAP kept at
// aMinCAPLength or more, at most 7 GTSs, GTS descriptors announced in the
// beacon for aGTSDescPersistenceTime beacons, and expiry of GTSs a device
// stopped using. Pure bookkeeping: the beacon transmitter asks it for the
// beacon's GTS fields through BeaconContent.
#pragma once

#include <cstdint>

#include "bsn/mac/beacon.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/mac/mac_command.hpp"
#include "bsn/mac/mac_status.hpp"

namespace bsn::mac {

// aGTSDescPersistenceTime (Table 85): beacons that carry a new descriptor.
constexpr uint8_t kGtsDescPersistenceTime = 4;
constexpr uint8_t kMaxGts = 7;

struct Gts {
  ShortAddress device = 0;
  bool receiveOnly = false;  // Direction: coordinator to device
  uint8_t startSlot = 0;
  uint8_t length = 0;
  uint16_t idleSuperframes = 0;  // Superframes since the device last used it
};

// The outcome of one request, for MLME-GTS.indication.
struct GtsIndication {
  ShortAddress device;
  GtsCharacteristics characteristics;
  Status status;       // kSuccess, or kDenied for a refused allocation
  uint8_t startSlot;   // Allocated start slot (0 when denied)
};

// Told of each GTS the manager takes back because its device stopped
// using it (the Mac turns it into MLME-GTS.indication).
class GtsExpiryObserver {
 protected:
  ~GtsExpiryObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void HandleGtsExpired(const Gts& aGts) = 0;
};

class GtsManager final : public BeaconContent {
 public:
  // aTiming: the PAN's orders (the CAP must keep aMinCAPLength).
  explicit GtsManager(const SuperframeTiming& aTiming) : mTiming(aTiming) {}

  // A new PAN (MLME-START): no GTSs, nothing announced, permitted.
  void Reset(const SuperframeTiming& aTiming);
  void SetExpiryObserver(GtsExpiryObserver* aObserver) { mExpiryObserver = aObserver; }

  // macGTSPermit.
  void SetPermit(bool aPermit) { mPermit = aPermit; }
  // A GTS request command from aDevice (short address). Allocation: kDenied
  // when GTSs are not permitted, 7 exist, the device has one in that
  // direction already, the length is 0 or the CAP would shrink below
  // aMinCAPLength; otherwise placed at the end of the CFP. A denial is
  // announced too (start slot 0, 7.5.7.2). Deallocation of an unknown GTS
  // is ignored (kInvalidParameter).
  GtsIndication HandleRequest(ShortAddress aDevice, const GtsCharacteristics& aCharacteristics);
  // The device transmitted in (or received in) its GTS this superframe.
  void NoteUsed(ShortAddress aDevice, bool aReceiveOnly);
  // Once per beacon (UpdateBeacon calls it): ages idle GTSs and expires those
  // unused for 2·n superframes, n = 2^(8-BO) for BO <= 8, else 1 (7.5.7.6),
  // announcing the expiry with start slot 0. Returns the number expired.
  uint8_t HandleSuperframeStart();

  uint8_t FinalCapSlot() const;
  uint8_t Count() const { return mCount; }
  const Gts* Find(ShortAddress aDevice, bool aReceiveOnly) const;
  const Gts& At(uint8_t aIndex) const { return mGts[aIndex]; }

  // BeaconContent: expiry, then the final CAP slot, GTS permit and the
  // descriptors still within their persistence.
  void UpdateBeacon(BeaconFields& aFields) override;

 private:
  struct Announcement {
    GtsDescriptor descriptor;
    uint8_t remaining;
  };
  void Announce(ShortAddress aDevice, bool aReceiveOnly, uint8_t aStartSlot, uint8_t aLength);
  void Remove(uint8_t aIndex);
  void Relayout();
  uint16_t ExpirySuperframes() const;

  SuperframeTiming mTiming;
  GtsExpiryObserver* mExpiryObserver = nullptr;
  bool mPermit = true;
  Gts mGts[kMaxGts];
  uint8_t mCount = 0;
  Announcement mAnnouncements[kMaxGtsDescriptors];
  uint8_t mAnnouncementCount = 0;
};

}  // namespace bsn::mac
