// PtyHostLink: see pty_host_link.hpp. The thread wakes every 5 ms, writes
// the octets the baud allows since the last write (a token bucket of at
// most 20 ms worth) and reads whatever the host wrote.
#include "bsn/sim/serve/pty_host_link.hpp"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace bsn::sim {

namespace {
constexpr int kTickMs = 5;
constexpr double kBitsPerOctet = 10.0;  // 8N1: start + 8 data + stop
constexpr double kBurstSeconds = 0.02;
}  // namespace

PtyHostLink::PtyHostLink(uint32_t aBaud, InputHandler aOnInput) : mBaud(aBaud), mOnInput(std::move(aOnInput)) {
  if (aBaud < 300 || aBaud > 4000000) throw std::invalid_argument("pty: baud must be 300..4000000");
  char name[256] = {};
  if (openpty(&mMaster, &mSlave, name, nullptr, nullptr) != 0) {
    throw std::runtime_error(std::string("pty: openpty failed: ") + std::strerror(errno));
  }
  mSlavePath = name;
  // Raw: the host link is binary (no echo, no CR/LF translation, no signals).
  termios tio{};
  if (tcgetattr(mSlave, &tio) == 0) {
    cfmakeraw(&tio);
    (void)tcsetattr(mSlave, TCSANOW, &tio);
  }
  fcntl(mMaster, F_SETFL, fcntl(mMaster, F_GETFL) | O_NONBLOCK);
  mThread = std::thread([this] { Loop(); });
}

PtyHostLink::~PtyHostLink() { Close(0); }

void PtyHostLink::Send(ByteView aBytes) {
  std::lock_guard<std::mutex> lock(mMutex);
  mQueue.insert(mQueue.end(), aBytes.data, aBytes.data + aBytes.size);
  if (mQueue.size() > kMaxBacklog) {
    const size_t excess = mQueue.size() - kMaxBacklog;
    mQueue.erase(mQueue.begin(), mQueue.begin() + static_cast<std::ptrdiff_t>(excess));
    mDropped += excess;
  }
}

void PtyHostLink::Close(int aTimeoutMs) {
  if (mThread.joinable()) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(aTimeoutMs);
    while (std::chrono::steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mQueue.empty()) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(kTickMs));
    }
    mStopping = true;
    mThread.join();
  }
  if (mMaster >= 0) close(mMaster);
  if (mSlave >= 0) close(mSlave);
  mMaster = mSlave = -1;
}

void PtyHostLink::Loop() {
  using Clock = std::chrono::steady_clock;
  const double octetsPerSecond = static_cast<double>(mBaud) / kBitsPerOctet;
  double credit = 0.0;
  Clock::time_point last = Clock::now();
  uint8_t buffer[1024];
  while (!mStopping) {
    pollfd fd{mMaster, POLLIN, 0};
    (void)poll(&fd, 1, kTickMs);
    if (fd.revents & POLLIN) {
      const ssize_t n = read(mMaster, buffer, sizeof(buffer));
      if (n > 0 && mOnInput) mOnInput(ByteView(buffer, static_cast<size_t>(n)));
    }
    const Clock::time_point now = Clock::now();
    credit = std::min(credit + octetsPerSecond * std::chrono::duration<double>(now - last).count(),
                      std::max(1.0, octetsPerSecond * kBurstSeconds));
    last = now;
    size_t count = 0;
    {
      std::lock_guard<std::mutex> lock(mMutex);
      count = std::min({mQueue.size(), sizeof(buffer), static_cast<size_t>(credit)});
      std::copy(mQueue.begin(), mQueue.begin() + static_cast<std::ptrdiff_t>(count), buffer);
    }
    if (count == 0) continue;
    const ssize_t written = write(mMaster, buffer, count);
    if (written <= 0) continue;  // the pty is full (host not reading): try again next tick
    {
      std::lock_guard<std::mutex> lock(mMutex);
      mQueue.erase(mQueue.begin(), mQueue.begin() + written);
    }
    credit -= static_cast<double>(written);
    mBytesSent += static_cast<uint64_t>(written);
  }
}

}  // namespace bsn::sim
