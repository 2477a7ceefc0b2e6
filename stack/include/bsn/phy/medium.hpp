// The simulated radio medium (host only): every transmission occupies its
// channel for its airtime; each receiver tracks the SINR of the frame it is
// locked on as other signals come and go, and bit errors are sampled per
// chunk of constant SINR from the Annex E O-QPSK BER, up to the first one,
// which is flipped in the copy of the PSDU it delivers, so the FCS check
// fails (bits after it are not drawn: the frame is lost either way).
// Rules (detection, capture, half duplex, adjacent-channel rejection) are
// listed in docs/channel-model.md.
//
// Ownership: SimRadio and WifiInterferer objects register themselves with a
// Medium at construction and unregister at destruction; the Medium never
// owns them. Everything runs in scheduler context (one thread).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "bsn/phy/phy_constants.hpp"
#include "bsn/phy/propagation.hpp"
#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::phy {

class SimRadio;

// Rejection of an 802.15.4 signal on another channel, by channel spacing.
// 802.15.4-2006 6.5.3.4 requires >= 0 dB at +-5 MHz and >= 30 dB at
// +-10 MHz; the defaults are typical datasheet figures above those minima.
struct ChannelRejection {
  double adjacentDb = 30.0;   // +-5 MHz (one channel away)
  double alternateDb = 45.0;  // +-10 MHz
  double farDb = 55.0;        // >= 15 MHz
  // Attenuation (dB) of a signal on aTxChannel seen on aRxChannel; 0 co-channel.
  double For(uint8_t aTxChannel, uint8_t aRxChannel) const {
    const int spacing = aTxChannel > aRxChannel ? aTxChannel - aRxChannel : aRxChannel - aTxChannel;
    return spacing == 0 ? 0.0 : spacing == 1 ? adjacentDb : spacing == 2 ? alternateDb : farDb;
  }
  // The standard's minimum figures (worst compliant receiver).
  static ChannelRejection StandardMinimum() { return ChannelRejection{0.0, 30.0, 30.0}; }
};

struct MediumConfig {
  ChannelRejection rejection;
};

// One signal on the air, as the trace hook sees it.
struct TxTrace {
  uint32_t signalId;      // Unique per run, increasing.
  uint32_t node;          // Transmitting node (radio or interferer).
  bool isFrame;           // 802.15.4 frame (false: interference burst).
  uint8_t channel;        // 802.15.4 channel (frames only).
  double centreMhz;
  double bandwidthMhz;
  double powerDbm;        // Transmit power.
  TimeUs start;           // SHR start (frames) or burst start.
  TimeUs end;             // Planned end.
  const uint8_t* psdu;    // Frames only; valid during the call.
  uint8_t length;
};

// What happened at one receiver for one frame on its channel.
enum class RxOutcome : uint8_t {
  kDelivered,         // Handed to the radio (possibly with bit errors; see bitErrors).
  kBelowSensitivity,  // Received power under the radio's sensitivity.
  kShrNotDetected,    // Power above sensitivity but SINR over the SHR too low.
  kReceiverBusy,      // Already locked on another frame (capture by the first).
  kHalfDuplex,        // The receiver was transmitting.
  kReceiverOff,       // Receiver off (sleeping).
  kAborted,           // Receiver left receive mode (sleep, channel change, transmit) mid-frame.
  kTruncated,         // The transmitter stopped mid-frame.
};

const char* RxOutcomeToString(RxOutcome aOutcome);

struct RxTrace {
  uint32_t signalId;
  uint32_t txNode;
  uint32_t rxNode;
  RxOutcome outcome;
  TimeUs time;           // Decision time: SHR start (not locked) or frame end.
  double rxPowerDbm;     // Signal power at the receiver.
  double sinrDb;         // SINR over the SHR (at lock time).
  double minSinrDb;      // Lowest chunk SINR over the PSDU (delivered frames).
  uint16_t bitErrors;    // Bits flipped in the delivered PSDU: 0, or 1 (the first error; + 1 for an injected frame error).
  int8_t rssiDbm;        // As reported to the radio (delivered frames).
  uint8_t lqi;
};

