// Canonical-encoding fast path for NodeFrame and OrientationBatch (see
// fast_parse.hpp). Protobuf wire format: tag = field << 3 | wire type;
// wire type 0 varint, 1 fixed64, 2 length-delimited.
#include "fast_parse.hpp"

#include <cstring>

namespace bsn::host::detail {

namespace {

constexpr uint32_t kVarint = 0;
constexpr uint32_t kFixed64 = 1;
constexpr uint32_t kDelimited = 2;

// Reads the bytes; any surprise makes the caller fall back to nanopb.
class WireReader {
 public:
  explicit WireReader(ByteView aBytes) : mPos(aBytes.data), mEnd(aBytes.data + aBytes.size) {}

  bool AtEnd() const { return mPos == mEnd; }

  // A varint of at most aMaxOctets octets (5 for 32-bit, 10 for 64-bit
  // values); longer or truncated ones are not handled here.
  bool Varint(uint64_t& aValue, size_t aMaxOctets) {
    // Most values here take one or two octets.
    if (mPos < mEnd && *mPos < 0x80) {
      aValue = *mPos++;
      return true;
    }
    if (mEnd - mPos >= 2 && mPos[1] < 0x80 && aMaxOctets >= 2) {
      aValue = (mPos[0] & 0x7Fu) | (static_cast<uint32_t>(mPos[1]) << 7);
      mPos += 2;
      return true;
    }
    uint64_t value = 0;
    for (size_t i = 0; i < aMaxOctets && mPos < mEnd; ++i) {
      const uint8_t octet = *mPos++;
      if (i == 9 && octet > 1) {
        return false;  // Bits beyond 64.
      }
      value |= static_cast<uint64_t>(octet & 0x7F) << (7 * i);
      if ((octet & 0x80) == 0) {
        aValue = value;
        return true;
      }
    }
    return false;
  }

  // A 32-bit field's varint whose value is at most aMax.
  bool Uint(uint32_t& aValue, uint32_t aMax) {
    uint64_t value = 0;
    if (!Varint(value, 5) || value > aMax) {
      return false;
    }
    aValue = static_cast<uint32_t>(value);
    return true;
  }

  // A sint32 (zigzag) within [-aBound - 1, aBound].
  bool Sint(int32_t& aValue, int32_t aBound) {
    uint64_t raw = 0;
    if (!Varint(raw, 5) || raw > 0xFFFFFFFFu) {
      return false;
    }
    const auto zigzag = static_cast<uint32_t>(raw);
    const int32_t value = static_cast<int32_t>(zigzag >> 1) ^ -static_cast<int32_t>(zigzag & 1);
    if (value > aBound || value < -aBound - 1) {
      return false;
    }
    aValue = value;
    return true;
  }

  bool Fixed64(uint64_t& aValue) {
    if (mEnd - mPos < 8) {
      return false;
    }
    uint64_t value = 0;
    for (int i = 7; i >= 0; --i) {
      value = (value << 8) | mPos[i];
    }
    mPos += 8;
    aValue = value;
    return true;
  }

  bool Delimited(ByteView& aBytes) {
    uint64_t length = 0;
    if (!Varint(length, 5) || length > static_cast<uint64_t>(mEnd - mPos)) {
      return false;
    }
    aBytes = ByteView(mPos, static_cast<size_t>(length));
    mPos += length;
    return true;
  }

  // The next tag: field number below 16 (one octet) and its wire type.
  bool Tag(uint32_t& aField, uint32_t& aWireType) {
    if (mPos == mEnd || (*mPos & 0x80) != 0) {
      return false;
    }
    aField = *mPos >> 3;
    aWireType = *mPos & 7;
    ++mPos;
    return true;
  }

