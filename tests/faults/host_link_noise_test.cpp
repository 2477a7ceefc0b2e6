// Fault: a noisy host link (UART/USB: bit error rate 1e-4, single dropped
// bytes, and 200-byte gaps where a buffer overflowed). The decoder must
// resynchronise after every error, deliver no sample that was not sent (no
// sample attributed to the wrong node or time), and mark as lost exactly
// the samples it did not get.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>
#include <variant>
#include <vector>

#include "bsn/host/decoder.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "bsn/stack/random.hpp"

namespace bsn::faults {
namespace {

struct Decoded {
  std::map<std::pair<uint16_t, uint64_t>, std::tuple<int64_t, double, double, double, double>> samples;
  std::map<uint16_t, std::set<uint64_t>> lost;
  uint64_t samplesLastSecond = 0;
  host::DecoderCounters counters;
  std::vector<host::NodeSummary> nodes;
};

Decoded Decode(const std::vector<host::RecordedChunk>& aChunks, int64_t aLastSecondFromUs) {
  Decoded out;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    const auto* s = std::get_if<host::OrientationSample>(&aEvent);
    if (s == nullptr) return;
    if (s->header.flags & host::kSampleLost) {
      out.lost[s->header.shortAddress].insert(s->header.sampleIndex);
      return;
    }
    const auto key = std::make_pair(s->header.shortAddress, s->header.sampleIndex);
    EXPECT_EQ(out.samples.count(key), 0u) << "sample delivered twice";
    out.samples[key] = {s->header.networkTimeUs, s->quaternion.w, s->quaternion.x, s->quaternion.y, s->quaternion.z};
    if (s->header.networkTimeUs >= aLastSecondFromUs) ++out.samplesLastSecond;
  });
  for (const host::RecordedChunk& chunk : aChunks) {
    decoder.Feed(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
  }
  out.counters = decoder.Counters();
  out.nodes = decoder.Nodes();
  return out;
}

// The link's damage: each bit flipped with aBer, each byte dropped with
// aDropProbability, and every aGapEvery bytes a run of aGapBytes lost.
std::vector<host::RecordedChunk> Damage(const std::vector<host::RecordedChunk>& aChunks, double aBer,
                                        double aDropProbability, size_t aGapEvery, size_t aGapBytes,
                                        uint64_t& aFlipped, uint64_t& aDropped) {
  Rng rng(7, 3);
  std::vector<host::RecordedChunk> out;
  size_t position = 0;
  for (const host::RecordedChunk& chunk : aChunks) {
    host::RecordedChunk damaged;
    damaged.hostTimeUs = chunk.hostTimeUs;
    for (uint8_t byte : chunk.bytes) {
      const size_t at = position++;
      if (aGapEvery != 0 && at % aGapEvery < aGapBytes) {
        ++aDropped;
        continue;
      }
      if (rng.Bernoulli(aDropProbability)) {
        ++aDropped;
        continue;
      }
      for (int bit = 0; bit < 8; ++bit) {
        if (rng.Bernoulli(aBer)) {
          byte ^= static_cast<uint8_t>(1u << bit);
          ++aFlipped;
        }
      }
      damaged.bytes.push_back(byte);
    }
    out.push_back(std::move(damaged));
  }
  return out;
}

TEST(HostLinkNoiseTest, ResynchronisesAndNeverMisattributesASample) {
  host::SyntheticStreamSettings settings;
  settings.nodes = 4;
  settings.seconds = 20.0;
  settings.rateHz = 100;
  const host::SyntheticStream stream = host::GenerateSyntheticStream(settings);
  const int64_t lastSecondUs = static_cast<int64_t>((settings.seconds - 1.0) * 1e6);
  const Decoded clean = Decode(stream.chunks, lastSecondUs);
  ASSERT_EQ(clean.counters.damagedFrames, 0u);
  ASSERT_EQ(clean.counters.samples, 4u * 20u * 100u);

  uint64_t flipped = 0, dropped = 0;
  const auto noisy = Damage(stream.chunks, 1e-4, 1e-4, 50000, 200, flipped, dropped);
  const Decoded result = Decode(noisy, lastSecondUs);
  std::printf("host-link noise: %llu bits flipped, %llu bytes dropped, %llu damaged frames, "
              "%llu/%llu samples delivered, %llu lost slots\n",
              static_cast<unsigned long long>(flipped), static_cast<unsigned long long>(dropped),
              static_cast<unsigned long long>(result.counters.damagedFrames),
              static_cast<unsigned long long>(result.counters.samples),
              static_cast<unsigned long long>(clean.counters.samples),
              static_cast<unsigned long long>(result.counters.lostSlots));
  ASSERT_GT(flipped, 50u);
  ASSERT_GT(result.counters.damagedFrames, 10u) << "the noise must have hit frames";

  // Every delivered sample is one the nodes sent: same node, index, network
  // time and orientation as in the clean decode.
  for (const auto& [key, value] : result.samples) {
    const auto it = clean.samples.find(key);
    ASSERT_NE(it, clean.samples.end()) << "node " << key.first << " index " << key.second << " was never sent";
    EXPECT_EQ(it->second, value) << "node " << key.first << " index " << key.second << " altered";
  }
  // Resynchronised: most frames survive and the last second still streams.
  EXPECT_GE(result.counters.samples, clean.counters.samples * 85 / 100);
  EXPECT_GE(result.samplesLastSecond, clean.samplesLastSecond * 80 / 100);

  // Exactly the missing samples are marked lost: per node, between its
  // first and last delivered sample, lost slots = sent - delivered.
  for (const host::NodeSummary& node : result.nodes) {
    const uint16_t address = node.shortAddress;
    uint64_t first = UINT64_MAX, last = 0;
    for (const auto& [key, value] : result.samples) {
      if (key.first != address) continue;
      first = std::min(first, key.second);
      last = std::max(last, key.second);
    }
    ASSERT_NE(first, UINT64_MAX);
    std::set<uint64_t> missing;
    for (uint64_t i = first; i <= last; ++i) {
      if (!result.samples.count({address, i})) missing.insert(i);
    }
    const auto lostIt = result.lost.find(address);
    const std::set<uint64_t> lost = lostIt == result.lost.end() ? std::set<uint64_t>{} : lostIt->second;
    EXPECT_EQ(lost, missing) << "node " << address;
    EXPECT_EQ(node.orientation.loss.samplesLost, missing.size()) << "node " << address;
  }
  EXPECT_EQ(result.counters.bytes, stream.bytes - dropped);
}

}  // namespace
}  // namespace bsn::faults
