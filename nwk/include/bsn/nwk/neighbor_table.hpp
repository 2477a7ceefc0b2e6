// The NWK neighbour table (05-3474 3.6.1.5, Table 3-48 of r17): what a
// device knows of the devices it hears, fed by beacons during discovery and
// by every received frame afterwards; link cost from LQI; and the parent
// choice of a joining device (3.6.1.4.1.1).
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/stack/error.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::nwk {

constexpr size_t kMaxNeighbors = 32;
static_assert(kMaxNeighbors >= 2 && kMaxNeighbors <= 255, "index fits a byte");

enum class DeviceType : uint8_t { kCoordinator = 0, kRouter = 1, kEndDevice = 2 };

// Relationship field (Table 3-48).
enum class Relationship : uint8_t {
  kParent = 0,
  kChild = 1,
  kSibling = 2,
  kNone = 3,
  kPreviousChild = 4,
  kUnauthenticatedChild = 5,
};

struct Neighbor {
  uint64_t extendedAddress = 0;
  uint16_t shortAddress = 0xffff;
  uint16_t panId = 0xffff;
  uint64_t extendedPanId = 0;
  uint8_t channel = 0;
  DeviceType deviceType = DeviceType::kEndDevice;
  Relationship relationship = Relationship::kNone;
  bool rxOnWhenIdle = false;
  uint8_t depth = 0;
  bool permitJoining = false;
  bool routerCapacity = false;     // From its beacon.
  bool endDeviceCapacity = false;  // From its beacon.
  bool potentialParent = true;     // Cleared after a failed join through it.
  uint8_t lqi = 0;
  uint8_t outgoingCost = 0;  // From its link status, 0 = unknown.
  uint8_t updateId = 0;
  TimeUs lastHeard = 0;
};

// Link cost from LQI (3.6.3.1): C = min(7, round(1 / p^4)) with the delivery
// probability p estimated as LQI / 255; the spec leaves the estimate of p to
// the implementation. An LQI of 0 costs 7.
uint8_t CalculateLinkCost(uint8_t aLqi);

class NeighborTable {
 public:
  // Adds or refreshes the entry with this extended address (or, when the
  // extended address is 0 = unknown, this short address). When full, the
  // stalest entry that is neither parent nor child is replaced; kNoBufs if
  // every entry is a parent or child.
  [[nodiscard]] Error Update(const Neighbor& aNeighbor, Neighbor*& aEntry);
  Neighbor* FindByShort(uint16_t aShortAddress);
  // For readers that only look (a MAC/NWK policy asking about a child).
  const Neighbor* FindByShort(uint16_t aShortAddress) const;
  Neighbor* FindByExtended(uint64_t aExtendedAddress);
  const Neighbor* Parent() const;
  [[nodiscard]] Error Remove(uint16_t aShortAddress);
  void Clear() { mCount = 0; }

  // Records a frame heard from aShortAddress (LQI and time), if known.
  void NoteReceived(uint16_t aShortAddress, uint8_t aLqi, TimeUs aNow);

  size_t Count() const { return mCount; }
  const Neighbor& At(size_t aIndex) const { return mEntries[aIndex]; }
  Neighbor& At(size_t aIndex) { return mEntries[aIndex]; }

  // The parent a device joining network aExtendedPanId should try first
  // (3.6.1.4.1.1): an entry of that network that permits joining, has
  // capacity for this kind of device (aAsRouter), is still a potential
  // parent and, for tree addressing, is not at aMaxDepth. Among those with
  // link cost <= 3 the lowest depth wins, then the highest LQI; if none has
  // cost <= 3 the highest LQI wins. nullptr when there is none.
  // A rejoin (aRequirePermitJoining false) may use a parent that is not
  // currently permitting association.
  const Neighbor* ChooseParent(uint64_t aExtendedPanId, bool aAsRouter, uint8_t aMaxDepth,
                               bool aRequirePermitJoining = true) const;

 private:
  Neighbor mEntries[kMaxNeighbors];
  size_t mCount = 0;
};

}  // namespace bsn::nwk
