// Python module `bsn` over the host SDK: load a recording into numpy arrays
// per node with the statistics as a dict, iterate the events of a live
// stream, and write synthetic recordings for tests and examples.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <map>

#include "bsn/host/recording.hpp"
#include "bsn/host/replay.hpp"
#include "bsn/host/stats_json.hpp"
#include "bsn/host/stream.hpp"
#include "bsn/host/synthetic_stream.hpp"
#include "bsn/host/transport.hpp"
#include "bsn/sim/serve/sim_transport.hpp"

namespace py = pybind11;
using namespace bsn::host;

namespace {

// Columns of one node's orientation stream while loading.
struct OrientationColumns {
  std::vector<double> time;  // host time, seconds since the Unix epoch
  std::vector<int64_t> networkTimeUs;
  std::vector<uint64_t> sampleIndex;
  std::vector<double> quaternion;  // w x y z
  std::vector<double> euler;       // roll pitch yaw, degrees
  std::vector<double> dcm;         // 9 per sample
  std::vector<uint32_t> flags;
};

struct RawColumns {
  std::vector<double> time;
  std::vector<uint64_t> sampleIndex;
  std::vector<double> accel, gyro, mag;
  std::vector<uint32_t> flags;
};

template <typename T>
py::array_t<T> ToArray(const std::vector<T>& aValues, size_t aColumns = 1) {
  if (aColumns == 1) {
    py::array_t<T> array(static_cast<py::ssize_t>(aValues.size()));
    std::copy(aValues.begin(), aValues.end(), array.mutable_data());
    return array;
  }
  py::array_t<T> array({static_cast<py::ssize_t>(aValues.size() / aColumns), static_cast<py::ssize_t>(aColumns)});
  std::copy(aValues.begin(), aValues.end(), array.mutable_data());
  return array;
}

py::object StatsDict(const ReplaySummary& aSummary) {
  return py::module_::import("json").attr("loads")(ReplaySummaryToJson(aSummary));
}

py::dict Load(const std::string& aPath, size_t aReferenceSamples) {
  std::map<uint16_t, OrientationColumns> orientation;
  std::map<uint16_t, RawColumns> raw;
  DecoderSettings settings;
  settings.referenceSamples = aReferenceSamples;
  ReplaySummary summary;
  {
    py::gil_scoped_release release;
    summary = ReplayRecording(
        aPath,
        [&](const Event& aEvent) {
          if (const auto* o = std::get_if<OrientationSample>(&aEvent)) {
            OrientationColumns& c = orientation[o->header.shortAddress];
            c.time.push_back(static_cast<double>(o->header.hostTimeUs) * 1e-6);
            c.networkTimeUs.push_back(o->header.networkTimeUs);
            c.sampleIndex.push_back(o->header.sampleIndex);
            c.quaternion.insert(c.quaternion.end(), {o->quaternion.w, o->quaternion.x, o->quaternion.y, o->quaternion.z});
            // The decoder delivers the quaternion; the array columns of the
            // angles and the matrix are derived from it here.
            const EulerAngles e = o->ToEuler();
            const Dcm dcm = o->ToDcm();
            c.euler.insert(c.euler.end(), {e.roll * kRadToDeg, e.pitch * kRadToDeg, e.yaw * kRadToDeg});
            c.dcm.insert(c.dcm.end(), dcm.begin(), dcm.end());
            c.flags.push_back(o->header.flags);
          } else if (const auto* r = std::get_if<RawSample>(&aEvent)) {
            RawColumns& c = raw[r->header.shortAddress];
            c.time.push_back(static_cast<double>(r->header.hostTimeUs) * 1e-6);
            c.sampleIndex.push_back(r->header.sampleIndex);
            c.accel.insert(c.accel.end(), r->accelMps2.begin(), r->accelMps2.end());
            c.gyro.insert(c.gyro.end(), r->gyroRadps.begin(), r->gyroRadps.end());
            c.mag.insert(c.mag.end(), r->magUt.begin(), r->magUt.end());
            c.flags.push_back(r->header.flags);
          }
        },
        settings);
  }
  py::dict nodes;
  for (const auto& node : summary.nodes) {
    py::dict entry;
    entry["short_addr"] = node.shortAddress;
    entry["ieee_addr"] = FormatIeeeAddress(node.ieeeAddress);
    const auto o = orientation.find(node.shortAddress);
    if (o != orientation.end()) {
      const OrientationColumns& c = o->second;
      entry["time"] = ToArray(c.time);
      entry["network_time_us"] = ToArray(c.networkTimeUs);
      entry["sample_index"] = ToArray(c.sampleIndex);
      entry["quaternion"] = ToArray(c.quaternion, 4);
      entry["euler_deg"] = ToArray(c.euler, 3);
      entry["dcm"] = ToArray(c.dcm, 9).attr("reshape")(-1, 3, 3);
      entry["flags"] = ToArray(c.flags);
      std::vector<uint8_t> lost;
      for (uint32_t f : c.flags) lost.push_back((f & kSampleLost) ? 1 : 0);
      entry["lost"] = ToArray(lost).attr("astype")("bool");
    }
    const auto r = raw.find(node.shortAddress);
    if (r != raw.end()) {
      py::dict rawEntry;
      rawEntry["time"] = ToArray(r->second.time);
      rawEntry["sample_index"] = ToArray(r->second.sampleIndex);
      rawEntry["accel_mps2"] = ToArray(r->second.accel, 3);
      rawEntry["gyro_radps"] = ToArray(r->second.gyro, 3);
      rawEntry["mag_ut"] = ToArray(r->second.mag, 3);
      rawEntry["flags"] = ToArray(r->second.flags);
      entry["raw"] = rawEntry;
    }
    nodes[py::str(node.label)] = entry;
  }
  py::dict result;
  result["nodes"] = nodes;
  result["stats"] = StatsDict(summary);
  return result;
}

py::dict EventToDict(const Event& aEvent) {
  py::dict d;
  d["type"] = EventName(aEvent);
  auto header = [&d](const SampleHeader& aHeader) {
    d["short_addr"] = aHeader.shortAddress;
    d["ieee_addr"] = FormatIeeeAddress(aHeader.ieeeAddress);
    d["sample_index"] = aHeader.sampleIndex;
    d["network_time_us"] = aHeader.networkTimeUs;
    d["host_time_us"] = aHeader.hostTimeUs;
    d["flags"] = aHeader.flags;
    d["lost"] = (aHeader.flags & kSampleLost) != 0;
  };
  if (const auto* o = std::get_if<OrientationSample>(&aEvent)) {
    header(o->header);
    d["quaternion"] = py::make_tuple(o->quaternion.w, o->quaternion.x, o->quaternion.y, o->quaternion.z);
    const EulerAngles e = o->ToEuler();
    d["euler_deg"] = py::make_tuple(e.roll * kRadToDeg, e.pitch * kRadToDeg, e.yaw * kRadToDeg);
  } else if (const auto* r = std::get_if<RawSample>(&aEvent)) {
    header(r->header);
    d["accel_mps2"] = r->accelMps2;
    d["gyro_radps"] = r->gyroRadps;
    d["mag_ut"] = r->magUt;
  } else if (const auto* s = std::get_if<NodeStatusUpdate>(&aEvent)) {
    d["short_addr"] = s->header.shortAddress;
    d["battery_mv"] = s->batteryMv;
    d["mac_retries"] = s->macRetries;
    d["stream_rate_hz"] = s->streamRateHz;
    d["streaming"] = s->streaming;
  } else if (const auto* i = std::get_if<NodeInfoUpdate>(&aEvent)) {
    d["short_addr"] = i->header.shortAddress;
    d["label"] = i->label;
    d["firmware_version"] = i->firmwareVersion;
  } else if (const auto* c = std::get_if<CalibrationUpdate>(&aEvent)) {
    d["short_addr"] = c->header.shortAddress;
    d["phase"] = CalibrationPhaseName(c->phase);
    d["bins_filled"] = c->binsFilled;
  } else if (const auto* a = std::get_if<CommandAckUpdate>(&aEvent)) {
    d["sequence"] = a->sequence;
    d["status"] = a->status;
  }
  return d;
}

// Iterates the events of a stream; the GIL is released while waiting.
class PyStream {
 public:
  PyStream(const std::string& aUri, size_t aReferenceSamples) {
    StreamOptions options;
    options.decoder.referenceSamples = aReferenceSamples;
    mStream = Stream::Open(aUri, options);
    mStream->Start();
  }
  py::object Next(double aTimeout) {
    Event event;
    bool got;
    {
      py::gil_scoped_release release;
      got = mStream->Next(event, std::chrono::milliseconds(static_cast<int64_t>(aTimeout * 1000)));
    }
    if (!got) {
      if (mStream->Ended()) {
        throw py::stop_iteration();
      }
      return py::none();
    }
    return EventToDict(event);
  }
  py::object Stats() const {
    ReplaySummary summary;
    summary.nodes = mStream->Nodes();
    summary.counters = mStream->Counters();
    return StatsDict(summary);
  }
  void Close() {
    py::gil_scoped_release release;
    mStream->Close();
  }