 private:
  const uint8_t* mPos;
  const uint8_t* mEnd;
};

// Calls aReadField(field, wireType, reader) for every field; false as soon as
// one is not for the fast path. Each field at most once: a repeated scalar
// is legal protobuf (the last one wins) but not canonical, so nanopb
// handles it.
template <typename FieldReader>
bool ForEachField(ByteView aBytes, FieldReader&& aReadField) {
  WireReader reader(aBytes);
  uint32_t seen = 0;
  while (!reader.AtEnd()) {
    uint32_t field = 0;
    uint32_t type = 0;
    if (!reader.Tag(field, type) || (seen & (1u << field)) != 0) {
      return false;
    }
    seen |= 1u << field;
    if (!aReadField(field, type, reader)) {
      return false;
    }
  }
  return true;
}

bool FastNodeFrame(ByteView aBytes, bsn_NodeFrame& aFrame) {
  return ForEachField(aBytes, [&aFrame](uint32_t aField, uint32_t aType, WireReader& aReader) {
    uint32_t narrow = 0;
    bool ok = false;
    switch (aField) {
      case bsn_NodeFrame_rx_time_us_tag:
        ok = aType == kVarint && aReader.Varint(aFrame.rx_time_us, 10);
        break;
      case bsn_NodeFrame_short_address_tag:
        ok = aType == kVarint && aReader.Uint(narrow, UINT16_MAX);
        aFrame.short_address = static_cast<uint16_t>(narrow);
        break;
      case bsn_NodeFrame_ieee_address_tag:
        ok = aType == kFixed64 && aReader.Fixed64(aFrame.ieee_address);
        break;
      case bsn_NodeFrame_rssi_dbm_tag: {
        int32_t rssi = 0;
        ok = aType == kVarint && aReader.Sint(rssi, INT8_MAX);
        aFrame.rssi_dbm = static_cast<int8_t>(rssi);
        break;
      }
      case bsn_NodeFrame_lqi_tag:
        ok = aType == kVarint && aReader.Uint(narrow, UINT8_MAX);
        aFrame.lqi = static_cast<uint8_t>(narrow);
        break;
      case bsn_NodeFrame_cluster_id_tag:
        ok = aType == kVarint && aReader.Uint(narrow, UINT16_MAX);
        aFrame.cluster_id = static_cast<uint16_t>(narrow);
        break;
      case bsn_NodeFrame_aps_counter_tag:
        ok = aType == kVarint && aReader.Uint(narrow, UINT8_MAX);
        aFrame.aps_counter = static_cast<uint8_t>(narrow);
        break;
      case bsn_NodeFrame_payload_tag: {
        ByteView payload;
        ok = aType == kDelimited && aReader.Delimited(payload) && payload.size <= sizeof(aFrame.payload.bytes);
        if (ok) {
          std::memcpy(aFrame.payload.bytes, payload.data, payload.size);
          aFrame.payload.size = static_cast<pb_size_t>(payload.size);
        }
        break;
      }
      default:
        break;
    }
    return ok;
  });
}

// The packed sint32 samples, each within int16 and so at most three octets
// (zigzag of +/-8191, the scale the nodes use, takes two). Longer varints go
// to nanopb; a full array is refused, never written past its end.
bool ReadPackedInt16(ByteView aPacked, bsn_OrientationBatch& aBatch) {
  constexpr size_t kCapacity = sizeof(aBatch.samples) / sizeof(aBatch.samples[0]);
  const uint8_t* pos = aPacked.data;
  const uint8_t* const end = aPacked.data + aPacked.size;
  size_t count = aBatch.samples_count;
  while (pos < end) {
    uint32_t zigzag = 0;
    if (pos[0] < 0x80) {
      zigzag = pos[0];
      pos += 1;
    } else if (end - pos >= 2 && pos[1] < 0x80) {
      zigzag = (pos[0] & 0x7Fu) | (static_cast<uint32_t>(pos[1]) << 7);
      pos += 2;
    } else if (end - pos >= 3 && pos[2] < 0x80) {
      zigzag = (pos[0] & 0x7Fu) | ((pos[1] & 0x7Fu) << 7) | (static_cast<uint32_t>(pos[2]) << 14);
      pos += 3;
    } else {
      return false;
    }
    const int32_t value = static_cast<int32_t>(zigzag >> 1) ^ -static_cast<int32_t>(zigzag & 1);
    if (count == kCapacity || value > INT16_MAX || value < INT16_MIN) {
      return false;
    }
    aBatch.samples[count++] = static_cast<int16_t>(value);
  }
  aBatch.samples_count = static_cast<pb_size_t>(count);
  return true;
}

bool FastOrientationBatch(ByteView aBytes, bsn_OrientationBatch& aBatch) {
  return ForEachField(aBytes, [&aBatch](uint32_t aField, uint32_t aType, WireReader& aReader) {
    bool ok = false;
    switch (aField) {
      case bsn_OrientationBatch_first_sample_index_tag:
        ok = aType == kVarint && aReader.Uint(aBatch.first_sample_index, UINT32_MAX);
        break;
      case bsn_OrientationBatch_sample_period_us_tag:
        ok = aType == kVarint && aReader.Uint(aBatch.sample_period_us, UINT32_MAX);
        break;
      case bsn_OrientationBatch_first_sample_time_us_tag:
        ok = aType == kVarint && aReader.Uint(aBatch.first_sample_time_us, UINT32_MAX);
        break;
      case bsn_OrientationBatch_representation_tag: {
        uint32_t value = 0;
        // Only the enumerators: other values (negative ones are 10-octet
        // varints) go to nanopb and then to the validation.
        ok = aType == kVarint && aReader.Uint(value, _bsn_Representation_MAX);
        aBatch.representation = static_cast<bsn_Representation>(value);
        break;
      }
      case bsn_OrientationBatch_samples_tag: {
        ByteView packed;
        ok = aType == kDelimited && aReader.Delimited(packed) && ReadPackedInt16(packed, aBatch);
        break;
      }
      case bsn_OrientationBatch_flags_tag: {
        uint32_t flags = 0;
        ok = aType == kVarint && aReader.Uint(flags, UINT8_MAX);
        aBatch.flags = static_cast<uint8_t>(flags);
        break;
      }
      case bsn_OrientationBatch_dropped_components_tag:
        ok = aType == kVarint && aReader.Uint(aBatch.dropped_components, UINT32_MAX);
        break;
      default:
        break;
    }
    return ok;
  });
}

}  // namespace

Error ParseNodeFrame(ByteView aBytes, bsn_NodeFrame& aFrame) {
  aFrame = bsn_NodeFrame_init_zero;
  if (FastNodeFrame(aBytes, aFrame)) {
    return app::ValidateMessage(aFrame);
  }
  return app::ParseMessage(aBytes, aFrame);
}

Error ParseOrientationBatch(ByteView aBytes, bsn_OrientationBatch& aBatch) {
  aBatch = bsn_OrientationBatch_init_zero;
  if (FastOrientationBatch(aBytes, aBatch)) {
    return app::ValidateMessage(aBatch);
  }
  return app::ParseMessage(aBytes, aBatch);
}

}  // namespace bsn::host::detail
