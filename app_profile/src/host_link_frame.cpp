// Host-link frame writer and deframer (see bsn/app/host_link_frame.hpp).
#include "bsn/app/host_link_frame.hpp"

#include <cstring>

#include "cobs.hpp"
#include "crc32.hpp"

namespace bsn {
namespace app {

namespace {

constexpr size_t kMinDecodedLength = kHostLinkHeaderLength + kHostLinkCrcLength;

uint32_t CalculateFrameCrc(const uint8_t* aHeader, ByteView aBody) {
  const uint32_t crc = Crc32IsoHdlc(aHeader, kHostLinkHeaderLength);
  return Crc32IsoHdlc(aBody.data, aBody.size, crc);
}

}  // namespace

Error WriteHostLinkFrame(uint8_t aType, uint8_t aSequence, ByteView aBody, MutableByteView aOut, size_t& aLength) {
  aLength = 0;
  if (aBody.size > kMaxRecordLength) {
    return Error::kInvalidArgs;
  }
  // Layout: delimiter, COBS(header | body | CRC), delimiter; the pieces
  // are stuffed one after the other, the body is never copied.
  if (aOut.size < 2) {
    return Error::kNoBufs;
  }
  const uint8_t header[kHostLinkHeaderLength] = {kHostLinkVersion, aType, aSequence};
  const uint32_t crc = CalculateFrameCrc(header, aBody);
  const uint8_t trailer[kHostLinkCrcLength] = {static_cast<uint8_t>(crc), static_cast<uint8_t>(crc >> 8),
                                               static_cast<uint8_t>(crc >> 16), static_cast<uint8_t>(crc >> 24)};

  aOut.data[0] = kHostLinkDelimiter;
  CobsEncoder encoder(aOut.data + 1, aOut.size - 2);  // Room kept for the closing delimiter.
  IgnoreError(encoder.Push(ByteView(header, sizeof(header))));  // A failure sticks; Finish reports it.
  IgnoreError(encoder.Push(aBody));
  IgnoreError(encoder.Push(ByteView(trailer, sizeof(trailer))));
  size_t encodedLength = 0;
  BSN_RETURN_IF_ERROR(encoder.Finish(encodedLength));
  aOut.data[1 + encodedLength] = kHostLinkDelimiter;
  aLength = encodedLength + 2;
  return Error::kNone;
}

Error HostLinkFramer::WriteFrame(RecordType aType, ByteView aBody, MutableByteView aOut, size_t& aLength) {
  BSN_RETURN_IF_ERROR(WriteHostLinkFrame(static_cast<uint8_t>(aType), mSequence, aBody, aOut, aLength));
  ++mSequence;
  return Error::kNone;
}

// Works a run of octets at a time: memchr finds the next delimiter and the
// octets before it are copied in one piece (the host decoder's hot loop).
bool HostLinkDeframer::Poll(ByteView& aInput, HostLinkRecord& aRecord) {
  size_t used = 0;
  bool found = false;
  while (used < aInput.size && !found) {
    const uint8_t* const start = aInput.data + used;
    const size_t left = aInput.size - used;
    const auto* delimiter = static_cast<const uint8_t*>(std::memchr(start, kHostLinkDelimiter, left));
    const size_t run = delimiter != nullptr ? static_cast<size_t>(delimiter - start) : left;
    if (!mDiscarding) {
      if (run > mBuffer.size - mLength) {
        ++mCounters.oversize;
        mDiscarding = true;
        mLength = 0;
      } else {
        std::memcpy(mBuffer.data + mLength, start, run);
        mLength += run;
      }
    }
    used += run;
    if (delimiter == nullptr) {
      break;
    }
    ++used;
    if (mDiscarding) {
      mDiscarding = false;  // The oversize chunk was counted when it overflowed.
    } else if (mLength > 0) {
      found = FinishChunk(aRecord);
    }
    mLength = 0;
  }
  mCounters.bytesReceived += static_cast<uint32_t>(used);
  aInput = aInput.Subview(used, aInput.size - used);
  return found;
}

bool HostLinkDeframer::FinishChunk(HostLinkRecord& aRecord) {
  size_t decodedLength = 0;
  if (ParseCobsInPlace(mBuffer.data, mLength, decodedLength) != Error::kNone) {
    ++mCounters.cobsErrors;
    return false;
  }
  if (decodedLength < kMinDecodedLength) {
    ++mCounters.tooShort;
    return false;
  }
  const uint8_t* const frame = mBuffer.data;
  const ByteView body(frame + kHostLinkHeaderLength, decodedLength - kMinDecodedLength);
  const uint32_t expected = CalculateFrameCrc(frame, body);
  const uint8_t* const trailer = frame + decodedLength - kHostLinkCrcLength;
  const uint32_t received = static_cast<uint32_t>(trailer[0]) | (static_cast<uint32_t>(trailer[1]) << 8) |
                            (static_cast<uint32_t>(trailer[2]) << 16) | (static_cast<uint32_t>(trailer[3]) << 24);
  if (expected != received) {
    ++mCounters.crcErrors;
    return false;
  }
  if (frame[0] != kHostLinkVersion) {
    ++mCounters.badVersion;
    return false;
  }
  aRecord.version = frame[0];
  aRecord.type = frame[1];
  aRecord.sequence = frame[2];
  aRecord.body = body;
  ++mCounters.recordsDelivered;
  return true;
}

}  // namespace app
}  // namespace bsn
