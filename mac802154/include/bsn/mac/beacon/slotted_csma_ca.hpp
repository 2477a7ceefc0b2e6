// Slotted CSMA-CA in the CAP of a beacon-enabled PAN (802.15.4-2006
// 7.5.1.4, Figure 68 right-hand branch): NB, CW and BE bookkeeping, backoff
// periods aligned to the beacon, the countdown paused over the inactive
// part and the CFP, and the rule that two CCAs, the frame, its ACK and the
// IFS must fit before the CAP ends.
//
// SlottedCsmaCa holds the rules (no time source); SlottedCsmaTransmitter
// drives a Radio with them for one frame at a time.
#pragma once

#include <cstdint>

#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/mac/mac_status.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

constexpr uint8_t kSlottedContentionWindow = 2;  // CW0 = 2 (7.5.1.4)

class SlottedCsmaCa {
 public:
  // Step (1): NB = 0, CW = 2, BE = macMinBE, or min(2, macMinBE) with
  // battery life extension.
  void Start(uint8_t aMinBe, uint8_t aMaxBe, uint8_t aMaxBackoffs, bool aBattLifeExt);
  // Step (2): random(2^BE - 1) backoff periods.
  uint32_t DrawBackoffPeriods(Rng& aRng) const { return aRng.Uniform(1u << mBe); }
  // Step (5), channel idle: CW = CW - 1; true when CW reached 0 (transmit
  // on the next boundary).
  bool HandleClear() { return --mCw == 0; }
  // Step (4), channel busy: CW = 2, NB + 1, BE = min(BE + 1, macMaxBE);
  // true when NB > macMaxCSMABackoffs (CHANNEL_ACCESS_FAILURE).
  bool HandleBusy();

  uint8_t Nb() const { return mNb; }
  uint8_t Be() const { return mBe; }
  uint8_t Cw() const { return mCw; }

 private:
  uint8_t mNb = 0;
  uint8_t mCw = kSlottedContentionWindow;
  uint8_t mBe = 3;
  uint8_t mMaxBe = 5;
  uint8_t mMaxBackoffs = 4;
};

// Where a device is in the beacon schedule. beaconStart is the start of the
// SHR of a received beacon (scheduler time); later superframes follow at
// exact beacon intervals.
struct SuperframeSync {
  bool valid = false;
  TimeUs beaconStart = 0;
  TimeUs beaconAirtimeUs = 0;  // SHR + PHR + PSDU of that beacon
  SuperframeTiming timing;
  uint8_t finalCapSlot = 15;
  bool battLifeExt = false;

  // Start of the superframe containing (or, before the first, following) aTime.
  TimeUs SuperframeStartAt(TimeUs aTime) const;
  // First backoff boundary of the CAP: after the beacon and its IFS.
  TimeUs CapStartOffsetUs() const;
  TimeUs CapEndOffsetUs() const { return timing.CapEndUs(finalCapSlot); }
};

// Length of a CAP transaction from the first CCA: two CCA backoff periods,
// the frame, its ACK (turnaround + 11 octets) when requested and the IFS
// (SIFS up to aMaxSIFSFrameSize octets, LIFS above), rounded up to whole
// backoff periods (7.5.1.4 "must fit before the end of the CAP").
TimeUs CapTransactionUs(uint8_t aPsduLength, bool aAckRequest);

class SlottedCsmaObserver {
 protected:
  ~SlottedCsmaObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // kSuccess: the frame was sent (aSfdTime: its SFD); kChannelAccessFailure.
  virtual void HandleSlottedTxDone(Status aStatus, TimeUs aSfdTime) = 0;
};

struct SlottedCsmaCounters {
  uint32_t attempts = 0;
  uint32_t ccas = 0;
  uint32_t busy = 0;
  uint32_t deferredToNextCap = 0;  // Transaction did not fit, or the countdown paused at the CAP end
  uint32_t accessFailures = 0;
  uint32_t sent = 0;
};

class SlottedCsmaTransmitter {
 public:
  SlottedCsmaTransmitter(Scheduler& aScheduler, phy::Radio& aRadio, Rng aRng, SlottedCsmaObserver& aObserver);

  void SetParameters(uint8_t aMinBe, uint8_t aMaxBe, uint8_t aMaxBackoffs) {
    mMinBe = aMinBe;
    mMaxBe = aMaxBe;
    mMaxBackoffs = aMaxBackoffs;
  }
  // Sends aPsdu (FCS included) in the CAP of aSync's superframes. aAckRequest
  // only sizes the transaction (the ACK wait is the owner's). kInvalidState:
  // no sync or a frame in progress. kInvalidArgs: a length of 0 or over 127,
  // or a transaction longer than the whole CAP.
  [[nodiscard]] Error Send(const SuperframeSync& aSync, const uint8_t* aPsdu, uint8_t aLength, bool aAckRequest);
  bool IsBusy() const { return mActive; }
  // Between the first CCA and the end of the frame the radio is this
  // transmitter's (its owner sends nothing else then).
  bool OwnsRadio() const { return mStep == Step::kCca || mStep == Step::kTransmit; }
  // Abandons the frame without a callback (reset, beacon tracking lost).
  void Cancel();
  // New beacon information (tracking); applies to later boundaries.
  void UpdateSync(const SuperframeSync& aSync) { mSync = aSync; }

  // Forwarded by the radio's owner.
  void HandleCcaDone(bool aClear);
  void HandleTxDone(Error aStatus, TimeUs aSfdTime);

  const SlottedCsmaCounters& Counters() const { return mCounters; }

 private:
  void BeginBackoff();
  void CountDownFrom(TimeUs aBoundary);
  void EvaluateAt(TimeUs aBoundary);
  void HandleTimer();
  void Finish(Status aStatus, TimeUs aSfdTime);

  enum class Step : uint8_t { kIdle, kCountdown, kCca, kTransmit };

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  Rng mRng;
  SlottedCsmaObserver& mObserver;
  SlottedCsmaCa mCsma;
  SuperframeSync mSync;
  Timer mTimer;
  uint8_t mPsdu[phy::kMaxPsduLength] = {};
  uint8_t mLength = 0;
  bool mAckRequest = false;
  bool mActive = false;
  Step mStep = Step::kIdle;
  uint32_t mRemainingBackoffs = 0;
  TimeUs mNextBoundary = 0;
  uint8_t mMinBe = 3;
  uint8_t mMaxBe = 5;
  uint8_t mMaxBackoffs = 4;
  SlottedCsmaCounters mCounters;
};

}  // namespace bsn::mac