class MediumObserver {
 public:
  virtual ~MediumObserver() = default;
  virtual void HandleTxStart(const TxTrace& aTx) { (void)aTx; }
  // aAborted: the transmitter stopped before the planned end.
  virtual void HandleTxEnd(const TxTrace& aTx, bool aAborted) { (void)aTx, (void)aAborted; }
  virtual void HandleRxOutcome(const RxTrace& aRx) { (void)aRx; }
  // false: HandleRxOutcome is never needed. Every receiver of every frame
  // has an outcome, so when no observer wants them the Medium builds no
  // RxTrace at all (a tenth of a busy run). Read once, by AddObserver.
  virtual bool ObservesRxOutcomes() const { return true; }
};

// Totals since construction.
struct MediumCounters {
  uint64_t framesSent = 0;
  uint64_t bursts = 0;             // Interference bursts.
  uint64_t delivered = 0;          // Frames handed to a radio.
  uint64_t deliveredCorrupt = 0;   // ...of which had at least one bit error.
  uint64_t bitErrors = 0;          // Sum of RxTrace::bitErrors.
  uint64_t missed[8] = {};         // Indexed by RxOutcome (kDelivered unused).
  uint64_t injectedFrameErrors = 0;  // Frames corrupted by the frame error rate.
};

class Medium {
 public:
  // aSeed drives bit errors and the default model's shadowing.
  Medium(Scheduler& aScheduler, uint64_t aSeed, const MediumConfig& aConfig = {});
  ~Medium();
  Medium(const Medium&) = delete;
  Medium& operator=(const Medium&) = delete;

  Scheduler& GetScheduler() const { return mScheduler; }
  uint64_t Seed() const { return mSeed; }

  // Replaces the propagation model (default: log-distance, n = 3,
  // sigma = 4 dB, shadowing seeded from the Medium's seed).
  void SetPropagationModel(std::unique_ptr<PropagationModel> aModel);
  const PropagationModel& GetPropagationModel() const { return *mModel; }
  // Fixes the path loss of one link (both directions), overriding the model.
  void SetLinkPathLoss(uint32_t aNodeA, uint32_t aNodeB, double aLossDb);
  void ClearLinkPathLoss(uint32_t aNodeA, uint32_t aNodeB);
  // Random frame loss independent of SINR (benchmarks, fault tests): a frame
  // that would be delivered is, with this probability, delivered with one bit
  // flipped, so the receiver's FCS check drops it (an ACK is never sent for
  // it). Drawn from its own stream of the Medium's seed; 0 (the default)
  // draws nothing, so runs without it are unchanged. A per-link rate (both
  // directions) overrides the default.
  void SetFrameErrorRate(double aProbability) { mFrameErrorRate = aProbability; }
  void SetLinkFrameErrorRate(uint32_t aNodeA, uint32_t aNodeB, double aProbability);
  double FrameErrorRate(uint32_t aTx, uint32_t aRx) const;
  // Path loss now in use between two registered nodes at a channel's centre.
  double PathLossDb(uint32_t aNodeA, uint32_t aNodeB, uint8_t aChannel) const;

  void AddObserver(MediumObserver* aObserver);
  void RemoveObserver(MediumObserver* aObserver);

  const MediumCounters& Counters() const { return mCounters; }
  const MediumConfig& Config() const { return mConfig; }

  // ---- Used by SimRadio and WifiInterferer (not by protocol code). ----

  // A node is anything with a position: a radio (aRadio set) or an
  // interference source (aRadio null). Returns the node id.
  uint32_t RegisterNode(SimRadio* aRadio, const Position& aPosition);
  void UnregisterNode(uint32_t aNode);
  void SetNodePosition(uint32_t aNode, const Position& aPosition);
  const Position& NodePosition(uint32_t aNode) const;

  // Puts a frame on the air now (SHR start); returns its signal id.
  uint32_t StartFrame(uint32_t aNode, uint8_t aChannel, double aPowerDbm, const uint8_t* aPsdu,
                      uint8_t aLength);
  // Puts a non-802.15.4 burst on the air now until aEnd.
  uint32_t StartBurst(uint32_t aNode, double aCentreMhz, double aBandwidthMhz, double aPowerDbm,
                      TimeUs aEnd);
  // Takes a signal off the air now; a frame ended before its planned end is
  // truncated at every receiver locked on it.
  void EndSignal(uint32_t aSignalId);

