// Multi-channel merge bench (see multichannel_bench.hpp). Synthetic
// coordinator streams (host_sdk's SyntheticStream: quaternion batches of a
// known motion, frame loss, uniform delivery jitter), one per coordinator
// with crystal errors spread over +/-50 ppm and different start times,
// interleaved by arrival time as one host would read three serial ports.
#include "multichannel_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "bsn/host/decoder.hpp"
#include "bsn/host/stream_merger.hpp"
#include "bsn/host/synthetic_stream.hpp"

namespace bsn::bench {

namespace {

double Percentile(std::vector<double>& aValues, double aFraction) {
  if (aValues.empty()) return 0.0;
  const size_t k = std::min(aValues.size() - 1, static_cast<size_t>(aFraction * static_cast<double>(aValues.size())));
  std::nth_element(aValues.begin(), aValues.begin() + static_cast<long>(k), aValues.end());
  return aValues[k];
}

}  // namespace

MultichannelResult RunMultichannel(const MultichannelOptions& aOptions) {
  const unsigned count = aOptions.coordinators;
  std::vector<host::SyntheticStreamSettings> settings(count);
  std::vector<host::SyntheticStream> streams;
  MultichannelResult result;
  for (unsigned c = 0; c < count; ++c) {
    host::SyntheticStreamSettings& s = settings[c];
    s.nodes = aOptions.nodes;
    s.rateHz = aOptions.rateHz;
    s.seconds = aOptions.seconds;
    s.samplesPerBatch = 5;
    s.frameLossProbability = aOptions.frameLoss;
    s.maxJitterUs = aOptions.maxJitterUs;
    // -50 ... +50 ppm across the coordinators; each network started at its own time.
    s.clockDriftPpm = count == 1 ? 50.0 : -50.0 + 100.0 * c / (count - 1);
    s.hostStartUs = 1765000000000000 + static_cast<int64_t>(c) * 1234567;
    s.seed = aOptions.seed * 1000 + c;
    streams.push_back(host::GenerateSyntheticStream(s));
    MultichannelCoordinator coordinator;
    coordinator.driftPpm = s.clockDriftPpm;
    for (const auto& truth : streams.back().truth) coordinator.expectedSamples += truth.samplesSent;
    result.coordinators.push_back(coordinator);
  }

  const uint64_t slots = static_cast<uint64_t>(aOptions.seconds * aOptions.rateHz) + 1;
  // errors[(c * nodes + node) * slots + index], NaN where no sample.
  std::vector<double> errors(static_cast<size_t>(count) * aOptions.nodes * slots, std::nan(""));
  std::vector<double> sampleErrors;
  bool haveLast = false;
  int64_t lastTime = 0;
  host::StreamMerger merger(count, [&](const host::MergedEvent& aMerged) {
    ++result.mergedEvents;
    const int64_t time = host::EventHostTimeUs(aMerged.event);
    if (haveLast && time < lastTime) ++result.orderViolations;
    haveLast = true;
    lastTime = std::max(lastTime, time);
    const auto* sample = std::get_if<host::OrientationSample>(&aMerged.event);
    if (sample == nullptr) return;
    MultichannelCoordinator& coordinator = result.coordinators[aMerged.source];
    if ((sample->header.flags & host::kSampleLost) != 0) {
      ++coordinator.lostSlots;
      return;
    }
    ++coordinator.samples;
    const host::SyntheticStreamSettings& s = settings[aMerged.source];
    const double truth = static_cast<double>(s.hostStartUs) +
                         (1.0 + s.clockDriftPpm * 1e-6) * static_cast<double>(sample->header.networkTimeUs);
    const double error = static_cast<double>(sample->header.hostTimeUs) - truth;
    const unsigned node = sample->header.shortAddress - 1u;
    if (sample->header.networkTimeUs < aOptions.warmupSeconds * 1e6 || node >= aOptions.nodes ||
        sample->header.sampleIndex >= slots) {
      return;
    }
    sampleErrors.push_back(std::fabs(error));
    errors[(static_cast<size_t>(aMerged.source) * aOptions.nodes + node) * slots + sample->header.sampleIndex] = error;
  });

  std::vector<std::unique_ptr<host::HostLinkDecoder>> decoders;
  for (unsigned c = 0; c < count; ++c) {
    decoders.push_back(std::make_unique<host::HostLinkDecoder>(
        [&merger, c](const host::Event& aEvent) { merger.Push(c, aEvent); }));
  }
  // Arrival order across the coordinators: by host receive time.
  std::vector<size_t> next(count, 0);
  for (;;) {
    int best = -1;
    for (unsigned c = 0; c < count; ++c) {
      if (next[c] < streams[c].chunks.size() &&
          (best < 0 || streams[c].chunks[next[c]].hostTimeUs < streams[best].chunks[next[best]].hostTimeUs)) {
        best = static_cast<int>(c);
      }
    }
    if (best < 0) break;
    const host::RecordedChunk& chunk = streams[best].chunks[next[best]++];
    decoders[best]->Feed(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
  }
  for (unsigned c = 0; c < count; ++c) {
    merger.EndSource(c);
    result.coordinators[c].estimatedDriftPpm = decoders[c]->Clock().DriftPpm();
  }
  merger.Flush();
  result.late = merger.Counters().late;

  result.errorP50Us = Percentile(sampleErrors, 0.50);
  result.errorP99Us = Percentile(sampleErrors, 0.99);
  result.errorMaxUs = sampleErrors.empty() ? 0.0 : *std::max_element(sampleErrors.begin(), sampleErrors.end());
  std::vector<double> cross;
  for (unsigned node = 0; node < aOptions.nodes; ++node) {
    for (uint64_t k = 0; k < slots; ++k) {
      double lo = 0, hi = 0;
      unsigned have = 0;
      for (unsigned c = 0; c < count; ++c) {
        const double e = errors[(static_cast<size_t>(c) * aOptions.nodes + node) * slots + k];
        if (std::isnan(e)) continue;
        lo = have == 0 ? e : std::min(lo, e);
        hi = have == 0 ? e : std::max(hi, e);
        ++have;
      }
      if (have == count && count > 1) cross.push_back(hi - lo);
    }
  }
  result.crossP50Us = Percentile(cross, 0.50);
  result.crossP99Us = Percentile(cross, 0.99);
  result.crossMaxUs = cross.empty() ? 0.0 : *std::max_element(cross.begin(), cross.end());
  return result;
}

int PrintMultichannelBench(const MultichannelOptions& aOptions, bool aJson, std::ostream& aOut) {
  const MultichannelResult r = RunMultichannel(aOptions);
  uint64_t samples = 0, expected = 0;
  for (const auto& c : r.coordinators) {
    samples += c.samples;
    expected += c.expectedSamples;
  }
  char line[512];
  if (aJson) {
    std::snprintf(line, sizeof(line),
                  "{\"coordinators\": %u, \"nodes_per_coordinator\": %u, \"rate_hz\": %u, \"seconds\": %.0f, "
                  "\"max_jitter_us\": %.0f, \"samples\": %llu, \"samples_expected\": %llu, \"late\": %llu, "
                  "\"order_violations\": %llu, \"p50_us\": %.1f, \"p99_us\": %.1f, \"max_us\": %.1f, "
                  "\"cross_p50_us\": %.1f, \"cross_p99_us\": %.1f, \"cross_max_us\": %.1f}\n",
                  aOptions.coordinators, aOptions.nodes, aOptions.rateHz, aOptions.seconds, aOptions.maxJitterUs,
                  static_cast<unsigned long long>(samples), static_cast<unsigned long long>(expected),
                  static_cast<unsigned long long>(r.late), static_cast<unsigned long long>(r.orderViolations),
                  r.errorP50Us, r.errorP99Us, r.errorMaxUs, r.crossP50Us, r.crossP99Us, r.crossMaxUs);
    aOut << line;
    return samples == expected && r.orderViolations == 0 ? 0 : 1;
  }
  std::snprintf(line, sizeof(line),
                "Multi-channel merge: %u coordinators x %u nodes at %u Hz, %.0f s, delivery jitter up to %.0f ms, "
                "%.0f %% frame loss\n(synthetic coordinator streams; errors after the first %.0f s)\n\n",
                aOptions.coordinators, aOptions.nodes, aOptions.rateHz, aOptions.seconds, aOptions.maxJitterUs / 1000,
                aOptions.frameLoss * 100, aOptions.warmupSeconds);
  aOut << line;
  aOut << "| coordinator | crystal ppm | estimated ppm | samples merged | expected | lost slots |\n"
          "|---|---|---|---|---|---|\n";
  for (size_t c = 0; c < r.coordinators.size(); ++c) {
    const auto& k = r.coordinators[c];
    std::snprintf(line, sizeof(line), "| %zu | %+.1f | %+.2f | %llu | %llu | %llu |\n", c, k.driftPpm,
                  k.estimatedDriftPpm, static_cast<unsigned long long>(k.samples),
                  static_cast<unsigned long long>(k.expectedSamples), static_cast<unsigned long long>(k.lostSlots));
    aOut << line;
  }
  aOut << "\n| metric | p50 (us) | p99 (us) | max (us) |\n|---|---|---|---|\n";
  std::snprintf(line, sizeof(line), "| sample time vs truth, all coordinators | %.1f | %.1f | %.1f |\n", r.errorP50Us,
                r.errorP99Us, r.errorMaxUs);
  aOut << line;
  std::snprintf(line, sizeof(line), "| alignment across coordinators (same slot) | %.1f | %.1f | %.1f |\n",
                r.crossP50Us, r.crossP99Us, r.crossMaxUs);
  aOut << line;
  std::snprintf(line, sizeof(line), "\nmerged events %llu, out of host-time order %llu, late %llu\n",
                static_cast<unsigned long long>(r.mergedEvents), static_cast<unsigned long long>(r.orderViolations),
                static_cast<unsigned long long>(r.late));
  aOut << line;
  return samples == expected && r.orderViolations == 0 ? 0 : 1;
}

}  // namespace bsn::bench
