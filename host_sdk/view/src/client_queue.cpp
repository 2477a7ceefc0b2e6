// Per-client bounded queue with replaceable display frames (client_queue.hpp).
#include "bsn/view/client_queue.hpp"

namespace bsn::view {

bool ClientQueue::Push(Message aMessage, bool aReplaceable) {
  if (aReplaceable) {
    const size_t firstWaiting = mWriting ? 1 : 0;
    size_t waiting = 0;
    size_t oldest = mQueue.size();
    for (size_t i = firstWaiting; i < mQueue.size(); ++i) {
      if (mQueue[i].replaceable) {
        if (waiting == 0) {
          oldest = i;
        }
        ++waiting;
      }
    }
    if (waiting >= mLimit) {
      mQueue.erase(mQueue.begin() + static_cast<std::ptrdiff_t>(oldest));
      ++mDropped;
    }
  }
  mQueue.push_back({std::move(aMessage), aReplaceable});
  if (mWriting) {
    return false;
  }
  mWriting = true;
  return true;
}

bool ClientQueue::Pop() {
  if (!mWriting || mQueue.empty()) {
    return false;
  }
  if (mQueue.front().replaceable) {
    ++mSentReplaceable;
  }
  mQueue.pop_front();
  mWriting = !mQueue.empty();
  return mWriting;
}

}  // namespace bsn::view