  // A radio stopped receiving (sleep, channel change, transmit): drop its
  // reception in progress, if any.
  void AbortReception(uint32_t aNode);
  // A radio changed channel: recompute what it hears.
  void NodeChanged(uint32_t aNode);
  // Energy (mW) on the radio's channel now from every signal but its own.
  double EnergyMw(uint32_t aNode) const;

  // Energy measurement window for CCA / ED: mean and peak of (energy +
  // noise) between Begin and Read.
  void BeginEnergyMeasurement(uint32_t aNode);
  void ReadEnergyMeasurement(uint32_t aNode, double& aMeanMw, double& aPeakMw);
  void EndEnergyMeasurement(uint32_t aNode);
  // MwToDbm through the Medium's memo (the same result): a CCA's mean
  // energy is one of a few sums while one frame is on the air.
  double ToDbm(double aMw);

 private:
  struct Signal;
  struct Reception;
  struct NodeSlot;
  struct LossEntry;
  struct Memo;

  // Brings every receiver (CloseChunk: one) up to aNow before its signal
  // set changes: bit errors for the chunk just ended, energy integral.
  void CloseChunks(TimeUs aNow);
  void CloseChunk(NodeSlot& aSlot, TimeUs aNow);
  // Recomputes every signal's power at every radio (a position, channel or
  // path loss changed), and the sums.
  void RefreshPowers();
  // The sums again from the stored powers (a signal left the air).
  void SumStoredPowers();
  void AddSignalPowers(const Signal& aSignal);
  double* PowerRow(size_t aSignalIndex) { return &mSignalPowers[aSignalIndex * mPowerStride]; }
  void EnsurePowerStride();
  double SignalPowerAtMw(const Signal& aSignal, const NodeSlot& aSlot, uint32_t aNode) const;
  double SignalPowerAtMwSlow(const Signal& aSignal, const NodeSlot& aSlot, uint32_t aNode) const;
  double LossDbCached(uint32_t aTx, uint32_t aRx, uint8_t aChannel) const;
  double LossDbSlow(uint32_t aTx, uint32_t aRx, uint8_t aChannel) const;
  // Called right after AddSignalPowers(aSignal).
  void TryLock(uint32_t aNode, const Signal& aSignal);
  void ApplyBitErrors(Reception& aRx, TimeUs aFrom, TimeUs aTo, double aSinr);
  // Counts an outcome (every one) and hands its trace to the observers
  // that want one (only then is it built: see ObservesRxOutcomes).
  void CountRx(RxOutcome aOutcome, uint16_t aBitErrors);
  void EmitRx(const RxTrace& aTrace);
  bool TracesRx() const { return !mRxObservers.empty(); }
  // The outcome of a locked reception (delivered, truncated, aborted).
  void EmitEndOfReception(const Reception& aRx, uint32_t aNode, RxOutcome aOutcome, TimeUs aNow);
  void FillTrace(const Signal& aSignal, TxTrace& aTrace) const;
  Signal* FindSignal(uint32_t aSignalId);

  Scheduler& mScheduler;
  uint64_t mSeed;
  MediumConfig mConfig;
  std::unique_ptr<PropagationModel> mModel;
  std::unique_ptr<Memo> mMemo;
  Rng mErrorRng;
  std::vector<NodeSlot> mNodes;
  std::vector<Signal> mSignals;  // On the air now.
  // Row i: mSignals[i]'s power (mW) at each node (0 where it does not
  // count), stored when it starts so that a signal's end re-sums them
  // instead of recomputing every link; mPowerStride >= mNodes.size()
  // (EnsurePowerStride widens it).
  std::vector<double> mSignalPowers;
  size_t mPowerStride = 64;
  std::vector<MediumObserver*> mObservers;
  std::vector<MediumObserver*> mRxObservers;  // those of mObservers that want RxTraces
  struct Override {
    uint64_t key;
    double lossDb;
  };
  std::vector<Override> mOverrides;
  struct FerOverride {
    uint64_t key;
    double probability;
  };
  std::vector<FerOverride> mFerOverrides;
  double mFrameErrorRate = 0.0;
  Rng mFerRng;
  mutable std::vector<LossEntry> mLossCache;  // mNodes.size()^2, lazily filled
  mutable size_t mLossCacheStride = 0;
  std::vector<uint32_t> mDeliverList;
  uint32_t mNextSignalId = 1;
  MediumCounters mCounters;
};

}  // namespace bsn::phy
