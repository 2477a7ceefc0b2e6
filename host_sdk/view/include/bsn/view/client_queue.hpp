// The bounded send queue of one page's WebSocket: one message in flight,
// the rest waiting. Display frames and stats messages are replaceable (the
// next one carries the newest state): when aLimit of them already wait, the
// oldest waiting one is dropped and counted. Notices and replies are never
// dropped (they are few and each is an answer someone waits for).
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>

namespace bsn::view {

class ClientQueue {
 public:
  using Message = std::shared_ptr<const std::string>;

  explicit ClientQueue(size_t aLimit) : mLimit(aLimit == 0 ? 1 : aLimit) {}

  // Queues aMessage; true if the caller must start a write (nothing in flight).
  bool Push(Message aMessage, bool aReplaceable);
  // The message to write now; only valid after Push or Pop returned true.
  const std::string& InFlight() const { return *mQueue.front().message; }
  // The in-flight write finished; true if another one must start.
  bool Pop();

  size_t Size() const { return mQueue.size(); }
  uint64_t Dropped() const { return mDropped; }
  uint64_t SentReplaceable() const { return mSentReplaceable; }

 private:
  struct Entry {
    Message message;
    bool replaceable;
  };

  size_t mLimit;
  std::deque<Entry> mQueue;  // front() is in flight while mWriting
  bool mWriting = false;
  uint64_t mDropped = 0;
  uint64_t mSentReplaceable = 0;
};

}  // namespace bsn::view
