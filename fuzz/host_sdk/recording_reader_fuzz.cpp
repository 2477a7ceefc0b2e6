// libFuzzer target for the .bsnrec reader and the replay on top of it:
// arbitrary file contents (written to a memory file, the reader only takes a
// path). Invariants: the only exception is RecordingError; records returned
// are non-empty and lie inside the file; a clean end or a torn tail accounts
// for every byte (header + records + torn bytes = file size); the replay
// (ReplayRecording) agrees with the reader on records and bytes.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "bsn/host/recording.hpp"
#include "bsn/host/replay.hpp"

namespace {

// One memory file for the whole run, rewritten for every input.
int MemoryFile() {
  static const int fd = memfd_create("bsnrec_fuzz", 0);
  if (fd < 0) std::abort();
  return fd;
}

void WriteAll(int aFd, const uint8_t* aData, size_t aSize) {
  if (ftruncate(aFd, 0) != 0 || lseek(aFd, 0, SEEK_SET) != 0) std::abort();
  size_t done = 0;
  while (done < aSize) {
    const ssize_t n = write(aFd, aData + done, aSize - done);
    if (n <= 0) std::abort();
    done += static_cast<size_t>(n);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* aData, size_t aSize) {
  using namespace bsn::host;
  const int fd = MemoryFile();
  WriteAll(fd, aData, aSize);
  const std::string path = "/proc/self/fd/" + std::to_string(fd);

  uint64_t records = 0;
  uint64_t payload = 0;
  bool readerThrew = false;
  try {
    RecordingReader reader(path);
    RecordedChunk chunk;
    for (;;) {
      const RecordingReader::Status status = reader.Next(chunk);
      if (status == RecordingReader::Status::kRecord) {
        if (chunk.bytes.empty() || chunk.bytes.size() > kMaxRecordPayload) std::abort();
        ++records;
        payload += chunk.bytes.size();
        if (reader.Offset() > aSize) std::abort();
        continue;
      }
      const uint64_t torn = status == RecordingReader::Status::kTornTail ? reader.TornBytes() : 0;
      if (status == RecordingReader::Status::kTornTail && torn == 0) std::abort();
      if (kRecordingHeaderSize + records * kRecordOverhead + payload + torn != aSize) std::abort();
      break;
    }
  } catch (const RecordingError&) {
    readerThrew = true;
  }

  // The same file through the decoder; it must agree with the reader.
  try {
    const ReplaySummary summary = ReplayRecording(path, nullptr);
    if (readerThrew || summary.chunks != records || summary.bytes != payload ||
        summary.counters.bytes != payload) {
      std::abort();
    }
  } catch (const RecordingError&) {
    if (!readerThrew) std::abort();
  }
  return 0;
}
