// Merging coordinator streams by host time (see stream_merger.hpp).
#include "bsn/host/stream_merger.hpp"

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace bsn::host {

int64_t EventHostTimeUs(const Event& aEvent) {
  return std::visit(
      [](const auto& aValue) -> int64_t {
        using T = std::decay_t<decltype(aValue)>;
        if constexpr (std::is_same_v<T, OrientationSample> || std::is_same_v<T, RawSample>) {
          return aValue.header.hostTimeUs;
        } else if constexpr (std::is_same_v<T, CoordinatorEventUpdate> || std::is_same_v<T, CoordinatorStatusUpdate> ||
                             std::is_same_v<T, CommandAckUpdate>) {
          return aValue.hostTimeUs;
        } else {
          return aValue.header.hostTimeUs;
        }
      },
      aEvent);
}

bool StreamMerger::Later::operator()(const Pending& aA, const Pending& aB) const {
  if (aA.hostTimeUs != aB.hostTimeUs) return aA.hostTimeUs > aB.hostTimeUs;
  if (aA.source != aB.source) return aA.source > aB.source;
  return aA.arrival > aB.arrival;
}

StreamMerger::StreamMerger(size_t aSources, Sink aSink, const StreamMergerSettings& aSettings)
    : mSink(std::move(aSink)),
      mSettings(aSettings),
      mNewestUs(aSources, 0),
      mSeen(aSources, false),
      mEnded(aSources, false) {
  if (aSources == 0 || !mSink) {
    throw std::invalid_argument("StreamMerger: needs at least one source and a sink");
  }
}

void StreamMerger::Push(size_t aSource, const Event& aEvent) {
  if (aSource >= mNewestUs.size()) {
    throw std::out_of_range("StreamMerger: source index out of range");
  }
  ++mCounters.pushed;
  const int64_t time = EventHostTimeUs(aEvent);
  if (!mSeen[aSource] || time > mNewestUs[aSource]) {
    mNewestUs[aSource] = time;
    mSeen[aSource] = true;
  }
  Pending held{time, aSource, mArrivals++, aEvent};
  if (mReleasedAny && time < mReleasedUpToUs) {
    ++mCounters.late;  // Its place in the order is gone: deliver it now.
    Emit(held);
    return;
  }
  mHeld.push(std::move(held));
  Release();
}

void StreamMerger::EndSource(size_t aSource) {
  if (aSource < mEnded.size()) {
    mEnded[aSource] = true;
    Release();
  }
}

void StreamMerger::Flush() {
  while (!mHeld.empty()) {
    Emit(mHeld.top());
    mHeld.pop();
  }
}

// Everything at or before the watermark: the oldest "newest time" over the
// live sources, minus the hold-back.
void StreamMerger::Release() {
  bool any = false;
  int64_t watermark = 0;
  for (size_t s = 0; s < mNewestUs.size(); ++s) {
    if (mEnded[s]) {
      continue;
    }
    if (!mSeen[s]) {
      return;  // A live source not heard from yet could still deliver anything.
    }
    watermark = any ? std::min(watermark, mNewestUs[s]) : mNewestUs[s];
    any = true;
  }
  if (!any) {
    Flush();
    return;
  }
  watermark -= mSettings.holdBackUs;
  while (!mHeld.empty() && mHeld.top().hostTimeUs <= watermark) {
    Emit(mHeld.top());
    mHeld.pop();
  }
}

void StreamMerger::Emit(const Pending& aHeld) {
  if (!mReleasedAny || aHeld.hostTimeUs > mReleasedUpToUs) {
    mReleasedUpToUs = aHeld.hostTimeUs;
    mReleasedAny = true;
  }
  ++mCounters.emitted;
  mSink(MergedEvent{aHeld.source, aHeld.event});
}

}  // namespace bsn::host
