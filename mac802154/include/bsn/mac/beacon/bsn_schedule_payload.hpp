// The BSN streaming schedule as carried in a standard beacon's payload,
// after the 6-octet network timestamp (docs/streaming.md, "Beacon payload
// layout"). The beacon frame itself stays a plain 802.15.4-2006 beacon, so
// sniffers read it as one; only our nodes interpret the payload.
//
//   octet 0      bits 0-3 version (1), bit 4 owner table present, bit 5
//                frames secured (aux header + MIC-32 in every slot), 6-7 0
//   octet 1      slot length, in units of 32 us (one octet on air)
//   octets 2-3   slot area start after the beacon's SHR start, 32 us units, LE
//   octet 4      R: retransmission slots (first in the slot area)
//   octet 5      N: data slots (after the retransmission slots)
//   R octets     owner stream index of each retransmission slot (0xff: free)
//   [N octets]   owner of each data slot when bit 4 is set; otherwise data
//                slot i belongs to stream index i (dense table)
//   octet        A: number of group-ACK bits that follow
//   ceil(A/8)    group ACK of the previous superframe's slots, in slot
//                order (retransmission slots, then data slots), LSB first:
//                bit set = that slot's batch was received.
#pragma once

#include <cstdint>

#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::mac {

constexpr uint8_t kBsnScheduleVersion = 1;
constexpr TimeUs kBsnTimeUnitUs = 32;       // one octet at 250 kb/s (6.5.1)
constexpr uint8_t kBsnNoOwner = 0xff;
constexpr uint8_t kBsnMaxStreams = 64;       // stream indices 0..63
constexpr uint8_t kBsnMaxRetxSlots = 16;
constexpr uint8_t kBsnMaxSlots = kBsnMaxStreams + kBsnMaxRetxSlots;
constexpr uint8_t kBsnScheduleFixedLength = 7;  // octets 0-5 and the ACK bit count

struct BsnSchedule {
  bool ownerTable = false;
  bool secured = false;
  uint8_t slotLengthUnits = 0;
  uint16_t slotAreaStartUnits = 0;
  uint8_t retxSlots = 0;
  uint8_t dataSlots = 0;
  uint8_t retxOwner[kBsnMaxRetxSlots] = {};
  uint8_t dataOwner[kBsnMaxStreams] = {};  // Filled for dense tables too (i).
  uint8_t ackBits = 0;
  uint8_t ack[(kBsnMaxSlots + 7) / 8] = {};

  uint8_t SlotCount() const { return static_cast<uint8_t>(retxSlots + dataSlots); }
  // Start of slot aSlot (retransmission slots first) after the beacon SHR.
  TimeUs SlotOffsetUs(uint8_t aSlot) const {
    return (static_cast<TimeUs>(slotAreaStartUnits) + static_cast<TimeUs>(aSlot) * slotLengthUnits) * kBsnTimeUnitUs;
  }
  TimeUs SlotLengthUs() const { return static_cast<TimeUs>(slotLengthUnits) * kBsnTimeUnitUs; }
  uint8_t OwnerOf(uint8_t aSlot) const {
    return aSlot < retxSlots ? retxOwner[aSlot] : aSlot < SlotCount() ? dataOwner[aSlot - retxSlots] : kBsnNoOwner;
  }
  // The data slot of a stream, or kBsnNoOwner.
  uint8_t DataSlotOf(uint8_t aStream) const;
  bool Acked(uint8_t aSlot) const { return aSlot < ackBits && (ack[aSlot / 8] >> (aSlot % 8) & 1u) != 0; }
  void SetAck(uint8_t aSlot) { ack[aSlot / 8] = static_cast<uint8_t>(ack[aSlot / 8] | 1u << (aSlot % 8)); }
  // Octets this schedule takes in the beacon payload.
  uint8_t EncodedLength() const;
};

// kParse: wrong version, counts over the capacities, an owner table that is
// not a set of distinct indices, or ACK bits beyond kBsnMaxSlots;
// kTruncated: the payload ends early. Trailing octets are allowed (future use).
[[nodiscard]] Error ParseBsnSchedule(ByteView aPayload, BsnSchedule& aSchedule);
// kInvalidArgs: counts over the capacities. kNoBufs: aOut too small (nothing
// useful written). aLength: octets written.
[[nodiscard]] Error WriteBsnSchedule(const BsnSchedule& aSchedule, MutableByteView aOut, uint8_t& aLength);

}  // namespace bsn::mac
