// Stats messages and page commands (view_messages.hpp).
#include "bsn/view/view_messages.hpp"

#include <cmath>
#include <ctime>
#include <functional>
#include <map>

#include "bsn/host/stats_json.hpp"
#include "bsn/view/client_message.hpp"
#include "bsn/view/json_writer.hpp"

namespace bsn::view {

namespace {

void WriteReplay(JsonWriter& aJson, const ViewSource& aSource) {
  const std::optional<ReplayPosition> position = aSource.Position();
  if (!position) {
    aJson.Null();
    return;
  }
  aJson.BeginObject()
      .Key("seconds").Number(position->seconds, 3)
      .Key("total_seconds").Number(position->totalSeconds, 3)
      .Key("paused").Bool(position->paused)
      .Key("ended").Bool(position->ended)
      .EndObject();
}

void WriteRecording(JsonWriter& aJson, const RecordingStatus& aStatus) {
  aJson.BeginObject()
      .Key("active").Bool(aStatus.active)
      .Key("path").String(aStatus.path)
      .Key("records").Unsigned(aStatus.records)
      .Key("bytes").Unsigned(aStatus.bytes)
      .EndObject();
}

// Table of page commands that are node commands: name -> kind and whether
// "value" is required.
struct NodeCommandRow {
  const char* name;
  host::NodeCommand::Kind kind;
  bool needsValue;
  uint32_t defaultValue;
};

constexpr NodeCommandRow kNodeCommands[] = {
    {"start", host::NodeCommand::Kind::kStart, false, 0},
    {"stop", host::NodeCommand::Kind::kStop, false, 0},
    {"rate", host::NodeCommand::Kind::kRate, true, 0},                // Hz, 10..200
    {"mode", host::NodeCommand::Kind::kMode, true, 0},                // 0 orientation, 1 raw, 2 both
    {"calibrate", host::NodeCommand::Kind::kCalibrate, false, 0},
    {"reset_calibration", host::NodeCommand::Kind::kResetCalibration, false, 0},
    {"identify", host::NodeCommand::Kind::kIdentify, false, 5},       // seconds, 1..255
};

std::string DefaultRecordingPath() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char name[64];
  std::strftime(name, sizeof(name), "bsn-view-%Y%m%d-%H%M%S.bsnrec", &utc);
  return name;
}

std::string Reply(const std::string& aId, const std::string& aCommand, bool aOk, const std::string& aError,
                  const std::function<void(JsonWriter&)>& aExtra = nullptr) {
  JsonWriter json;
  json.BeginObject().Key("type").String("reply").Key("id").String(aId).Key("cmd").String(aCommand).Key("ok").Bool(
      aOk);
  if (!aOk) {
    json.Key("error").String(aError);
  }
  if (aExtra) {
    aExtra(json);
  }
  json.EndObject();
  return json.Take();
}

}  // namespace

std::string BuildStatsMessage(const ViewSource& aSource, const DisplayModel& aModel, const ServerCounters& aServer) {
  std::map<uint16_t, DisplayNodeExtras> extras;
  for (const DisplayNodeExtras& e : aModel.Extras()) {
    extras[e.shortAddress] = e;
  }
  const std::vector<host::NodeSummary> nodes = aSource.Nodes();
  const host::DecoderCounters counters = aSource.Counters();
  JsonWriter json;
  json.BeginObject().Key("type").String("stats").Key("nodes").BeginArray();
  for (const host::NodeSummary& node : nodes) {
    const host::NodeStats& stats = node.Primary();
    const DisplayNodeExtras& extra = extras[node.shortAddress];
    json.BeginObject()
        .Key("addr").String(host::FormatShortAddress(node.shortAddress))
        .Key("label").String(node.label)
        .Key("rate_hz").Number(node.RateHz(), 1)
        .Key("samples_received").Unsigned(stats.loss.samplesReceived)
        .Key("samples_lost").Unsigned(stats.loss.samplesLost)
        .Key("loss_pct").Number(stats.loss.LossPercent(), 3)
        .Key("loss_pct_1s").Number(stats.lossPct1s, 3)
        .Key("rssi_dbm").Number(stats.rssiDbm.Mean(), 1)
        .Key("lqi").Number(stats.lqi.Mean(), 1)
        .Key("battery_mv").Unsigned(node.batteryMv)
        .Key("has_status").Bool(node.hasStatus)
        .Key("calibration").String(host::CalibrationPhaseName(node.calibrationPhase))
        .Key("fit_error_pct");
    if (extra.hasFit) {
      json.Number(extra.fitErrorPercent, 2);
    } else {
      json.Null();
    }
    json.Key("reference_ready").Bool(node.referenceReady).EndObject();
  }
  json.EndArray();
  json.Key("counters").BeginObject()
      .Key("bytes").Unsigned(counters.bytes)
      .Key("records").Unsigned(counters.records)
      .Key("damaged_frames").Unsigned(counters.damagedFrames)
      .Key("malformed_records").Unsigned(counters.malformedRecords)
      .Key("samples").Unsigned(counters.samples)
      .Key("lost_slots").Unsigned(counters.lostSlots)
      .EndObject();
  json.Key("source").BeginObject()
      .Key("uri").String(aSource.UriText())
      .Key("describe").String(aSource.Describe())
      .Key("ended").Bool(aSource.Ended())
      .Key("end_reason").String(aSource.EndReason())
      .Key("can_command").Bool(!aSource.IsReplay())
      .EndObject();
  json.Key("replay");
  WriteReplay(json, aSource);
  json.Key("recording");
  WriteRecording(json, aSource.Recording());
  json.Key("server").BeginObject()
      .Key("clients").Unsigned(aServer.clients)
      .Key("frames_sent").Unsigned(aServer.framesSent)
      .Key("frames_dropped").Unsigned(aServer.framesDropped)
      .EndObject();
  json.EndObject();
  return json.Take();
}

