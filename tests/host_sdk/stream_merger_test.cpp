// Multi-coordinator merge: three synthetic coordinator streams with
// different crystal errors (+/-50 ppm), delivery jitter and losses, merged
// into one host time base: order, per-coordinator attribution, nothing
// lost, alignment against the generator's truth; the live MergedStream
// over three recordings gives the same.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <unistd.h>

#include "bsn/host/decoder.hpp"
#include "bsn/host/merged_stream.hpp"
#include "bsn/host/stream_merger.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "multichannel_bench.hpp"

namespace bsn::host {
namespace {

SampleHeader Header(uint16_t aNode, int64_t aHostUs) {
  SampleHeader header;
  header.shortAddress = aNode;
  header.hostTimeUs = aHostUs;
  return header;
}

Event Sample(uint16_t aNode, int64_t aHostUs) {
  OrientationSample sample;
  sample.header = Header(aNode, aHostUs);
  return Event(sample);
}

TEST(StreamMerger, OrdersByHostTimeAndHoldsBackForTheSlowestSource) {
  std::vector<MergedEvent> out;
  StreamMergerSettings settings;
  settings.holdBackUs = 100;
  StreamMerger merger(2, [&](const MergedEvent& aEvent) { out.push_back(aEvent); }, settings);
  merger.Push(0, Sample(1, 1000));
  merger.Push(0, Sample(1, 900));   // in-source disorder within the hold-back
  merger.Push(0, Sample(1, 5000));
  EXPECT_TRUE(out.empty());         // source 1 not heard from: it could still send anything
  merger.Push(1, Sample(7, 950));
  EXPECT_TRUE(out.empty());         // watermark 950 - 100
  merger.Push(1, Sample(7, 2000));  // watermark min(5000, 2000) - 100 = 1900
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(EventHostTimeUs(out[0].event), 900);
  EXPECT_EQ(out[0].source, 0u);
  EXPECT_EQ(EventHostTimeUs(out[1].event), 950);
  EXPECT_EQ(out[1].source, 1u);
  EXPECT_EQ(EventHostTimeUs(out[2].event), 1000);
  merger.Push(1, Sample(7, 100));   // older than what was released: delivered now, counted late
  EXPECT_EQ(out.size(), 4u);
  EXPECT_EQ(merger.Counters().late, 1u);
  merger.EndSource(1);              // only source 0 left: watermark 5000 - 100
  EXPECT_EQ(out.size(), 5u);
  merger.EndSource(0);              // none left: everything goes
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(EventHostTimeUs(out[5].event), 5000);
  EXPECT_EQ(merger.Counters().pushed, merger.Counters().emitted);
  EXPECT_EQ(merger.Held(), 0u);
}

TEST(StreamMerger, ThreeCoordinatorsIntoOneTimeBase) {
  bench::MultichannelOptions options;
  options.nodes = 6;
  options.seconds = 40;
  const bench::MultichannelResult result = bench::RunMultichannel(options);
  ASSERT_EQ(result.coordinators.size(), 3u);
  EXPECT_EQ(result.orderViolations, 0u);
  EXPECT_EQ(result.late, 0u);
  for (const auto& c : result.coordinators) {
    EXPECT_EQ(c.samples, c.expectedSamples);  // every sample, attributed to its own coordinator
    EXPECT_GT(c.lostSlots, 0u);               // the 1 % frame loss shows as explicit gap slots
    EXPECT_NEAR(c.estimatedDriftPpm, c.driftPpm, 2.0);
  }
  // 20 ms of delivery jitter; the lower-envelope fit keeps samples of all
  // three coordinators within 1 ms of the truth and of each other.
  EXPECT_LT(result.errorMaxUs, 1000.0);
  EXPECT_LT(result.crossMaxUs, 1000.0);
  EXPECT_GT(result.errorP50Us, 0.0);
}

TEST(MergedStream, ThreeRecordingsMergeWithPerSourceAttribution) {
  std::vector<std::string> uris;
  std::vector<SyntheticStream> streams;
  const std::string base = "/tmp/bsn_merge_test_" + std::to_string(::getpid());
  for (int c = 0; c < 3; ++c) {
    SyntheticStreamSettings settings;
    settings.nodes = 2 + c;  // different node counts tell the sources apart
    settings.seconds = 8;
    settings.clockDriftPpm = -50 + 50 * c;
    settings.maxJitterUs = 5000;
    settings.frameLossProbability = 0.02;
    settings.seed = 40 + c;
    settings.hostStartUs += c * 700000;
    streams.push_back(GenerateSyntheticStream(settings));
    const std::string path = base + "_" + std::to_string(c) + ".bsnrec";
    WriteRecording(streams.back(), path);
    uris.push_back("file:" + path + "?pace=fast");
  }
  auto merged = MergedStream::Open(uris);
  ASSERT_EQ(merged->SourceCount(), 3u);
  merged->Start();
  std::map<std::pair<size_t, uint16_t>, uint64_t> samples;
  int64_t last = INT64_MIN;
  uint64_t backwards = 0;
  MergedEvent event;
  while (merged->Next(event, std::chrono::seconds(10))) {
    const int64_t time = EventHostTimeUs(event.event);
    backwards += time < last ? 1 : 0;
    last = std::max(last, time);
    if (const auto* s = std::get_if<OrientationSample>(&event.event)) {
      if ((s->header.flags & kSampleLost) == 0) ++samples[{event.source, s->header.shortAddress}];
    }
  }
  EXPECT_TRUE(merged->Ended());
  EXPECT_EQ(backwards, 0u);
  for (size_t c = 0; c < 3; ++c) {
    for (const SyntheticNodeTruth& truth : streams[c].truth) {
      EXPECT_EQ((samples[{c, truth.shortAddress}]), truth.samplesSent) << "source " << c;
    }
    EXPECT_EQ(samples.count({c, static_cast<uint16_t>(streams[c].truth.size() + 1)}), 0u);
    EXPECT_EQ(merged->Source(c).Nodes().size(), streams[c].truth.size());
  }
  merged->Close();
  for (int c = 0; c < 3; ++c) std::remove((base + "_" + std::to_string(c) + ".bsnrec").c_str());
  EXPECT_THROW(MergedStream::Open({}), std::invalid_argument);
  EXPECT_ANY_THROW(MergedStream::Open({"file:/nonexistent/x.bsnrec", "nope://x"}));
}

}  // namespace
}  // namespace bsn::host
