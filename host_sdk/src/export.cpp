// CSV, OpenSense .sto and pcap exports of a recording (export.hpp).
#include "bsn/host/export.hpp"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>

#include "bsn/app/host_link_frame.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/host/replay.hpp"

namespace bsn::host {

namespace {
struct FileCloser {
  void operator()(std::FILE* aFile) const { std::fclose(aFile); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

File CreateOutput(const std::string& aPath) {
  File file(std::fopen(aPath.c_str(), "wb"));
  if (!file) {
    throw std::runtime_error("cannot create '" + aPath + "': " + std::strerror(errno));
  }
  return file;
}

void FinishOutput(File& aFile, const std::string& aPath) {
  if (std::ferror(aFile.get()) || std::fclose(aFile.release()) != 0) {
    throw std::runtime_error("cannot write '" + aPath + "'");
  }
}

std::map<uint16_t, std::string> LabelsOf(const std::vector<NodeSummary>& aNodes) {
  std::map<uint16_t, std::string> labels;
  for (const auto& node : aNodes) {
    labels[node.shortAddress] = node.label;
  }
  return labels;
}

void WriteHeaderCells(std::FILE* aFile, const std::string& aLabel, const SampleHeader& aHeader, int64_t aT0) {
  std::fprintf(aFile, "%s,0x%04x,0x%016" PRIx64 ",%" PRIu64 ",%" PRId64 ",%" PRId64 ",%.6f,%d,%d,", aLabel.c_str(),
               aHeader.shortAddress, aHeader.ieeeAddress, aHeader.sampleIndex, aHeader.networkTimeUs,
               aHeader.hostTimeUs, static_cast<double>(aHeader.hostTimeUs - aT0) * 1e-6,
               (aHeader.flags & kSampleLost) ? 1 : 0, (aHeader.flags & kSampleOutOfOrder) ? 1 : 0);
}
}  // namespace

ExportSummary ExportCsv(const std::string& aRecording, const std::string& aOut, CsvKind aKind,
                        const DecoderSettings& aSettings) {
  // Pass 1 learns the labels (NodeInfo may come after the first samples).
  const ReplaySummary first = ReplayRecording(aRecording, nullptr, aSettings);
  const auto labels = LabelsOf(first.nodes);
  File file = CreateOutput(aOut);
  std::FILE* out = file.get();
  const char* common = "label,short_addr,ieee_addr,sample_index,network_time_us,host_time_us,time_s,lost,out_of_order,";
  if (aKind == CsvKind::kOrientation) {
    std::fprintf(out, "%sflags,qw,qx,qy,qz,roll_deg,pitch_deg,yaw_deg,r11,r12,r13,r21,r22,r23,r31,r32,r33\n", common);
  } else {
    std::fprintf(out, "%sflags,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps,mx_ut,my_ut,mz_ut\n", common);
  }
  ExportSummary summary;
  summary.nodes = first.nodes.size();
  bool haveT0 = false;
  int64_t t0 = 0;
  ReplayRecording(
      aRecording,
      [&](const Event& aEvent) {
        const SampleHeader* header = nullptr;
        if (const auto* o = std::get_if<OrientationSample>(&aEvent); o && aKind == CsvKind::kOrientation) {
          header = &o->header;
        } else if (const auto* r = std::get_if<RawSample>(&aEvent); r && aKind == CsvKind::kRaw) {
          header = &r->header;
        }
        if (header == nullptr) {
          return;
        }
        if (!haveT0) {
          haveT0 = true;
          t0 = header->hostTimeUs;
        }
        const auto label = labels.find(header->shortAddress);
        WriteHeaderCells(out, label == labels.end() ? std::string() : label->second, *header, t0);
        std::fprintf(out, "%u", header->flags);
        const bool lost = (header->flags & kSampleLost) != 0;
        if (const auto* o = std::get_if<OrientationSample>(&aEvent)) {
          if (lost) {
            std::fputs(",,,,,,,,,,,,,,,,", out);
          } else {
            const EulerAngles euler = o->ToEuler();
            std::fprintf(out, ",%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f", o->quaternion.w, o->quaternion.x,
                         o->quaternion.y, o->quaternion.z, euler.roll * kRadToDeg, euler.pitch * kRadToDeg,
                         euler.yaw * kRadToDeg);
            for (double v : o->ToDcm()) {
              std::fprintf(out, ",%.6f", v);
            }
          }
        } else if (const auto* r = std::get_if<RawSample>(&aEvent)) {
          if (lost) {
            std::fputs(",,,,,,,,,", out);
          } else {
            for (const auto* axis : {&r->accelMps2, &r->gyroRadps, &r->magUt}) {
              for (double v : *axis) {
                std::fprintf(out, ",%.6f", v);
              }
            }
          }
        }
        std::fputc('\n', out);
        ++summary.rows;
      },
      aSettings);
  FinishOutput(file, aOut);
  return summary;
}

ExportSummary ExportSto(const std::string& aRecording, const std::string& aOut, const DecoderSettings& aSettings) {
  struct Slot {
    int64_t hostTimeUs;
    Quaternion q;
    bool lost;
  };
  std::map<uint16_t, std::vector<Slot>> slots;
  const ReplaySummary summary = ReplayRecording(
      aRecording,
      [&](const Event& aEvent) {
        if (const auto* o = std::get_if<OrientationSample>(&aEvent)) {
          slots[o->header.shortAddress].push_back(
              Slot{o->header.hostTimeUs, o->quaternion, (o->header.flags & kSampleLost) != 0});
        }
      },
      aSettings);
  if (slots.empty()) {
    throw std::runtime_error("'" + aRecording + "' holds no orientation samples to export");
  }
  // The grid runs at the fastest node's rate from the earliest sample; each
  // node contributes its sample nearest to a grid time within half a period,
  // or NaN cells (a lost or missing sample stays visible).
  double rateHz = 0.0;
  for (const auto& node : summary.nodes) {
    rateHz = std::max(rateHz, node.orientation.samplePeriodUs > 0 ? 1e6 / node.orientation.samplePeriodUs : 0.0);
  }
  if (rateHz <= 0.0) {
    rateHz = 100.0;
  }
  int64_t start = INT64_MAX;
  int64_t end = INT64_MIN;
  for (auto& [address, list] : slots) {
    (void)address;
    std::stable_sort(list.begin(), list.end(), [](const Slot& aA, const Slot& aB) { return aA.hostTimeUs < aB.hostTimeUs; });
    start = std::min(start, list.front().hostTimeUs);
    end = std::max(end, list.back().hostTimeUs);
  }
  const double periodUs = 1e6 / rateHz;
  const auto rows = static_cast<uint64_t>(std::floor(static_cast<double>(end - start) / periodUs)) + 1;
  const auto labels = LabelsOf(summary.nodes);
  File file = CreateOutput(aOut);
  std::FILE* out = file.get();
  std::fprintf(out, "DataRate=%.6f\nDataType=Quaternion\nversion=3\nOpenSimVersion=4.1\nendheader\ntime", rateHz);
  for (const auto& entry : slots) {
    std::fprintf(out, "\t%s_imu", labels.at(entry.first).c_str());
  }
  std::fputc('\n', out);
  std::map<uint16_t, size_t> cursor;
  for (uint64_t row = 0; row < rows; ++row) {
    const double t = static_cast<double>(start) + static_cast<double>(row) * periodUs;
    std::fprintf(out, "%.6f", static_cast<double>(row) * periodUs * 1e-6);
    for (const auto& [address, list] : slots) {
      size_t& i = cursor[address];
      while (i + 1 < list.size() && static_cast<double>(list[i + 1].hostTimeUs) <= t) {
        ++i;
      }
      // Nearest of list[i] and list[i + 1].
      size_t best = i;
      if (i + 1 < list.size() && std::fabs(static_cast<double>(list[i + 1].hostTimeUs) - t) <
                                     std::fabs(static_cast<double>(list[i].hostTimeUs) - t)) {
        best = i + 1;
      }
      const Slot& slot = list[best];
      if (slot.lost || std::fabs(static_cast<double>(slot.hostTimeUs) - t) > periodUs / 2) {
        std::fputs("\tnan,nan,nan,nan", out);
      } else {
        std::fprintf(out, "\t%.6f,%.6f,%.6f,%.6f", slot.q.w, slot.q.x, slot.q.y, slot.q.z);
      }
    }
    std::fputc('\n', out);
  }
  FinishOutput(file, aOut);
  return ExportSummary{rows, slots.size()};
}

ExportSummary ExportPcap(const std::string& aRecording, const std::string& aOut) {
  RecordingReader reader(aRecording);
  File file = CreateOutput(aOut);
  std::FILE* out = file.get();
  // pcap global header (tcpdump.org pcap format): magic, version 2.4,
  // thiszone 0, sigfigs 0, snaplen, link type.
  const uint32_t header[6] = {0xA1B2C3D4u, 0x00040002u, 0, 0, 65535, kPcapLinkTypeUser0};
  std::fwrite(header, sizeof(header), 1, out);  // little-endian host: the magic tells readers the order
  std::vector<uint8_t> buffer(app::kHostLinkMaxEncodedLength);
  app::HostLinkDeframer deframer(MutableByteView(buffer.data(), buffer.size()));
  ExportSummary summary;
  RecordedChunk chunk;
  std::vector<uint8_t> packet;
  while (reader.Next(chunk) == RecordingReader::Status::kRecord) {
    deframer.Feed(ByteView(chunk.bytes.data(), chunk.bytes.size()), [&](const app::HostLinkRecord& aRecord) {
      packet.assign({aRecord.version, aRecord.type, aRecord.sequence});
      packet.insert(packet.end(), aRecord.body.begin(), aRecord.body.end());
      const uint32_t record[4] = {static_cast<uint32_t>(chunk.hostTimeUs / 1000000),
                                  static_cast<uint32_t>(chunk.hostTimeUs % 1000000),
                                  static_cast<uint32_t>(packet.size()), static_cast<uint32_t>(packet.size())};
      std::fwrite(record, sizeof(record), 1, out);
      std::fwrite(packet.data(), 1, packet.size(), out);
      ++summary.rows;
    });
  }
  FinishOutput(file, aOut);
  return summary;
}

}  // namespace bsn::host