std::string BuildApiStats(const ViewSource& aSource) {
  const std::vector<host::NodeSummary> nodes = aSource.Nodes();
  const host::DecoderCounters counters = aSource.Counters();
  JsonWriter json;
  json.BeginObject()
      .Key("records").Unsigned(counters.records)
      .Key("bytes").Unsigned(counters.bytes)
      .Key("samples").Unsigned(counters.samples)
      .Key("ended").Bool(aSource.Ended())
      .Key("nodes").BeginArray();
  for (const host::NodeSummary& node : nodes) {
    json.Raw(host::NodeSummaryToJson(node));
  }
  json.EndArray().EndObject();
  return json.Take();
}

std::string HandleClientMessage(const std::string& aText, ViewSource& aSource, DisplayModel& aModel) {
  std::string id;
  std::string command;
  try {
    const ClientMessage message = ClientMessage::Parse(aText);
    if (message.Has("id")) {
      const ClientMessage::Value& value = message.fields.at("id");
      id = value.kind == ClientMessage::Value::Kind::kString ? value.text : std::to_string(value.number);
    }
    command = message.GetString("cmd");
    if (command == "record_start") {
      const std::string path = message.GetString("path", DefaultRecordingPath());
      aSource.StartRecording(path);
      JsonWriter notice;
      notice.BeginObject().Key("type").String("recording").Key("active").Bool(true).Key("path").String(path).EndObject();
      aModel.AddNotice(notice.Take());
      return Reply(id, command, true, "", [&](JsonWriter& aJson) { aJson.Key("path").String(path); });
    }
    if (command == "record_stop") {
      const RecordingStatus status = aSource.StopRecording();
      JsonWriter notice;
      notice.BeginObject()
          .Key("type").String("recording")
          .Key("active").Bool(false)
          .Key("path").String(status.path)
          .Key("records").Unsigned(status.records)
          .Key("bytes").Unsigned(status.bytes)
          .EndObject();
      aModel.AddNotice(notice.Take());
      return Reply(id, command, true, "", [&](JsonWriter& aJson) {
        aJson.Key("path").String(status.path).Key("records").Unsigned(status.records);
      });
    }
    if (command == "reference") {
      const double samples = message.GetNumber("samples", 100);
      if (!(samples >= 1 && samples <= 10000)) {
        throw ClientMessageError("reference: samples must be 1..10000");
      }
      aSource.StartReferenceFrame(ParseShortAddress(message.GetString("node", "all")), static_cast<size_t>(samples));
      return Reply(id, command, true, "");
    }
    if (command == "pause" || command == "resume") {
      aSource.SetPaused(command == "pause");
      return Reply(id, command, true, "");
    }
    if (command == "seek") {
      aSource.Seek(message.GetNumber("seconds"));
      return Reply(id, command, true, "");
    }
    for (const NodeCommandRow& row : kNodeCommands) {
      if (command != row.name) {
        continue;
      }
      host::NodeCommand nodeCommand;
      nodeCommand.kind = row.kind;
      nodeCommand.shortAddress = ParseShortAddress(message.GetString("node", "all"));
      const double value = row.needsValue ? message.GetNumber("value") : message.GetNumber("value", row.defaultValue);
      if (!(value >= 0 && value <= 65535) || value != std::floor(value)) {
        throw ClientMessageError(std::string(row.name) + ": value must be a whole number");
      }
      nodeCommand.value = static_cast<uint32_t>(value);
      const uint16_t sequence = aSource.SendCommand(nodeCommand);
      return Reply(id, command, true, "", [&](JsonWriter& aJson) { aJson.Key("sequence").Unsigned(sequence); });
    }
    throw ClientMessageError("unknown cmd \"" + command +
                             "\"; expected record_start, record_stop, reference, pause, resume, seek, start, stop, "
                             "rate, mode, calibrate, reset_calibration or identify");
  } catch (const std::exception& e) {
    return Reply(id, command, false, e.what());
  }
}

}  // namespace bsn::view
