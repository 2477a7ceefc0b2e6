// PacedRun: see paced_run.hpp. Pacing sleeps until the wall clock reaches
// the virtual time just run (start + virtual / speed), so a slow step is
// caught up by the following ones instead of drifting.
#include "bsn/sim/serve/paced_run.hpp"

#include <chrono>
#include <stdexcept>

namespace bsn::sim {

PacedRun::PacedRun(std::unique_ptr<BodyNetwork> aNetwork, const PacedRunOptions& aOptions)
    : mNetwork(std::move(aNetwork)), mOptions(aOptions) {
  if (!mNetwork) throw std::invalid_argument("PacedRun: no network");
  if (!(mOptions.speed > 0.0)) throw std::invalid_argument("PacedRun: speed must be > 0");
  if (mOptions.stepUs <= 0) throw std::invalid_argument("PacedRun: step must be > 0");
  mNow = mNetwork->Now();
}

PacedRun::~PacedRun() { Stop(); }

void PacedRun::Start(BodyNetwork::HostLinkHandler aOnBytes, DoneHandler aOnDone, FailedHandler aOnFailed) {
  if (mThread.joinable()) throw std::logic_error("PacedRun: started twice");
  mOnBytes = std::move(aOnBytes);
  mOnDone = std::move(aOnDone);
  mOnFailed = std::move(aOnFailed);
  mNetwork->SetHostLinkHandler([this](TimeUs aTime, ByteView aBytes) {
    if (mOnBytes) mOnBytes(aTime, aBytes);
  });
  mThread = std::thread([this] { Loop(); });
}

void PacedRun::Inject(ByteView aBytes) {
  std::lock_guard<std::mutex> lock(mMutex);
  mInput.insert(mInput.end(), aBytes.data, aBytes.data + aBytes.size);
}

void PacedRun::Stop() {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    mStopping = true;
  }
  mWake.notify_all();
  if (mThread.joinable()) mThread.join();
}

void PacedRun::Wait() {
  if (mThread.joinable()) mThread.join();
}

void PacedRun::Loop() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point wallStart = Clock::now();
  const TimeUs virtualStart = mNetwork->Now();
  std::vector<uint8_t> input;
  try {
    while (!mNetwork->Done()) {
      {
        std::unique_lock<std::mutex> lock(mMutex);
        if (mStopping) break;
        input.swap(mInput);
      }
      if (!input.empty()) {
        mNetwork->InjectHostBytes(ByteView(input.data(), input.size()));
        input.clear();
      }
      mNetwork->RunUntil(mNetwork->Now() + mOptions.stepUs);
      mNow = mNetwork->Now();
      if (mOptions.realTime) {
        const double wallSeconds = static_cast<double>(mNetwork->Now() - virtualStart) * 1e-6 / mOptions.speed;
        const Clock::time_point due =
            wallStart + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wallSeconds));
        std::unique_lock<std::mutex> lock(mMutex);
        mWake.wait_until(lock, due, [this] { return mStopping; });
      }
    }
    bool stopped;
    {
      std::lock_guard<std::mutex> lock(mMutex);
      stopped = mStopping;
    }
    mResult = mNetwork->Finish();
    mFinished = true;
    if (!stopped && mOnDone) mOnDone(mResult);
  } catch (const std::exception& error) {
    mFinished = true;
    if (mOnFailed) mOnFailed(error.what());
  }
}

}  // namespace bsn::sim
