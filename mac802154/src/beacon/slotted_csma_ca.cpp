// Slotted CSMA-CA in the CAP (802.15.4-2006 7.5.1.4).
#include "bsn/mac/beacon/slotted_csma_ca.hpp"

#include "bsn/mac/frame.hpp"

namespace bsn::mac {

namespace {

constexpr TimeUs kSifsUs = kMinSifsSymbols * kSymbolUs;
constexpr TimeUs kLifsUs = kMinLifsSymbols * kSymbolUs;

TimeUs IfsAfter(uint8_t aPsduLength) { return aPsduLength <= kMaxSifsFrameSize ? kSifsUs : kLifsUs; }

}  // namespace

void SlottedCsmaCa::Start(uint8_t aMinBe, uint8_t aMaxBe, uint8_t aMaxBackoffs, bool aBattLifeExt) {
  mNb = 0;
  mCw = kSlottedContentionWindow;
  mBe = aBattLifeExt && aMinBe > 2 ? 2 : aMinBe;
  mMaxBe = aMaxBe;
  mMaxBackoffs = aMaxBackoffs;
}

bool SlottedCsmaCa::HandleBusy() {
  mCw = kSlottedContentionWindow;
  ++mNb;
  if (mBe < mMaxBe) ++mBe;
  return mNb > mMaxBackoffs;
}

TimeUs SuperframeSync::SuperframeStartAt(TimeUs aTime) const {
  if (aTime <= beaconStart) return beaconStart;
  const TimeUs interval = timing.BeaconIntervalUs();
  return beaconStart + (aTime - beaconStart) / interval * interval;
}

TimeUs SuperframeSync::CapStartOffsetUs() const {
  const TimeUs psdu = beaconAirtimeUs / phy::kByteUs - phy::kShrPhrLength;
  return SuperframeTiming::NextBackoffBoundaryUs(beaconAirtimeUs + IfsAfter(static_cast<uint8_t>(psdu)));
}

TimeUs CapTransactionUs(uint8_t aPsduLength, bool aAckRequest) {
  TimeUs total = kSlottedContentionWindow * kUnitBackoffUs + phy::FrameAirtimeUs(aPsduLength);
  if (aAckRequest) total += phy::kTurnaroundUs + phy::FrameAirtimeUs(kAckPsduLength) + kSifsUs;
  else total += IfsAfter(aPsduLength);
  return SuperframeTiming::NextBackoffBoundaryUs(total);
}

SlottedCsmaTransmitter::SlottedCsmaTransmitter(Scheduler& aScheduler, phy::Radio& aRadio, Rng aRng,
                                               SlottedCsmaObserver& aObserver)
    : mScheduler(aScheduler),
      mRadio(aRadio),
      mRng(aRng),
      mObserver(aObserver),
      mTimer(aScheduler, &Timer::Member<SlottedCsmaTransmitter, &SlottedCsmaTransmitter::HandleTimer>, this) {}

Error SlottedCsmaTransmitter::Send(const SuperframeSync& aSync, const uint8_t* aPsdu, uint8_t aLength,
                                   bool aAckRequest) {
  if (!aSync.valid || mActive) return Error::kInvalidState;
  if (aLength == 0 || aLength > phy::kMaxPsduLength) return Error::kInvalidArgs;
  if (aSync.CapStartOffsetUs() + CapTransactionUs(aLength, aAckRequest) > aSync.CapEndOffsetUs()) {
    return Error::kInvalidArgs;  // Would never fit: a GTS or a larger SO is needed.
  }
  mSync = aSync;
  for (uint8_t i = 0; i < aLength; ++i) mPsdu[i] = aPsdu[i];
  mLength = aLength;
  mAckRequest = aAckRequest;
  mActive = true;
  ++mCounters.attempts;
  mCsma.Start(mMinBe, mMaxBe, mMaxBackoffs, mSync.battLifeExt);
  BeginBackoff();
  return Error::kNone;
}

// Step (2) from the next CAP boundary: the first boundary at or after now,
// or the next CAP's first boundary when now is outside a CAP.
void SlottedCsmaTransmitter::BeginBackoff() {
  mRemainingBackoffs = mCsma.DrawBackoffPeriods(mRng);
  const TimeUs now = mScheduler.Now();
  const TimeUs start = mSync.SuperframeStartAt(now);
  const TimeUs offset = now - start;
  TimeUs boundary;
  if (now < start || offset <= mSync.CapStartOffsetUs()) {
    boundary = start + mSync.CapStartOffsetUs();
  } else {
    const TimeUs b = SuperframeTiming::NextBackoffBoundaryUs(offset);
    boundary = b < mSync.CapEndOffsetUs() ? start + b
                                          : start + mSync.timing.BeaconIntervalUs() + mSync.CapStartOffsetUs();
  }
  CountDownFrom(boundary);
}

// The countdown runs only inside the CAP: periods left over at the CAP end
// resume at the next CAP's start (7.5.1.4).
void SlottedCsmaTransmitter::CountDownFrom(TimeUs aBoundary) {
  TimeUs boundary = aBoundary;
  for (;;) {
    const TimeUs start = mSync.SuperframeStartAt(boundary);
    const TimeUs capEnd = start + mSync.CapEndOffsetUs();
    const uint32_t left = capEnd > boundary ? static_cast<uint32_t>((capEnd - boundary) / kUnitBackoffUs) : 0;
    if (mRemainingBackoffs < left) {
      mNextBoundary = boundary + static_cast<TimeUs>(mRemainingBackoffs) * kUnitBackoffUs;
      break;
    }
    mRemainingBackoffs -= left;
    ++mCounters.deferredToNextCap;
    boundary = start + mSync.timing.BeaconIntervalUs() + mSync.CapStartOffsetUs();
  }
  mStep = Step::kCountdown;
  mTimer.StartAt(mNextBoundary);
}

// After the countdown: proceed only if two CCAs, the frame, its ACK and
// the IFS end before the CAP does (and, with battery life extension,
// within macBattLifeExtPeriods of the CAP start); otherwise wait for the
// next CAP and draw a further backoff.
void SlottedCsmaTransmitter::EvaluateAt(TimeUs aBoundary) {
  const TimeUs start = mSync.SuperframeStartAt(aBoundary);
  const TimeUs offset = aBoundary - start;
  const bool fits = offset + CapTransactionUs(mLength, mAckRequest) <= mSync.CapEndOffsetUs();
  const bool inBle = !mSync.battLifeExt ||
                     offset <= mSync.CapStartOffsetUs() + static_cast<TimeUs>(kBattLifeExtPeriods) * kUnitBackoffUs;
  if (!fits || !inBle) {
    ++mCounters.deferredToNextCap;
    mRemainingBackoffs = mCsma.DrawBackoffPeriods(mRng);
    CountDownFrom(start + mSync.timing.BeaconIntervalUs() + mSync.CapStartOffsetUs());
    return;
  }
  mStep = Step::kCca;
  ++mCounters.ccas;
  if (mRadio.Cca() != Error::kNone) HandleCcaDone(false);  // A busy radio counts as a busy channel.
}

void SlottedCsmaTransmitter::HandleTimer() {
  switch (mStep) {
    case Step::kCountdown:
      EvaluateAt(mNextBoundary);
      break;
    case Step::kCca:  // Second CCA, one backoff period after the first.
      ++mCounters.ccas;
      if (mRadio.Cca() != Error::kNone) HandleCcaDone(false);
      break;
    case Step::kTransmit:
      if (mRadio.Transmit(mPsdu, mLength) != Error::kNone) Finish(Status::kChannelAccessFailure, 0);
      break;
    case Step::kIdle:
      break;
  }
}

void SlottedCsmaTransmitter::HandleCcaDone(bool aClear) {
  if (!mActive || mStep != Step::kCca) return;
  mNextBoundary += kUnitBackoffUs;
  if (!aClear) {
    ++mCounters.busy;
    if (mCsma.HandleBusy()) {
      Finish(Status::kChannelAccessFailure, 0);
      return;
    }
    mRemainingBackoffs = mCsma.DrawBackoffPeriods(mRng);
    CountDownFrom(mNextBoundary);
    return;
  }
  if (mCsma.HandleClear()) {
    // The SHR starts on the boundary: the radio adds aTurnaroundTime.
    mStep = Step::kTransmit;
    mTimer.StartAt(mNextBoundary - phy::kTurnaroundUs);
  } else {
    mTimer.StartAt(mNextBoundary);
  }
}

void SlottedCsmaTransmitter::HandleTxDone(Error aStatus, TimeUs aSfdTime) {
  if (!mActive || mStep != Step::kTransmit) return;
  if (aStatus == Error::kNone) ++mCounters.sent;
  // An aborted transmission (radio put to sleep) reports as an access failure.
  Finish(aStatus == Error::kNone ? Status::kSuccess : Status::kChannelAccessFailure, aSfdTime);
}

void SlottedCsmaTransmitter::Cancel() {
  mTimer.Stop();
  mActive = false;
  mStep = Step::kIdle;
}

void SlottedCsmaTransmitter::Finish(Status aStatus, TimeUs aSfdTime) {
  mTimer.Stop();
  mActive = false;
  mStep = Step::kIdle;
  if (aStatus == Status::kChannelAccessFailure) ++mCounters.accessFailures;
  mObserver.HandleSlottedTxDone(aStatus, aSfdTime);
}

}  // namespace bsn::mac
