// Paced .bsnrec replay with pause and seek (replay_player.hpp).
#include "bsn/view/replay_player.hpp"

#include <algorithm>
#include <chrono>

#include "bsn/host/recording.hpp"

namespace bsn::view {

ReplayPlayer::ReplayPlayer(std::string aPath, double aSpeed, bool aStartPaused)
    : mPath(std::move(aPath)), mSpeed(aSpeed > 0.0 ? aSpeed : 1.0), mPaused(aStartPaused) {
  host::RecordingReader reader(mPath);
  host::RecordedChunk chunk;
  while (reader.Next(chunk) == host::RecordingReader::Status::kRecord) {
    if (mChunks == 0) {
      mFirstUs = chunk.hostTimeUs;
    }
    mLastUs = std::max(mLastUs, chunk.hostTimeUs);
    ++mChunks;
  }
  if (mChunks == 0) {
    throw host::RecordingError(mPath + ": no records to replay");
  }
}

ReplayPlayer::~ReplayPlayer() { Close(); }

void ReplayPlayer::Start(DataHandler aOnData, ClosedHandler aOnClosed) {
  mOnData = std::move(aOnData);
  mOnClosed = std::move(aOnClosed);
  mThread = std::thread([this] { Run(); });
}

void ReplayPlayer::Write(ByteView) {
  throw host::TransportError("a replayed recording cannot take commands (" + mPath + ")");
}

void ReplayPlayer::Close() {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    mClosing = true;
  }
  mChanged.notify_all();
  if (mThread.joinable()) {
    mThread.join();
  }
}

std::string ReplayPlayer::Describe() const { return "replay of " + mPath + " (pause and seek)"; }

void ReplayPlayer::SetPaused(bool aPaused) {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    mPaused = aPaused;
  }
  mChanged.notify_all();
}

void ReplayPlayer::Seek(double aSeconds) {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    const double total = static_cast<double>(mLastUs - mFirstUs) * 1e-6;
    mSeekTo = std::clamp(aSeconds, 0.0, total);
  }
  mChanged.notify_all();
}

ReplayPosition ReplayPlayer::Position() const {
  std::lock_guard<std::mutex> lock(mMutex);
  ReplayPosition position;
  position.seconds = mPositionS;
  position.totalSeconds = static_cast<double>(mLastUs - mFirstUs) * 1e-6;
  position.paused = mPaused;
  position.ended = mEnded;
  return position;
}

void ReplayPlayer::Run() {
  using Clock = std::chrono::steady_clock;
  std::string error;
  try {
    for (;;) {  // one pass over the file per seek
      double fastUntilS = -1.0;
      {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mSeekTo >= 0.0) {
          fastUntilS = mSeekTo;
          mSeekTo = -1.0;
        }
        mEnded = false;
      }
      if (fastUntilS >= 0.0 && mOnReset) {
        mOnReset();
      }
      host::RecordingReader reader(mPath);
      host::RecordedChunk chunk;
      // Wall clock of recorded time 0 at the current pace; moved on by pauses.
      Clock::time_point origin = Clock::now();
      bool seekRequested = false;
      while (reader.Next(chunk) == host::RecordingReader::Status::kRecord) {
        const double atS = static_cast<double>(chunk.hostTimeUs - mFirstUs) * 1e-6;
        if (atS >= fastUntilS) {
          if (fastUntilS >= 0.0) {
            origin = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(atS / mSpeed));
            fastUntilS = -1.0;
          }
          std::unique_lock<std::mutex> lock(mMutex);
          for (;;) {
            if (mClosing) {
              return;
            }
            if (mSeekTo >= 0.0) {
              seekRequested = true;
              break;
            }
            if (mPaused) {
              const Clock::time_point pausedAt = Clock::now();
              mChanged.wait(lock, [this] { return !mPaused || mClosing || mSeekTo >= 0.0; });
              origin += Clock::now() - pausedAt;
              continue;
            }
            const Clock::time_point due =
                origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(atS / mSpeed));
            if (Clock::now() >= due) {
              break;
            }
            mChanged.wait_until(lock, due);
          }
          if (seekRequested) {
            break;
          }
          mPositionS = atS;
        } else {
          std::lock_guard<std::mutex> lock(mMutex);
          if (mClosing) {
            return;
          }
          mPositionS = atS;
        }
        mOnData(chunk.hostTimeUs, ByteView(chunk.bytes.data(), chunk.bytes.size()));
      }
      if (seekRequested) {
        continue;
      }
      // The end: wait for a seek (replay again) or the close.
      std::unique_lock<std::mutex> lock(mMutex);
      mEnded = true;
      mChanged.wait(lock, [this] { return mClosing || mSeekTo >= 0.0; });
      if (mClosing) {
        lock.unlock();
        if (mOnClosed) {
          mOnClosed(std::error_code(), "end of recording");
        }
        return;
      }
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (mOnClosed) {
    mOnClosed(std::make_error_code(std::errc::io_error), error);
  }
}

}  // namespace bsn::view