 private:
  std::unique_ptr<Stream> mStream;
};

}  // namespace

PYBIND11_MODULE(bsn, m) {
  m.doc() = "BSN host SDK: decode body-sensor-network streams and recordings";
  bsn::sim::RegisterSimTransport();  // sim:SCENARIO URIs, as in the bsn CLI
  py::register_exception<UriError>(m, "UriError", PyExc_ValueError);
  py::register_exception<TransportError>(m, "TransportError", PyExc_OSError);
  py::register_exception<RecordingError>(m, "RecordingError", PyExc_OSError);

  m.def("load", &Load, py::arg("path"), py::arg("reference_samples") = 0,
        "Load a .bsnrec recording: {'nodes': {label: {'time', 'quaternion', 'euler_deg', 'dcm', 'flags', 'lost', "
        "'sample_index', 'network_time_us', 'raw'?}}, 'stats': <the bsn replay --json object>}");
  m.def(
      "stats",
      [](const std::string& aPath) {
        ReplaySummary summary;
        {
          py::gil_scoped_release release;
          summary = ReplayRecording(aPath, nullptr);
        }
        return StatsDict(summary);
      },
      py::arg("path"), "The statistics of a recording, as `bsn replay --json` prints them");
  py::class_<PyStream>(m, "Stream")
      .def(py::init<const std::string&, size_t>(), py::arg("uri"), py::arg("reference_samples") = 0)
      .def("next", &PyStream::Next, py::arg("timeout") = 1.0,
           "The next event as a dict, None on timeout; raises StopIteration at the end")
      .def("__iter__", [](PyStream& aSelf) -> PyStream& { return aSelf; })
      .def("__next__",
           [](PyStream& aSelf) {
             for (;;) {
               py::object event = aSelf.Next(1.0);
               if (!event.is_none()) return event;
             }
           })
      .def("stats", &PyStream::Stats)
      .def("close", &PyStream::Close)
      .def("__enter__", [](PyStream& aSelf) -> PyStream& { return aSelf; })
      .def("__exit__", [](PyStream& aSelf, py::args) { aSelf.Close(); });
  m.def("open", [](const std::string& aUri, size_t aReference) { return new PyStream(aUri, aReference); },
        py::arg("uri"), py::arg("reference_samples") = 0, py::return_value_policy::take_ownership,
        "Open a stream URI (serial:, tcp:, file:) and iterate its events");
  m.def(
      "write_synthetic",
      [](const std::string& aPath, unsigned aNodes, double aSeconds, unsigned aRateHz, double aLoss,
         double aDuplicates, double aReorder, uint64_t aSeed, bool aRaw) {
        SyntheticStreamSettings s;
        s.nodes = aNodes;
        s.seconds = aSeconds;
        s.rateHz = aRateHz;
        s.frameLossProbability = aLoss;
        s.duplicateProbability = aDuplicates;
        s.reorderProbability = aReorder;
        s.seed = aSeed;
        s.raw = aRaw;
        const SyntheticStream stream = GenerateSyntheticStream(s);
        WriteRecording(stream, aPath);
        py::list truth;
        for (const auto& t : stream.truth) {
          py::dict d;
          d["label"] = t.label;
          d["short_addr"] = t.shortAddress;
          d["samples_received"] = t.samplesSent;
          d["samples_lost"] = t.samplesLost;
          d["duplicates"] = t.duplicates;
          truth.append(d);
        }
        return truth;
      },
      py::arg("path"), py::arg("nodes") = 3, py::arg("seconds") = 10.0, py::arg("rate_hz") = 100,
      py::arg("loss") = 0.0, py::arg("duplicates") = 0.0, py::arg("reorder") = 0.0, py::arg("seed") = 1,
      py::arg("raw") = false,
      "Write a synthetic recording (known motion, lossy channel); returns the truth per node");
  m.attr("SAMPLE_LOST") = kSampleLost;
  m.attr("SAMPLE_OUT_OF_ORDER") = kSampleOutOfOrder;
  m.attr("SAMPLE_CALIBRATED") = kSampleCalibrated;
  m.attr("SAMPLE_RELATIVE") = kSampleRelative;
}
