// Several Streams into one StreamMerger (see merged_stream.hpp).
#include "bsn/host/merged_stream.hpp"

#include <stdexcept>

#include "bsn/host/transport.hpp"

namespace bsn::host {

namespace {
// Ends are polled (a Stream in callback mode does not call back when it
// ends), so Next() wakes at least this often.
constexpr std::chrono::milliseconds kEndPoll{20};
}  // namespace

std::unique_ptr<MergedStream> MergedStream::Open(const std::vector<std::string>& aUris, const StreamOptions& aOptions,
                                                 const StreamMergerSettings& aMerge) {
  if (aUris.empty()) {
    throw std::invalid_argument("MergedStream: expected at least one URI");
  }
  std::vector<std::unique_ptr<Stream>> sources;
  for (const std::string& uri : aUris) {
    StreamOptions options = aOptions;
    options.recordTo.clear();  // One recording per source is the caller's choice, not a shared file.
    sources.push_back(Stream::Open(uri, options));
  }
  return std::unique_ptr<MergedStream>(new MergedStream(std::move(sources), aMerge));
}

MergedStream::MergedStream(std::vector<std::unique_ptr<Stream>> aSources, const StreamMergerSettings& aMerge)
    : mSources(std::move(aSources)),
      mMerger(mSources.size(), [this](const MergedEvent& aEvent) { mQueue.push_back(aEvent); }, aMerge),
      mSourceEnded(mSources.size(), false) {}

MergedStream::~MergedStream() { Close(); }

void MergedStream::Start() {
  for (size_t i = 0; i < mSources.size(); ++i) {
    mSources[i]->Start([this, i](const Event& aEvent) {
      std::lock_guard<std::mutex> lock(mMutex);
      mMerger.Push(i, aEvent);
      mChanged.notify_all();
    });
  }
}

void MergedStream::CheckEndedLocked() {
  bool all = true;
  for (size_t i = 0; i < mSources.size(); ++i) {
    if (!mSourceEnded[i] && mSources[i]->Ended()) {
      mSourceEnded[i] = true;
      mMerger.EndSource(i);
    }
    all = all && mSourceEnded[i];
  }
  if (all) {
    mMerger.Flush();
    mAllEnded = true;
  }
}

bool MergedStream::Next(MergedEvent& aEvent, std::chrono::milliseconds aTimeout) {
  const auto deadline = std::chrono::steady_clock::now() + aTimeout;
  std::unique_lock<std::mutex> lock(mMutex);
  for (;;) {
    if (!mQueue.empty()) {
      aEvent = std::move(mQueue.front());
      mQueue.pop_front();
      return true;
    }
    CheckEndedLocked();
    if (!mQueue.empty()) {
      continue;
    }
    if (mAllEnded) {
      return false;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      return false;
    }
    mChanged.wait_until(lock, std::min(deadline, now + kEndPoll));
  }
}

bool MergedStream::Ended() const {
  std::lock_guard<std::mutex> lock(mMutex);
  return mAllEnded && mQueue.empty();
}

StreamMergerCounters MergedStream::Counters() const {
  std::lock_guard<std::mutex> lock(mMutex);
  return mMerger.Counters();
}

void MergedStream::Close() {
  for (auto& source : mSources) {
    source->Close();  // Joins its I/O thread: no callback runs after this.
  }
}

}  // namespace bsn::host
