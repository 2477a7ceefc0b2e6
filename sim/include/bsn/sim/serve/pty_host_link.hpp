// PtyHostLink: a pseudo-terminal that stands for the coordinator's UART.
// A host program opens SlavePath() as a serial port (serial:PATH); bytes
// written with Send() come out of it no faster than the configured baud
// (10 bits per octet: start, 8 data, stop), and what the host writes is
// handed on as host-link input. Runs its own thread. Host only (POSIX
// openpty).
#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bsn/stack/bytes.hpp"

namespace bsn::sim {

class PtyHostLink {
 public:
  // Octets the host may leave unread before the oldest are dropped (a UART
  // has no flow control either; counted in Dropped()).
  static constexpr size_t kMaxBacklog = 1u << 20;
  using InputHandler = std::function<void(ByteView aBytes)>;

  // Opens the pty; throws std::runtime_error if the system has none.
  // aOnInput runs on the pty's thread.
  PtyHostLink(uint32_t aBaud, InputHandler aOnInput);
  ~PtyHostLink();  // Close()
  PtyHostLink(const PtyHostLink&) = delete;
  PtyHostLink& operator=(const PtyHostLink&) = delete;

  const std::string& SlavePath() const { return mSlavePath; }
  uint32_t Baud() const { return mBaud; }
  // Thread-safe: queued, then paced out at the baud.
  void Send(ByteView aBytes);
  // Waits up to aTimeoutMs for the queue to drain (what the host did not
  // read by then stays in the pty), then stops the thread. Idempotent.
  void Close(int aTimeoutMs = 2000);
  uint64_t BytesSent() const { return mBytesSent.load(); }
  uint64_t Dropped() const { return mDropped.load(); }

 private:
  void Loop();

  uint32_t mBaud;
  InputHandler mOnInput;
  int mMaster = -1;
  int mSlave = -1;  // kept open so the master never sees a hang-up between host sessions
  std::string mSlavePath;
  std::mutex mMutex;
  std::deque<uint8_t> mQueue;
  std::atomic<bool> mStopping{false};
  std::atomic<uint64_t> mBytesSent{0};
  std::atomic<uint64_t> mDropped{0};
  std::thread mThread;
};

}  // namespace bsn::sim
