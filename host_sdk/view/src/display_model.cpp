// Display state fed by the decoder, serialised at display rate (display_model.hpp).
#include "bsn/view/display_model.hpp"

#include <cmath>

#include "bsn/host/stats_json.hpp"
#include "bsn/view/json_writer.hpp"

namespace bsn::view {

namespace {

// bsn_profile.proto CommandType, indexed by value.
const char* const kCommandTypeNames[] = {"none",     "?",        "start",       "stop",
                                         "rate",     "mode",     "representation", "calibrate",
                                         "reset_calibration", "label", "identify", "reboot"};

const char* CoordinatorEventName(host::CoordinatorEventUpdate::Kind aKind) {
  switch (aKind) {
    case host::CoordinatorEventUpdate::Kind::kNetworkFormed:
      return "network_formed";
    case host::CoordinatorEventUpdate::Kind::kNodeJoined:
      return "node_joined";
    case host::CoordinatorEventUpdate::Kind::kNodeLeft:
      return "node_left";
    case host::CoordinatorEventUpdate::Kind::kNodeRejoined:
      return "node_rejoined";
    case host::CoordinatorEventUpdate::Kind::kUnknown:
      break;
  }
  return "unknown";
}

std::string DefaultLabel(uint16_t aShortAddress) {
  char text[16];
  std::snprintf(text, sizeof(text), "node_%04x", aShortAddress);
  return text;
}

}  // namespace

const char* CommandTypeName(int aType) {
  const int count = static_cast<int>(sizeof(kCommandTypeNames) / sizeof(kCommandTypeNames[0]));
  return (aType >= 0 && aType < count) ? kCommandTypeNames[aType] : "?";
}

DisplayModel::DisplayModel(const DisplayModelSettings& aSettings) : mSettings(aSettings) {}

DisplayModel::NodeView& DisplayModel::Node(uint16_t aShortAddress) {
  auto it = mNodes.find(aShortAddress);
  if (it == mNodes.end()) {
    it = mNodes.emplace(aShortAddress, NodeView()).first;
    it->second.extras.shortAddress = aShortAddress;
    it->second.extras.label = DefaultLabel(aShortAddress);
  }
  return it->second;
}

void DisplayModel::OnOrientation(const host::OrientationSample& aSample) {
  NodeView& node = Node(aSample.header.shortAddress);
  if (aSample.header.ieeeAddress != 0) {
    node.ieeeAddress = aSample.header.ieeeAddress;
  }
  if ((aSample.header.flags & host::kSampleLost) != 0) {
    ++node.lostSlots;
    return;
  }
  ++mSamples;
  node.haveOrientation = true;
  node.quaternion = aSample.quaternion;
  node.euler = aSample.ToEuler();
  node.relative = (aSample.header.flags & host::kSampleRelative) != 0;
  node.timeS = static_cast<double>(aSample.header.networkTimeUs) * 1e-6;
  mChangedSinceFrame = true;
  const int64_t sinceLastPoint = aSample.header.networkTimeUs - node.lastSeriesUs;
  // A tenth of slack, so a 50 Hz stream whose period is a hair under 20 ms
  // keeps every sample instead of every other one.
  const int64_t minimumGapUs = mSettings.seriesIntervalUs - mSettings.seriesIntervalUs / 10;
  if (node.haveSeriesPoint && sinceLastPoint >= 0 && sinceLastPoint < minimumGapUs) {
    return;  // decimated; a time that went back (a seek) starts a new series
  }
  node.haveSeriesPoint = true;
  node.lastSeriesUs = aSample.header.networkTimeUs;
  node.series.push_back({node.timeS, static_cast<float>(node.euler.roll * host::kRadToDeg),
                         static_cast<float>(node.euler.pitch * host::kRadToDeg),
                         static_cast<float>(node.euler.yaw * host::kRadToDeg), aSample.quaternion});
  if (node.series.size() > mSettings.maxSeriesPoints) {
    node.series.pop_front();
  }
}

void DisplayModel::OnEvent(const host::Event& aEvent) {
  std::lock_guard<std::mutex> lock(mMutex);
  if (const auto* orientation = std::get_if<host::OrientationSample>(&aEvent)) {
    OnOrientation(*orientation);
  } else if (const auto* raw = std::get_if<host::RawSample>(&aEvent)) {
    if ((raw->header.flags & host::kSampleLost) == 0) {
      ++mSamples;
    }
    Node(raw->header.shortAddress);
  } else if (const auto* calibration = std::get_if<host::CalibrationUpdate>(&aEvent)) {
    DisplayNodeExtras& extras = Node(calibration->header.shortAddress).extras;
    extras.calibrationPhase = calibration->phase;
    extras.hasFit = calibration->hasFit;
    extras.fitErrorPercent = calibration->fitErrorPercent;
  } else if (const auto* status = std::get_if<host::NodeStatusUpdate>(&aEvent)) {
    DisplayNodeExtras& extras = Node(status->header.shortAddress).extras;
    extras.hasStatus = true;
    extras.batteryMv = status->batteryMv;
    extras.streamRateHz = status->streamRateHz;
    extras.streaming = status->streaming;
  } else if (const auto* info = std::get_if<host::NodeInfoUpdate>(&aEvent)) {
    if (!info->label.empty()) {
      Node(info->header.shortAddress).extras.label = info->label;
    }
  } else if (const auto* response = std::get_if<host::CommandResponseUpdate>(&aEvent)) {
    JsonWriter json;
    json.BeginObject()
        .Key("type").String("command_response")
        .Key("node").String(host::FormatShortAddress(response->header.shortAddress))
        .Key("label").String(Node(response->header.shortAddress).extras.label)
        .Key("sequence").Unsigned(response->sequence)
        .Key("command").String(CommandTypeName(response->type))
        .Key("status").Integer(response->status)
        .Key("network_time_s").Number(static_cast<double>(response->header.networkTimeUs) * 1e-6)
        .EndObject();
    PushNotice(json.Take());
  } else if (const auto* ack = std::get_if<host::CommandAckUpdate>(&aEvent)) {
    JsonWriter json;
    json.BeginObject()
        .Key("type").String("command_ack")
        .Key("sequence").Unsigned(ack->sequence)
        .Key("status").Integer(ack->status)
        .EndObject();
    PushNotice(json.Take());
  } else if (const auto* event = std::get_if<host::CoordinatorEventUpdate>(&aEvent)) {
    JsonWriter json;
    json.BeginObject()
        .Key("type").String("coordinator_event")
        .Key("event").String(CoordinatorEventName(event->kind))
        .Key("node").String(host::FormatShortAddress(event->shortAddress))
        .Key("channel").Unsigned(event->channel)
        .Key("network_time_s").Number(static_cast<double>(event->networkTimeUs) * 1e-6)
        .EndObject();
    PushNotice(json.Take());
  }
}

void DisplayModel::PushNotice(std::string aJson) {
  mNotices.push_back(std::move(aJson));
  if (mNotices.size() > mSettings.maxNotices) {
    mNotices.pop_front();
  }
}

void DisplayModel::AddNotice(std::string aJson) {
  std::lock_guard<std::mutex> lock(mMutex);
  PushNotice(std::move(aJson));
}

void DisplayModel::Reset() {
  std::lock_guard<std::mutex> lock(mMutex);
  mNodes.clear();
  mChangedSinceFrame = true;
}

std::string DisplayModel::TakeFrame() {
  std::lock_guard<std::mutex> lock(mMutex);
  if (!mChangedSinceFrame) {
    return std::string();
  }
  mChangedSinceFrame = false;
  JsonWriter json;
  json.BeginObject().Key("type").String("frame").Key("seq").Unsigned(++mFrameSequence);
  json.Key("samples").Unsigned(mSamples - mSamplesAtLastFrame);
  mSamplesAtLastFrame = mSamples;
  json.Key("nodes").BeginArray();
  for (auto& [address, node] : mNodes) {
    json.BeginObject()
        .Key("addr").String(host::FormatShortAddress(address))
        .Key("label").String(node.extras.label);
    if (node.haveOrientation) {
      json.Key("t").Number(node.timeS, 4);
      json.Key("q").BeginArray();
      json.Number(node.quaternion.w, 5).Number(node.quaternion.x, 5).Number(node.quaternion.y, 5).Number(
          node.quaternion.z, 5);
      json.EndArray();
      json.Key("euler").BeginArray();
      json.Number(node.euler.roll * host::kRadToDeg, 2)
          .Number(node.euler.pitch * host::kRadToDeg, 2)
          .Number(node.euler.yaw * host::kRadToDeg, 2);
      json.EndArray();
      json.Key("relative").Bool(node.relative);
    }
    json.Key("series").BeginArray();
    for (const SeriesPoint& point : node.series) {
      json.BeginArray()
          .Number(point.timeS, 3)
          .Number(point.roll, 2)
          .Number(point.pitch, 2)
          .Number(point.yaw, 2)
          .Number(point.quaternion.w, 4)
          .Number(point.quaternion.x, 4)
          .Number(point.quaternion.y, 4)
          .Number(point.quaternion.z, 4)
          .EndArray();
    }
    json.EndArray();
    node.series.clear();
    json.EndObject();
  }
  json.EndArray().EndObject();
  return json.Take();
}

std::vector<std::string> DisplayModel::TakeNotices() {
  std::lock_guard<std::mutex> lock(mMutex);
  std::vector<std::string> notices(std::make_move_iterator(mNotices.begin()), std::make_move_iterator(mNotices.end()));
  mNotices.clear();
  return notices;
}

std::vector<DisplayNodeExtras> DisplayModel::Extras() const {
  std::lock_guard<std::mutex> lock(mMutex);
  std::vector<DisplayNodeExtras> extras;
  for (const auto& [address, node] : mNodes) {
    extras.push_back(node.extras);
  }
  return extras;
}

uint64_t DisplayModel::SamplesSeen() const {
  std::lock_guard<std::mutex> lock(mMutex);
  return mSamples;
}

}  // namespace bsn::view
