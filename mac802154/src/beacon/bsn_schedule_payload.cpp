#include "bsn/mac/beacon/bsn_schedule_payload.hpp"

#include "bsn/stack/byte_reader.hpp"
#include "bsn/stack/byte_writer.hpp"

namespace bsn::mac {
namespace {

constexpr uint8_t kVersionMask = 0x0f;
constexpr uint8_t kOwnerTableBit = 1u << 4;
constexpr uint8_t kSecuredBit = 1u << 5;
constexpr uint8_t kReservedBits = 0xc0;

}  // namespace

uint8_t BsnSchedule::DataSlotOf(uint8_t aStream) const {
  for (uint8_t i = 0; i < dataSlots; ++i) {
    if (dataOwner[i] == aStream) return static_cast<uint8_t>(retxSlots + i);
  }
  return kBsnNoOwner;
}

uint8_t BsnSchedule::EncodedLength() const {
  return static_cast<uint8_t>(kBsnScheduleFixedLength + retxSlots + (ownerTable ? dataSlots : 0) + (ackBits + 7) / 8);
}

Error ParseBsnSchedule(ByteView aPayload, BsnSchedule& aSchedule) {
  ByteReader reader(aPayload);
  BsnSchedule s;
  uint8_t control = 0;
  BSN_RETURN_IF_ERROR(reader.ReadUint8(control));
  if ((control & kVersionMask) != kBsnScheduleVersion || (control & kReservedBits) != 0) return Error::kParse;
  s.ownerTable = (control & kOwnerTableBit) != 0;
  s.secured = (control & kSecuredBit) != 0;
  BSN_RETURN_IF_ERROR(reader.ReadUint8(s.slotLengthUnits));
  BSN_RETURN_IF_ERROR(reader.ReadUint16Le(s.slotAreaStartUnits));
  BSN_RETURN_IF_ERROR(reader.ReadUint8(s.retxSlots));
  BSN_RETURN_IF_ERROR(reader.ReadUint8(s.dataSlots));
  if (s.retxSlots > kBsnMaxRetxSlots || s.dataSlots > kBsnMaxStreams) return Error::kParse;
  if (s.SlotCount() > 0 && s.slotLengthUnits == 0) return Error::kParse;
  BSN_RETURN_IF_ERROR(reader.ReadBytes(s.retxOwner, s.retxSlots));
  for (uint8_t i = 0; i < s.retxSlots; ++i) {
    if (s.retxOwner[i] != kBsnNoOwner && s.retxOwner[i] >= kBsnMaxStreams) return Error::kParse;
  }
  if (s.ownerTable) {
    BSN_RETURN_IF_ERROR(reader.ReadBytes(s.dataOwner, s.dataSlots));
    uint8_t seen[kBsnMaxStreams / 8] = {};
    for (uint8_t i = 0; i < s.dataSlots; ++i) {
      const uint8_t owner = s.dataOwner[i];
      if (owner == kBsnNoOwner) continue;  // a free data slot (a stream left)
      if (owner >= kBsnMaxStreams || (seen[owner / 8] >> (owner % 8) & 1u) != 0) return Error::kParse;
      seen[owner / 8] = static_cast<uint8_t>(seen[owner / 8] | 1u << (owner % 8));
    }
  } else {
    for (uint8_t i = 0; i < s.dataSlots; ++i) s.dataOwner[i] = i;
  }
  BSN_RETURN_IF_ERROR(reader.ReadUint8(s.ackBits));
  if (s.ackBits > kBsnMaxSlots) return Error::kParse;
  BSN_RETURN_IF_ERROR(reader.ReadBytes(s.ack, (s.ackBits + 7u) / 8u));
  aSchedule = s;
  return Error::kNone;
}

Error WriteBsnSchedule(const BsnSchedule& aSchedule, MutableByteView aOut, uint8_t& aLength) {
  const BsnSchedule& s = aSchedule;
  if (s.retxSlots > kBsnMaxRetxSlots || s.dataSlots > kBsnMaxStreams || s.ackBits > kBsnMaxSlots) {
    return Error::kInvalidArgs;
  }
  ByteWriter writer(aOut);
  const uint8_t control = static_cast<uint8_t>(kBsnScheduleVersion | (s.ownerTable ? kOwnerTableBit : 0) |
                                               (s.secured ? kSecuredBit : 0));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(control));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(s.slotLengthUnits));
  BSN_RETURN_IF_ERROR(writer.WriteUint16Le(s.slotAreaStartUnits));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(s.retxSlots));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(s.dataSlots));
  BSN_RETURN_IF_ERROR(writer.WriteBytes(s.retxOwner, s.retxSlots));
  if (s.ownerTable) BSN_RETURN_IF_ERROR(writer.WriteBytes(s.dataOwner, s.dataSlots));
  BSN_RETURN_IF_ERROR(writer.WriteUint8(s.ackBits));
  // Bits past ackBits in the last octet are sent as zero.
  for (uint8_t i = 0; i < (s.ackBits + 7u) / 8u; ++i) {
    const uint8_t used = static_cast<uint8_t>(s.ackBits - i * 8u);
    const uint8_t mask = used >= 8 ? 0xff : static_cast<uint8_t>((1u << used) - 1u);
    BSN_RETURN_IF_ERROR(writer.WriteUint8(static_cast<uint8_t>(s.ack[i] & mask)));
  }
  aLength = static_cast<uint8_t>(writer.Length());
  return Error::kNone;
}

}  // namespace bsn::mac
