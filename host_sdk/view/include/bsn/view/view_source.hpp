// The data side of `bsn view`: a stream URI's bytes through one host-link
// decoder into the DisplayModel, an optional recording of every byte
// (started and stopped at any time, independent of any browser), node
// commands to the coordinator, and for file: URIs a ReplayPlayer with pause
// and seek. The decoder runs on the transport's (or player's) thread; every
// other method may be called from any thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "bsn/host/decoder.hpp"
#include "bsn/host/node_command.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/host/transport.hpp"
#include "bsn/view/display_model.hpp"
#include "bsn/view/replay_player.hpp"

namespace bsn::view {

struct RecordingStatus {
  bool active = false;
  std::string path;
  uint64_t records = 0;
  uint64_t bytes = 0;
};

class ViewSource {
 public:
  // file:PATH[?speed=F&paused=1] opens a ReplayPlayer (pace=fast is not a
  // view: it is refused); any other scheme goes to the TransportRegistry.
  // Throws host::UriError, host::TransportError or host::RecordingError.
  ViewSource(const std::string& aUri, DisplayModel& aModel,
             const host::DecoderSettings& aSettings = host::DecoderSettings());
  ~ViewSource();
  ViewSource(const ViewSource&) = delete;
  ViewSource& operator=(const ViewSource&) = delete;

  void Start();
  void Close();

  std::vector<host::NodeSummary> Nodes() const;
  host::DecoderCounters Counters() const;
  std::string Describe() const;
  const std::string& UriText() const { return mUri; }
  bool Ended() const;
  std::string EndReason() const;

  // aShortAddress 0xFFFF: every node known now.
  void StartReferenceFrame(uint16_t aShortAddress, size_t aSamples);
  // The HostCommand's sequence (echoed in the command_ack). Throws
  // host::TransportError on a replay, std::invalid_argument for a bad value.
  uint16_t SendCommand(const host::NodeCommand& aCommand);

  // Throws host::RecordingError (cannot create) or std::logic_error if one
  // is already running.
  void StartRecording(const std::string& aPath);
  RecordingStatus StopRecording();
  RecordingStatus Recording() const;
  // Flushes a quiet recording (call about once a second).
  void FlushRecording();

  // Replay controls; false/nullopt for a live source.
  bool IsReplay() const { return mPlayer != nullptr; }
  std::optional<ReplayPosition> Position() const;
  void SetPaused(bool aPaused);  // throw std::logic_error on a live source
  void Seek(double aSeconds);

 private:
  void OnBytes(int64_t aHostTimeUs, ByteView aBytes);
  void OnClosed(std::error_code aError, const std::string& aWhat);
  void ResetDecoder();

  std::string mUri;
  DisplayModel& mModel;
  host::DecoderSettings mSettings;
  ReplayPlayer* mPlayer = nullptr;  // mTransport when it is a replay
  std::unique_ptr<host::Transport> mTransport;

  mutable std::mutex mMutex;  // decoder and recorder: the decoding thread vs. queries
  std::unique_ptr<host::HostLinkDecoder> mDecoder;
  std::unique_ptr<host::RecordingWriter> mRecorder;
  std::string mRecordingPath;
  std::atomic<bool> mEnded{false};
  std::string mEndReason;
  std::atomic<uint16_t> mNextSequence{1};
  std::atomic<uint8_t> mFrameSequence{0};
  bool mStarted = false;
  bool mClosed = false;
};

}  // namespace bsn::view
