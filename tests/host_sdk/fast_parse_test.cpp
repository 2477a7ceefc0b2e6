// The decoder's fast NodeFrame/OrientationBatch parsers against nanopb:
// on valid messages and on thousands of mutated ones (flipped, inserted,
// dropped octets) both must agree on success and on every field.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "bsn/stack/random.hpp"
#include "fast_parse.hpp"

namespace bsn::host::detail {
namespace {

std::vector<uint8_t> Mutate(std::vector<uint8_t> aBytes, Rng& aRng) {
  const uint32_t kind = aRng.Uniform(4);
  if (aBytes.empty() || kind == 0) {
    aBytes.insert(aBytes.begin() + aRng.Uniform(static_cast<uint32_t>(aBytes.size() + 1)),
                  static_cast<uint8_t>(aRng.Uniform(256)));
  } else if (kind == 1) {
    aBytes.erase(aBytes.begin() + aRng.Uniform(static_cast<uint32_t>(aBytes.size())));
  } else if (kind == 2) {
    aBytes[aRng.Uniform(static_cast<uint32_t>(aBytes.size()))] ^= static_cast<uint8_t>(1u << aRng.Uniform(8));
  } else {
    aBytes[aRng.Uniform(static_cast<uint32_t>(aBytes.size()))] = static_cast<uint8_t>(aRng.Uniform(256));
  }
  return aBytes;
}

template <typename T>
std::vector<uint8_t> Encode(const T& aMessage) {
  std::vector<uint8_t> bytes(512);
  size_t length = 0;
  EXPECT_EQ(app::EncodeFields(app::MessageTraits<T>::Fields(), &aMessage, MutableByteView(bytes.data(), bytes.size()),
                              length),
            Error::kNone);
  bytes.resize(length);
  return bytes;
}

void ExpectSame(const bsn_NodeFrame& aA, const bsn_NodeFrame& aB) {
  EXPECT_EQ(aA.rx_time_us, aB.rx_time_us);
  EXPECT_EQ(aA.short_address, aB.short_address);
  EXPECT_EQ(aA.ieee_address, aB.ieee_address);
  EXPECT_EQ(aA.rssi_dbm, aB.rssi_dbm);
  EXPECT_EQ(aA.lqi, aB.lqi);
  EXPECT_EQ(aA.cluster_id, aB.cluster_id);
  EXPECT_EQ(aA.aps_counter, aB.aps_counter);
  ASSERT_EQ(aA.payload.size, aB.payload.size);
  EXPECT_EQ(std::memcmp(aA.payload.bytes, aB.payload.bytes, aA.payload.size), 0);
}

void ExpectSame(const bsn_OrientationBatch& aA, const bsn_OrientationBatch& aB) {
  EXPECT_EQ(aA.first_sample_index, aB.first_sample_index);
  EXPECT_EQ(aA.sample_period_us, aB.sample_period_us);
  EXPECT_EQ(aA.first_sample_time_us, aB.first_sample_time_us);
  EXPECT_EQ(app::EnumValue(aA.representation), app::EnumValue(aB.representation));
  EXPECT_EQ(aA.flags, aB.flags);
  EXPECT_EQ(aA.dropped_components, aB.dropped_components);
  ASSERT_EQ(aA.samples_count, aB.samples_count);
  for (pb_size_t i = 0; i < aA.samples_count; ++i) EXPECT_EQ(aA.samples[i], aB.samples[i]);
}

bsn_OrientationBatch RandomBatch(Rng& aRng) {
  bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
  batch.first_sample_index = aRng.NextUint32();
  batch.sample_period_us = 5000 + aRng.Uniform(95001);
  batch.first_sample_time_us = aRng.NextUint32();
  batch.representation = static_cast<bsn_Representation>(aRng.Uniform(3));
  batch.samples_count = static_cast<pb_size_t>(aRng.Uniform(11) * (batch.representation == 1 ? 9 : 3));
  if (batch.samples_count > 30) batch.samples_count = 27;
  for (pb_size_t i = 0; i < batch.samples_count; ++i) {
    batch.samples[i] = static_cast<int16_t>(static_cast<int32_t>(aRng.Uniform(16383)) - 8191);
  }
  batch.flags = static_cast<uint8_t>(aRng.Uniform(8));
  // Draw first (same random sequence), shift only when there are samples:
  // a shift by 32 is undefined.
  const uint32_t draw = batch.representation == 0 ? aRng.NextUint32() : 0;
  if (batch.representation == 0 && batch.samples_count > 0) {
    batch.dropped_components = draw >> (32 - batch.samples_count / 3 * 2);
  }
  return batch;
}

TEST(FastParse, OrientationBatchAgreesWithNanopb) {
  Rng rng(3);
  size_t accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const bsn_OrientationBatch original = RandomBatch(rng);
    std::vector<uint8_t> bytes = Encode(original);
    if (trial % 3 != 0) bytes = Mutate(bytes, rng);
    bsn_OrientationBatch fast{};
    bsn_OrientationBatch reference{};
    const Error fastError = ParseOrientationBatch(ByteView(bytes.data(), bytes.size()), fast);
    const Error referenceError = app::ParseMessage(ByteView(bytes.data(), bytes.size()), reference);
    ASSERT_EQ(fastError, referenceError) << "trial " << trial;
    if (fastError == Error::kNone) {
      ExpectSame(fast, reference);
      ++accepted;
    }
  }
  EXPECT_GT(accepted, 1000u);  // the unmutated third at least
}

TEST(FastParse, NodeFrameAgreesWithNanopb) {
  Rng rng(5);
  size_t accepted = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    bsn_NodeFrame frame = bsn_NodeFrame_init_zero;
    frame.rx_time_us = (static_cast<uint64_t>(rng.NextUint32()) << rng.Uniform(33)) | rng.NextUint32();
    frame.short_address = static_cast<uint16_t>(rng.NextUint32());
    frame.ieee_address = (static_cast<uint64_t>(rng.NextUint32()) << 32) | rng.NextUint32();
    frame.rssi_dbm = static_cast<int8_t>(rng.NextUint32());
    frame.lqi = static_cast<uint8_t>(rng.NextUint32());
    frame.cluster_id = static_cast<uint16_t>(rng.Uniform(8));
    frame.aps_counter = static_cast<uint8_t>(rng.NextUint32());
    frame.payload.size = static_cast<pb_size_t>(rng.Uniform(91));
    for (pb_size_t i = 0; i < frame.payload.size; ++i) frame.payload.bytes[i] = static_cast<uint8_t>(rng.NextUint32());
    std::vector<uint8_t> bytes = Encode(frame);
    if (trial % 3 != 0) bytes = Mutate(bytes, rng);
    bsn_NodeFrame fast{};
    bsn_NodeFrame reference{};
    const Error fastError = ParseNodeFrame(ByteView(bytes.data(), bytes.size()), fast);
    const Error referenceError = app::ParseMessage(ByteView(bytes.data(), bytes.size()), reference);
    ASSERT_EQ(fastError, referenceError) << "trial " << trial;
    if (fastError == Error::kNone) {
      ExpectSame(fast, reference);
      ++accepted;
    }
  }
  EXPECT_GT(accepted, 1000u);
}

}  // namespace
}  // namespace bsn::host::detail

