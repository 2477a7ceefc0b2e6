// Several coordinator streams opened by URI and merged into one host time
// base (StreamMerger): e.g. three networks on channels 11, 15 and 20, each
// coordinator on its own serial port.
//
//   auto merged = bsn::host::MergedStream::Open({"serial:///dev/ttyUSB0", "serial:///dev/ttyUSB1"});
//   merged->Start();
//   bsn::host::MergedEvent event;
//   while (merged->Next(event, std::chrono::seconds(1))) { ... event.source ... }
//
// Threading: every source is a Stream in callback mode (its own I/O thread,
// its own decoder and clock mapping); the callbacks feed the merger under
// one mutex and the merged events queue for Next() (unbounded: a consumer
// that stops reading grows the queue). Source(i) gives a coordinator's own
// statistics and sends its node commands. Close() closes every source.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "bsn/host/stream.hpp"
#include "bsn/host/stream_merger.hpp"

namespace bsn::host {

class MergedStream {
 public:
  // Opens every URI (errors as Stream::Open, naming the failing URI); at
  // least one.
  static std::unique_ptr<MergedStream> Open(const std::vector<std::string>& aUris,
                                            const StreamOptions& aOptions = StreamOptions(),
                                            const StreamMergerSettings& aMerge = StreamMergerSettings());
  ~MergedStream();
  MergedStream(const MergedStream&) = delete;
  MergedStream& operator=(const MergedStream&) = delete;

  void Start();
  // The next merged event, waiting up to aTimeout. False on timeout, or
  // once every source has ended and everything was delivered (Ended()).
  bool Next(MergedEvent& aEvent, std::chrono::milliseconds aTimeout);
  bool Ended() const;

  size_t SourceCount() const { return mSources.size(); }
  Stream& Source(size_t aIndex) { return *mSources.at(aIndex); }
  StreamMergerCounters Counters() const;
  void Close();

 private:
  MergedStream(std::vector<std::unique_ptr<Stream>> aSources, const StreamMergerSettings& aMerge);
  void CheckEndedLocked();

  std::vector<std::unique_ptr<Stream>> mSources;
  mutable std::mutex mMutex;
  std::condition_variable mChanged;
  StreamMerger mMerger;
  std::deque<MergedEvent> mQueue;
  std::vector<bool> mSourceEnded;
  bool mAllEnded = false;
};

}  // namespace bsn::host
