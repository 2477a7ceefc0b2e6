// PacedRun: a BodyNetwork stepped on its own thread, either paced to the
// wall clock (virtual time advances with real time, for serving the host
// link to live clients) or as fast as possible. Host-link bytes leave
// through a handler on the run's thread; host bytes come in from any
// thread and reach the coordinator at the next 10 ms step. Host only.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "bsn/sim/body_network.hpp"

namespace bsn::sim {

struct PacedRunOptions {
  bool realTime = true;  // false: as fast as possible
  double speed = 1.0;    // virtual seconds per wall second when realTime
  TimeUs stepUs = 10000;  // virtual time per step (the host link's delivery period)
};

class PacedRun {
 public:
  using DoneHandler = std::function<void(const BodyNetworkResult& aResult)>;
  // Failure inside the run (the network threw): the exception's text.
  using FailedHandler = std::function<void(const std::string& aWhat)>;

  PacedRun(std::unique_ptr<BodyNetwork> aNetwork, const PacedRunOptions& aOptions);
  ~PacedRun();  // Stop()
  PacedRun(const PacedRun&) = delete;
  PacedRun& operator=(const PacedRun&) = delete;

  // Starts the thread; call once. aOnBytes gets every host-link batch,
  // aOnDone the summary once the run reached its end (not after Stop()).
  void Start(BodyNetwork::HostLinkHandler aOnBytes, DoneHandler aOnDone, FailedHandler aOnFailed = {});
  // Thread-safe: queued for the coordinator's host-link input.
  void Inject(ByteView aBytes);
  // Ends the run early (no done handler) and joins the thread. Idempotent;
  // never call it from a handler.
  void Stop();
  // Blocks until the run ended (reached its end, failed or was stopped).
  void Wait();
  bool Finished() const { return mFinished.load(); }
  // The summary (also after Stop()); valid once Finished() and the run did
  // not fail.
  const BodyNetworkResult& Result() const { return mResult; }
  // Virtual time reached, thread-safe.
  TimeUs Now() const { return mNow.load(); }

 private:
  void Loop();

  std::unique_ptr<BodyNetwork> mNetwork;
  PacedRunOptions mOptions;
  BodyNetwork::HostLinkHandler mOnBytes;
  DoneHandler mOnDone;
  FailedHandler mOnFailed;
  std::mutex mMutex;
  std::condition_variable mWake;
  std::vector<uint8_t> mInput;  // host bytes waiting for the next step
  bool mStopping = false;
  BodyNetworkResult mResult;
  std::atomic<bool> mFinished{false};
  std::atomic<TimeUs> mNow{0};
  std::thread mThread;
};

}  // namespace bsn::sim
