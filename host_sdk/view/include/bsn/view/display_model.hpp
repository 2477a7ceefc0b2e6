// What the page shows, kept current by the decoder and read at display rate:
// per node the latest orientation and a decimated Euler-angle series, the
// node's calibration and status, and the notices (command answers,
// coordinator events) every page must see. The decoder thread only updates
// a few numbers per sample under a short lock; building the JSON happens on
// the server's thread in TakeFrame(), so a slow page never slows decoding.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "bsn/host/events.hpp"

namespace bsn::view {

struct DisplayModelSettings {
  // One plot point per node per this much network time (50 Hz): plenty for
  // a 30-60 Hz display, a quarter of a 200 Hz stream.
  int64_t seriesIntervalUs = 20000;
  // Points kept per node between two frames (a seek fast-forwards through a
  // whole recording; the oldest points go first).
  size_t maxSeriesPoints = 600;
  size_t maxNotices = 256;
};

// Node facts that come from node messages rather than the loss statistics.
struct DisplayNodeExtras {
  uint16_t shortAddress = 0;
  std::string label;
  int calibrationPhase = -1;
  bool hasFit = false;
  double fitErrorPercent = 0.0;
  uint32_t batteryMv = 0;
  uint32_t streamRateHz = 0;
  bool streaming = false;
  bool hasStatus = false;
};

class DisplayModel {
 public:
  explicit DisplayModel(const DisplayModelSettings& aSettings = DisplayModelSettings());

  // Decoder thread: one decoded event.
  void OnEvent(const host::Event& aEvent);
  // Forget everything (a replay seek restarts decoding from the beginning).
  void Reset();

  // Server thread: {"type":"frame",...} with every node's latest orientation
  // and the series points since the previous call (docs/view.md). Empty when
  // nothing changed since the last frame.
  std::string TakeFrame();
  // Server thread: the notices queued since the last call, each a complete
  // JSON message.
  std::vector<std::string> TakeNotices();
  std::vector<DisplayNodeExtras> Extras() const;
  uint64_t SamplesSeen() const;

  // Adds a notice from outside the decoder (e.g. "recording started").
  void AddNotice(std::string aJson);

 private:
  struct SeriesPoint {
    double timeS;
    float roll, pitch, yaw;  // degrees
    host::Quaternion quaternion;  // for joint angles from time-aligned pairs in the page
  };
  struct NodeView {
    DisplayNodeExtras extras;
    uint64_t ieeeAddress = 0;
    bool haveOrientation = false;
    host::Quaternion quaternion;
    host::EulerAngles euler;
    bool relative = false;
    double timeS = 0.0;
    bool haveSeriesPoint = false;
    int64_t lastSeriesUs = 0;
    std::deque<SeriesPoint> series;
    uint64_t lostSlots = 0;
  };

  NodeView& Node(uint16_t aShortAddress);
  void OnOrientation(const host::OrientationSample& aSample);
  void PushNotice(std::string aJson);

  DisplayModelSettings mSettings;
  mutable std::mutex mMutex;
  std::map<uint16_t, NodeView> mNodes;
  std::deque<std::string> mNotices;
  uint64_t mFrameSequence = 0;
  uint64_t mSamples = 0;
  uint64_t mSamplesAtLastFrame = 0;
  bool mChangedSinceFrame = false;
};

// "identify", "calibrate", ... for a CommandType value (app_profile enum).
const char* CommandTypeName(int aType);

}  // namespace bsn::view
