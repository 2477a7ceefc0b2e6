// Fault: the host process is killed (SIGKILL, no destructor, no flush) while
// it records. The file must replay to its last whole record: every record
// before the tear is intact and equal to what was written, the torn tail is
// reported and ignored, and the decoder delivers the samples of exactly the
// records that survived.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <variant>

#include "bsn/host/decoder.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/host/replay.hpp"
#include "bsn/host/synthetic_stream.hpp"

namespace bsn::faults {
namespace {

constexpr int64_t kLapUs = 2000000;  // the synthetic stream is 2 s; the recorder loops it

host::SyntheticStream Stream() {
  host::SyntheticStreamSettings settings;
  settings.nodes = 3;
  settings.seconds = kLapUs * 1e-6;
  return host::GenerateSyntheticStream(settings);
}

// Chunk aIndex of what the recorder writes: the stream again and again, each
// lap 2 s later.
host::RecordedChunk WrittenChunk(const host::SyntheticStream& aStream, uint64_t aIndex) {
  host::RecordedChunk chunk = aStream.chunks[aIndex % aStream.chunks.size()];
  chunk.hostTimeUs += static_cast<int64_t>(aIndex / aStream.chunks.size()) * kLapUs;
  return chunk;
}

std::string TempPath(const char* aName) {
  return ::testing::TempDir() + "/" + aName + "_" + std::to_string(::getpid()) + ".bsnrec";
}

off_t FileSize(const std::string& aPath) {
  struct stat st {};
  return ::stat(aPath.c_str(), &st) == 0 ? st.st_size : 0;
}

// What the reader finds, checked record by record against what was written.
struct ReadBack {
  uint64_t records = 0;
  uint64_t tornBytes = 0;
  bool torn = false;
};

ReadBack ReadAndCompare(const std::string& aPath, const host::SyntheticStream& aStream) {
  ReadBack out;
  host::RecordingReader reader(aPath);
  host::RecordedChunk chunk;
  for (;;) {
    const auto status = reader.Next(chunk);
    if (status != host::RecordingReader::Status::kRecord) {
      out.torn = status == host::RecordingReader::Status::kTornTail;
      out.tornBytes = reader.TornBytes();
      break;
    }
    const host::RecordedChunk expected = WrittenChunk(aStream, out.records);
    EXPECT_EQ(chunk.hostTimeUs, expected.hostTimeUs) << "record " << out.records;
    EXPECT_EQ(chunk.bytes, expected.bytes) << "record " << out.records;
    ++out.records;
  }
  return out;
}

uint64_t SamplesOfFirst(const host::SyntheticStream& aStream, uint64_t aRecords) {
  uint64_t samples = 0;
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    if (const auto* s = std::get_if<host::OrientationSample>(&aEvent)) samples += !(s->header.flags & host::kSampleLost);
  });
  for (uint64_t i = 0; i < aRecords; ++i) {
    const host::RecordedChunk chunk = WrittenChunk(aStream, i);
    decoder.Feed(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
  }
  return samples;
}

TEST(RecordingKillTest, SigkilledRecorderLeavesAFileThatReplaysToItsLastWholeRecord) {
  const host::SyntheticStream stream = Stream();
  const std::string path = TempPath("killed");
  std::remove(path.c_str());

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The recorder: writes as `bsn record` does, as fast as it can, and
    // never stops by itself before 64 MB.
    host::RecordingWriter writer(path);
    for (uint64_t i = 0; writer.Bytes() < (64u << 20); ++i) {
      const host::RecordedChunk chunk = WrittenChunk(stream, i);
      writer.Write(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
    }
    ::_exit(3);
  }
  // Kill it once it has written a few hundred kilobytes (mid-write: the
  // writer's buffer is not flushed at a record boundary).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (FileSize(path) < 300000 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the recorder was not killed mid-recording";

  const off_t size = FileSize(path);
  ASSERT_GE(size, 300000);
  const ReadBack read = ReadAndCompare(path, stream);
  std::printf("killed recorder: %lld bytes on disk, %llu whole records, torn tail %llu bytes\n",
              static_cast<long long>(size), static_cast<unsigned long long>(read.records),
              static_cast<unsigned long long>(read.tornBytes));
  EXPECT_GT(read.records, 1000u);

  // The replay decodes exactly the surviving records.
  const host::ReplaySummary summary = host::ReplayRecording(path, nullptr);
  EXPECT_EQ(summary.chunks, read.records);
  EXPECT_EQ(summary.tornBytes, read.tornBytes);
  EXPECT_EQ(summary.counters.samples, SamplesOfFirst(stream, read.records));
  EXPECT_EQ(summary.counters.damagedFrames, 0u);
  std::remove(path.c_str());
}

// Every possible tear of the last record (the kill can land on any byte of
// it): the reader returns the whole records before it and reports the rest.
TEST(RecordingKillTest, EveryTearOfTheLastRecordReplaysTheRecordsBeforeIt) {
  const host::SyntheticStream stream = Stream();
  const std::string path = TempPath("whole");
  {
    host::RecordingWriter writer(path);
    for (uint64_t i = 0; i < 20; ++i) {
      const host::RecordedChunk chunk = WrittenChunk(stream, i);
      writer.Write(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
    }
    writer.Close();
  }
  std::ifstream in(path, std::ios::binary);
  const std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t lastRecord = host::kRecordOverhead + WrittenChunk(stream, 19).bytes.size();
  const std::string torn = TempPath("torn");
  for (size_t cut = 1; cut < lastRecord; ++cut) {
    std::ofstream(torn, std::ios::binary | std::ios::trunc).write(whole.data(), static_cast<std::streamsize>(whole.size() - cut));
    const ReadBack read = ReadAndCompare(torn, stream);
    ASSERT_EQ(read.records, 19u) << "cut " << cut;
    ASSERT_TRUE(read.torn) << "cut " << cut;
    ASSERT_EQ(read.tornBytes, lastRecord - cut) << "cut " << cut;
  }
  std::remove(path.c_str());
  std::remove(torn.c_str());
}

}  // namespace
}  // namespace bsn::faults
