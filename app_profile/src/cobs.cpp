// COBS encoder and in-place decoder (see cobs.hpp).
#include "cobs.hpp"

#include <cstring>

namespace bsn {
namespace app {

namespace {
constexpr uint8_t kMaxCode = 0xFF;  // 254 data octets, no implied zero.
}  // namespace

bool CobsEncoder::StartBlock() {
  if (mLength >= mCapacity) {
    mFailed = true;
    return false;
  }
  mCodeIndex = mLength++;
  mCode = 1;
  return true;
}

Error CobsEncoder::Push(uint8_t aValue) {
  if (mFailed) {
    return Error::kNoBufs;
  }
  // A full block is closed only when more data follows it, so a block of
  // exactly 254 octets gets no extra code octet.
  if (mCode == 0 || mCode == kMaxCode) {
    if (mCode == kMaxCode) {
      mOut[mCodeIndex] = mCode;
    }
    if (!StartBlock()) {
      return Error::kNoBufs;
    }
  }
  if (aValue == 0) {
    mOut[mCodeIndex] = mCode;
    return StartBlock() ? Error::kNone : Error::kNoBufs;
  }
  if (mLength >= mCapacity) {
    mFailed = true;
    return Error::kNoBufs;
  }
  mOut[mLength++] = aValue;
  ++mCode;
  return Error::kNone;
}

Error CobsEncoder::Push(ByteView aBytes) {
  for (uint8_t value : aBytes) {
    BSN_RETURN_IF_ERROR(Push(value));
  }
  return Error::kNone;
}

Error CobsEncoder::Finish(size_t& aLength) {
  aLength = 0;
  if (!mFailed && mCode == 0 && !StartBlock()) {
    return Error::kNoBufs;  // Empty input still needs its code octet.
  }
  if (mFailed) {
    return Error::kNoBufs;
  }
  mOut[mCodeIndex] = mCode;
  aLength = mLength;
  return Error::kNone;
}

Error WriteCobs(ByteView aInput, MutableByteView aOut, size_t& aLength) {
  CobsEncoder encoder(aOut.data, aOut.size);
  IgnoreError(encoder.Push(aInput));  // A failure sticks and Finish reports it.
  return encoder.Finish(aLength);
}

Error ParseCobsInPlace(uint8_t* aBuffer, size_t aLength, size_t& aDecodedLength) {
  aDecodedLength = 0;
  size_t in = 0;
  size_t out = 0;
  while (in < aLength) {
    const uint8_t code = aBuffer[in];
    if (code == 0) {
      return Error::kParse;
    }
    ++in;
    const size_t dataLength = static_cast<size_t>(code) - 1;
    if (dataLength > aLength - in || std::memchr(aBuffer + in, 0, dataLength) != nullptr) {
      return Error::kParse;
    }
    // Blocks move down by one octet per code octet already consumed.
    std::memmove(aBuffer + out, aBuffer + in, dataLength);
    in += dataLength;
    out += dataLength;
    if (code != kMaxCode && in < aLength) {
      aBuffer[out++] = 0;
    }
  }
  aDecodedLength = out;
  return Error::kNone;
}

}  // namespace app
}  // namespace bsn
