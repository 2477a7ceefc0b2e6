// Example: open a stream by URI and print every node's orientation once a
// second, with its loss so far. Build target bsn_host_example_print_stream.
//   print_stream serial:///dev/ttyUSB0?baud=115200
//   print_stream file:run.bsnrec              (at the recorded pace)
//   print_stream tcp://127.0.0.1:5555
#include <chrono>
#include <cstdio>
#include <exception>
#include <map>

#include "bsn/host/stream.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s URI   (serial:///dev/ttyUSB0?baud=115200, tcp://HOST:PORT, file:REC.bsnrec)\n",
                 argv[0]);
    return 2;
  }
  try {
    // Opening is synchronous: a bad URI, a missing device or a refused
    // connection throws here with the reason.
    auto stream = bsn::host::Stream::Open(argv[1]);
    stream->Start();  // no callback: pull mode, events queue for Next()
    std::map<uint16_t, int64_t> lastPrinted;
    bsn::host::Event event;
    while (!stream->Ended() || stream->Next(event, std::chrono::milliseconds(0))) {
      if (!stream->Next(event, std::chrono::milliseconds(500))) {
        continue;
      }
      const auto* sample = std::get_if<bsn::host::OrientationSample>(&event);
      if (sample == nullptr || (sample->header.flags & bsn::host::kSampleLost)) {
        continue;  // lost slots carry NaN; other events (status, info...) are skipped here
      }
      int64_t& last = lastPrinted[sample->header.shortAddress];
      if (sample->header.hostTimeUs - last < 1000000) {
        continue;
      }
      last = sample->header.hostTimeUs;
      for (const auto& node : stream->Nodes()) {
        if (node.shortAddress == sample->header.shortAddress) {
          const bsn::host::EulerAngles euler = sample->ToEuler();  // computed on request from the quaternion
          std::printf("%-10s #%-8llu roll %7.2f pitch %7.2f yaw %7.2f deg   loss %.2f %%\n", node.label.c_str(),
                      static_cast<unsigned long long>(sample->header.sampleIndex),
                      euler.roll * bsn::host::kRadToDeg, euler.pitch * bsn::host::kRadToDeg,
                      euler.yaw * bsn::host::kRadToDeg, node.Primary().loss.LossPercent());
        }
      }
    }
    if (!stream->Error().empty()) {
      std::fprintf(stderr, "stream ended: %s\n", stream->Error().c_str());
      return 1;
    }
    stream->Close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
