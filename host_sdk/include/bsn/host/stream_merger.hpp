// Several coordinators (e.g. three networks on different channels) merged
// into one host time base. Each source is one coordinator's stream, decoded
// with its own HostLinkDecoder, so each has its own network clock and its
// own ClockMapper: its events already carry host times. The merger puts the
// events of all sources into one sequence ordered by host time, each tagged
// with the source it came from.
//
// Ordering: a source delivers its events roughly, not exactly, in host-time
// order (a batch's first sample arrives a batch period after it was taken,
// another node's sample at once). The merger holds every event until each
// source that has not ended has delivered an event at least holdBackUs
// later, then releases events in (host time, source, arrival) order. An
// event older than one already released (a source stalled longer than the
// hold-back) is still delivered, right away, and counted as late: nothing
// is dropped. Not thread-safe (MergedStream serialises the calls).
#pragma once

#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

#include "bsn/host/events.hpp"

namespace bsn::host {

struct MergedEvent {
  size_t source = 0;  // index of the coordinator stream (order of the URIs)
  Event event;
};

struct StreamMergerSettings {
  int64_t holdBackUs = 1000000;  // at least the largest in-source disorder (batch span + latency)
};

struct StreamMergerCounters {
  uint64_t pushed = 0;
  uint64_t emitted = 0;
  uint64_t late = 0;  // emitted after a later event had been released
};

// The host time an event is ordered by (sample time for samples, the
// record's time otherwise).
int64_t EventHostTimeUs(const Event& aEvent);

class StreamMerger {
 public:
  using Sink = std::function<void(const MergedEvent& aEvent)>;

  StreamMerger(size_t aSources, Sink aSink, const StreamMergerSettings& aSettings = StreamMergerSettings());

  // The next event of source aSource, in that source's delivery order.
  void Push(size_t aSource, const Event& aEvent);
  // Source aSource has ended: it no longer holds the others back.
  void EndSource(size_t aSource);
  // Releases everything held (all sources ended, or the caller stops).
  void Flush();

  const StreamMergerCounters& Counters() const { return mCounters; }
  size_t Held() const { return mHeld.size(); }

 private:
  struct Pending {
    int64_t hostTimeUs;
    size_t source;
    uint64_t arrival;
    Event event;
  };
  struct Later {
    bool operator()(const Pending& aA, const Pending& aB) const;
  };
  void Release();
  void Emit(const Pending& aPending);

  Sink mSink;
  StreamMergerSettings mSettings;
  std::vector<int64_t> mNewestUs;  // newest host time seen per source
  std::vector<bool> mSeen;
  std::vector<bool> mEnded;
  std::priority_queue<Pending, std::vector<Pending>, Later> mHeld;
  uint64_t mArrivals = 0;
  bool mReleasedAny = false;
  int64_t mReleasedUpToUs = 0;
  StreamMergerCounters mCounters;
};

}  // namespace bsn::host
