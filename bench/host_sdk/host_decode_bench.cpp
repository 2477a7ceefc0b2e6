// Host decoding throughput and memory: a synthetic coordinator stream of at
// least 1 million host-link records (8 nodes, 100 Hz, 5 quaternion samples
// per OrientationBatch, 2 % frame loss), decoded on one core from memory and
// from a .bsnrec file; memory per node stream; tshark reading the same
// records as a pcap, as a time ratio. Prints tables.
//   bench/host_sdk/bsn_host_decode_bench [--records N] [--repeat N] [--no-tshark] [--decode-only]
// In-memory rows are the best of --repeat runs (default 5).
// --decode-only runs just the from-memory decode, for
//   valgrind --tool=callgrind --toggle-collect='bsn::host::HostLinkDecoder::Feed*'
// (instructions per record = the collected total / records).
#include <malloc.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

#include <ctime>
#include <memory>
#include <vector>

#include "bsn/app/host_link_frame.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/export.hpp"
#include "bsn/host/replay.hpp"
#include "bsn/host/synthetic_stream.hpp"

using namespace bsn::host;

namespace {
double Seconds(std::chrono::steady_clock::time_point aStart) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - aStart).count();
}

// CPU time of this thread: the machine may be shared, and "one core" is
// what the target is about.
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

// The app_profile deframer alone (COBS, CRC) over the stream: the floor
// under the host decoder.
double DeframeOnlyCpuSeconds(const SyntheticStream& aStream, uint64_t& aRecords) {
  std::vector<uint8_t> buffer(bsn::app::kHostLinkMaxEncodedLength);
  bsn::app::HostLinkDeframer deframer(bsn::MutableByteView(buffer.data(), buffer.size()));
  const double start = ThreadCpuSeconds();
  for (const auto& chunk : aStream.chunks) {
    deframer.Feed(bsn::ByteView(chunk.bytes.data(), chunk.bytes.size()), [&](const bsn::app::HostLinkRecord&) { ++aRecords; });
  }
  return ThreadCpuSeconds() - start;
}

// Deframer plus the nanopb parse of NodeFrame and its OrientationBatch.
double ParseOnlyCpuSeconds(const SyntheticStream& aStream, uint64_t& aSamples) {
  std::vector<uint8_t> buffer(bsn::app::kHostLinkMaxEncodedLength);
  bsn::app::HostLinkDeframer deframer(bsn::MutableByteView(buffer.data(), buffer.size()));
  const double start = ThreadCpuSeconds();
  for (const auto& chunk : aStream.chunks) {
    deframer.Feed(bsn::ByteView(chunk.bytes.data(), chunk.bytes.size()), [&](const bsn::app::HostLinkRecord& aRecord) {
      bsn_NodeFrame frame = bsn_NodeFrame_init_zero;
      if (aRecord.type != static_cast<uint8_t>(bsn::app::RecordType::kNodeFrame) ||
          bsn::app::ParseMessage(aRecord.body, frame) != bsn::Error::kNone ||
          frame.cluster_id != static_cast<uint16_t>(bsn::app::ClusterId::kOrientationBatch)) {
        return;
      }
      bsn_OrientationBatch batch = bsn_OrientationBatch_init_zero;
      if (bsn::app::ParseMessage(bsn::ByteView(frame.payload.bytes, frame.payload.size), batch) == bsn::Error::kNone) {
        aSamples += batch.samples_count / 3;
      }
    });
  }
  return ThreadCpuSeconds() - start;
}

size_t HeapInUse() { return mallinfo2().uordblks; }

// User + system CPU of waited-for children (tshark).
double ChildrenCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
}
}  // namespace