namespace bsn::host::detail {
namespace {

// Packed sample encodings the nodes never send but a damaged or foreign
// stream can: three-octet and over-long varints, values beyond int16 and
// beyond the unit scale, one value more than the array holds. The fast
// path must agree with nanopb on each (accept, refuse, and every value).
TEST(FastParse, UnusualPackedSamplesAgreeWithNanopb) {
  const uint8_t tag = static_cast<uint8_t>(bsn_OrientationBatch_samples_tag << 3 | 2);
  const uint8_t representation = static_cast<uint8_t>(bsn_OrientationBatch_representation_tag << 3);
  const std::vector<std::vector<uint8_t>> payloads = {
      {0x02, 0x03, 0x04},                    // one octet each: 1, -2, 2
      {0xFE, 0x7F, 0x01, 0x00},              // 8191 (two octets), -1, 0
      {0x80, 0x80, 0x01, 0x00, 0x00},        // 16384 / 2 = 8192 in three octets: beyond the unit scale
      {0xFE, 0xFF, 0x03, 0x00, 0x00},        // 32767 in three octets
      {0x80, 0x80, 0x04, 0x00, 0x00},        // 32768: beyond int16
      {0x82, 0x80, 0x00, 0x00, 0x00},        // 1 as an over-long three-octet varint
      {0x82, 0x80, 0x80, 0x00, 0x00, 0x00},  // 1 in four octets (the nanopb path)
      {0x82},                                // truncated varint
  };
  for (size_t p = 0; p < payloads.size(); ++p) {
    std::vector<uint8_t> bytes = {representation, 0x00, tag, static_cast<uint8_t>(payloads[p].size())};
    bytes.insert(bytes.end(), payloads[p].begin(), payloads[p].end());
    bsn_OrientationBatch fast{};
    bsn_OrientationBatch reference{};
    const Error fastError = ParseOrientationBatch(ByteView(bytes.data(), bytes.size()), fast);
    const Error referenceError = app::ParseMessage(ByteView(bytes.data(), bytes.size()), reference);
    ASSERT_EQ(fastError, referenceError) << "payload " << p;
    if (fastError == Error::kNone) ExpectSame(fast, reference);
  }
  // One sample more than the array holds: refused by both, nothing written past it.
  std::vector<uint8_t> full = {representation, 0x00, tag, 0};
  const size_t capacity = sizeof(bsn_OrientationBatch{}.samples) / sizeof(int16_t);
  for (size_t i = 0; i <= capacity; ++i) full.push_back(0x02);
  full[3] = static_cast<uint8_t>(capacity + 1);
  bsn_OrientationBatch fast{};
  bsn_OrientationBatch reference{};
  EXPECT_NE(ParseOrientationBatch(ByteView(full.data(), full.size()), fast), Error::kNone);
  EXPECT_NE(app::ParseMessage(ByteView(full.data(), full.size()), reference), Error::kNone);
}

}  // namespace
}  // namespace bsn::host::detail
