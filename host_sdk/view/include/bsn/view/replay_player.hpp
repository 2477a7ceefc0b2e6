// A .bsnrec replay for the live view: the recording's chunks at their
// recorded pace, with pause, resume and seek. A seek restarts decoding from
// the beginning of the file (the loss statistics and reference frames are
// cumulative, so a decoder cannot jump) and feeds everything before the
// target as fast as it can before going on at the recorded pace; the reset
// handler tells the owner to start a fresh decoder first.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "bsn/host/transport.hpp"

namespace bsn::view {

struct ReplayPosition {
  double seconds = 0.0;       // recorded time since the first chunk
  double totalSeconds = 0.0;  // of the whole recording
  bool paused = false;
  bool ended = false;
};

class ReplayPlayer : public host::Transport {
 public:
  using ResetHandler = std::function<void()>;

  // Reads the whole file once for its length; throws host::RecordingError.
  // aSpeed > 0 scales the pace (2 = twice as fast).
  ReplayPlayer(std::string aPath, double aSpeed, bool aStartPaused = false);
  ~ReplayPlayer() override;

  void SetResetHandler(ResetHandler aHandler) { mOnReset = std::move(aHandler); }

  void Start(DataHandler aOnData, ClosedHandler aOnClosed) override;
  void Write(ByteView aBytes) override;  // throws TransportError: a recording cannot be sent to
  void Close() override;
  std::string Describe() const override;

  void SetPaused(bool aPaused);
  // Clamped to [0, total]; seeking after the end replays from there again.
  void Seek(double aSeconds);
  ReplayPosition Position() const;

 private:
  void Run();

  std::string mPath;
  double mSpeed;
  int64_t mFirstUs = 0;
  int64_t mLastUs = 0;
  uint64_t mChunks = 0;
  DataHandler mOnData;
  ClosedHandler mOnClosed;
  ResetHandler mOnReset;

  mutable std::mutex mMutex;
  std::condition_variable mChanged;
  bool mPaused;
  bool mClosing = false;
  bool mEnded = false;
  double mSeekTo = -1.0;     // pending seek target (s), < 0 if none
  double mPositionS = 0.0;
  std::thread mThread;
};

}  // namespace bsn::view