int main(int argc, char** argv) {
  uint64_t wantRecords = 1000000;
  bool tshark = true;
  bool decodeOnly = false;
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--records") == 0 && i + 1 < argc) {
      wantRecords = std::strtoull(argv[++i], nullptr, 10);
    } else if (std::strcmp(argv[i], "--no-tshark") == 0) {
      tshark = false;
    } else if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (std::strcmp(argv[i], "--decode-only") == 0) {
      decodeOnly = true;
    } else {
      std::fprintf(stderr, "usage: %s [--records N] [--repeat N] [--no-tshark] [--decode-only]\n", argv[0]);
      return 2;
    }
  }
  SyntheticStreamSettings settings;
  settings.nodes = 8;
  settings.rateHz = 100;
  settings.samplesPerBatch = 5;
  settings.frameLossProbability = 0.02;
  settings.duplicateProbability = 0.01;
  settings.maxJitterUs = 5000;
  // 8 nodes x 20 batches/s = 160 orientation records/s (2 % lost, 1 %
  // duplicated) plus 8 status records/s: about 166 records/s; 1 % margin.
  settings.seconds = static_cast<double>(wantRecords) * 1.01 / 166.0 + 1.0;
  auto start = std::chrono::steady_clock::now();
  const SyntheticStream stream = GenerateSyntheticStream(settings);
  const double generateSeconds = Seconds(start);

  // 1. From memory: the decoder alone, one record per Feed as it arrived,
  // into a sink that reads every sample (as a consumer would). Best of
  // --repeat runs: the machine is shared, and the fastest run is the one
  // least disturbed by other processes.
  uint64_t events = 0;
  double checksum = 0.0;
  double memoryCpuSeconds = 1e300;
  double memorySeconds = 0.0;
  for (int run = 0; run < (decodeOnly ? 1 : repeats); ++run) {
    events = 0;
    start = std::chrono::steady_clock::now();
    const double cpuStart = ThreadCpuSeconds();
    {
      HostLinkDecoder decoder([&](const Event& aEvent) {
        ++events;
        const auto* sample = std::get_if<OrientationSample>(&aEvent);
        if (sample != nullptr && (sample->header.flags & kSampleLost) == 0) {
          checksum += sample->quaternion.w;
        }
      });
      for (const auto& chunk : stream.chunks) {
        decoder.Feed(chunk.hostTimeUs, bsn::ByteView(chunk.bytes.data(), chunk.bytes.size()));
      }
    }
    const double cpu = ThreadCpuSeconds() - cpuStart;
    if (cpu < memoryCpuSeconds) {
      memoryCpuSeconds = cpu;
      memorySeconds = Seconds(start);
    }
  }
  if (decodeOnly) {
    std::printf("decoded %llu records into %llu events in %.3f cpu s\n", static_cast<unsigned long long>(stream.records),
                static_cast<unsigned long long>(events), memoryCpuSeconds);
    return 0;
  }
  double deframeCpu = 1e300;
  double parseCpu = 1e300;
  for (int run = 0; run < repeats; ++run) {
    uint64_t deframed = 0;
    uint64_t parsedSamples = 0;
    deframeCpu = std::min(deframeCpu, DeframeOnlyCpuSeconds(stream, deframed));
    parseCpu = std::min(parseCpu, ParseOnlyCpuSeconds(stream, parsedSamples));
  }

  // 2. From a .bsnrec file through ReplayRecording (read + CRC + decode).
  const std::string dir = "/tmp/bsn_host_bench_" + std::to_string(::getpid());
  const std::string recording = dir + ".bsnrec";
  WriteRecording(stream, recording);
  const double replayCpuStart = ThreadCpuSeconds();
  const ReplaySummary replay = ReplayRecording(recording, nullptr);
  const double replayCpuSeconds = ThreadCpuSeconds() - replayCpuStart;

  // 3. Memory per node stream: heap growth of a decoder per node it learns.
  const size_t before = HeapInUse();
  auto decoder = std::make_unique<HostLinkDecoder>([](const Event&) {});
  const size_t empty = HeapInUse();
  for (size_t i = 0; i < 2000 && i < stream.chunks.size(); ++i) {
    decoder->Feed(stream.chunks[i].hostTimeUs,
                  bsn::ByteView(stream.chunks[i].bytes.data(), stream.chunks[i].bytes.size()));
  }
  const size_t withNodes = HeapInUse();
  const size_t nodes = decoder->Nodes().size();
  decoder.reset();

  const double mb = static_cast<double>(stream.bytes) / 1e6;
  std::printf("host decode bench: %llu records, %.1f MB, %llu samples, %u nodes (generated in %.2f s)\n\n",
              static_cast<unsigned long long>(stream.records), mb,
              static_cast<unsigned long long>(replay.counters.samples), settings.nodes, generateSeconds);
  std::printf("Rates are per CPU second of the decoding thread (one core); wall seconds beside them.\n\n");
  std::printf("| path                                  | cpu s   | wall s  | records/s   | MB/s   | samples/s   |\n");
  std::printf("|---------------------------------------|---------|---------|-------------|--------|-------------|\n");
  auto row = [&](const char* aName, double aCpu, double aWall) {
    std::printf("| %-37s | %7.3f | %7.3f | %11.0f | %6.1f | %11.0f |\n", aName, aCpu, aWall,
                static_cast<double>(stream.records) / aCpu, mb / aCpu,
                static_cast<double>(replay.counters.samples) / aCpu);
  };
  row("app_profile deframer only", deframeCpu, 0.0);
  row("deframer + nanopb NodeFrame/Batch", parseCpu, 0.0);
  row("HostLinkDecoder from memory (full)", memoryCpuSeconds, memorySeconds);
  row("ReplayRecording (.bsnrec, full)", replayCpuSeconds, replay.wallSeconds);
  std::printf("\nA record is one host-link frame (COBS + CRC-32; here a NodeFrame with an OrientationBatch of 5\n"
              "quaternion samples, or a NodeStatus); a sample is one decoded orientation sample or lost slot.\n");
  std::printf("Full decoder CPU time = %.2f x the deframer alone (machine-independent ratio).\n",
              memoryCpuSeconds / deframeCpu);
  std::printf("target: >= 2000000 records/s on one core (full decoder, best of %d) -> %s  (checksum %.1f)\n\n",
              repeats, static_cast<double>(stream.records) / memoryCpuSeconds >= 2e6 ? "met" : "NOT met", checksum);
  std::printf("| memory                         | bytes    |\n");
  std::printf("|--------------------------------|----------|\n");
  std::printf("| decoder, no node yet           | %8zu |\n", empty - before);
  std::printf("| per node stream (heap, %zu nodes) | %8zu |\n", nodes, nodes ? (withNodes - empty) / nodes : 0);

  if (tshark) {
    const std::string pcap = dir + ".pcap";
    ExportPcap(recording, pcap);
    start = std::chrono::steady_clock::now();
    const double childCpuBefore = ChildrenCpuSeconds();
    const int rc = std::system(("tshark -r " + pcap + " -T fields -e frame.len > /dev/null 2>&1").c_str());
    const double tsharkSeconds = Seconds(start);
    const double tsharkCpu = ChildrenCpuSeconds() - childCpuBefore;
    if (rc == 0) {
      std::printf("\n| reader                              | seconds | ratio to ReplayRecording |\n");
      std::printf("|-------------------------------------|---------|--------------------------|\n");
      std::printf("| ReplayRecording (decode everything) | %7.3f | %24.1f |\n", replay.wallSeconds, 1.0);
      // tshark's time is wall time of a child process, so compare wall to wall.
      std::printf("| tshark -r (frame.len only, pcap)    | %7.3f | %24.1f |\n", tsharkSeconds,
                  tsharkSeconds / replay.wallSeconds);
      std::printf("\nCPU: tshark %.3f s, ReplayRecording %.3f s -> tshark takes %.1f x the CPU of the full decode\n",
                  tsharkCpu, replayCpuSeconds, tsharkCpu / replayCpuSeconds);
    } else {
      std::printf("\ntshark not available (exit %d)\n", rc);
    }
    std::remove(pcap.c_str());
  }
  std::remove(recording.c_str());
  return 0;
}
