// The simulated Medium: signals on the air, per-receiver SINR tracking in
// chunks of constant SINR, bit-error sampling, capture, half duplex.
// Receive path per frame: StartFrame -> TryLock at every radio on the
// channel -> CloseChunks at every change of the signal set (bit errors
// sampled for the chunk) -> EndSignal -> DeliverFrame.
#include "bsn/phy/medium.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "bsn/phy/error_model.hpp"
#include "bsn/phy/lqi_mapping.hpp"
#include "bsn/phy/raw_frame.hpp"
#include "db_memo.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/phy/wifi_interferer.hpp"

namespace bsn::phy {

namespace {
constexpr TimeUs kBitUs = kByteUs / 8;  // 4 µs at 250 kbit/s
constexpr uint64_t kErrorStream = 0xb17e5u;
constexpr uint64_t kFrameErrorStream = 0xfe12u;

int8_t ClampDbmToInt8(double aDbm) {
  if (!(aDbm > -128.0)) return -128;
  if (aDbm > 127.0) return 127;
  // std::lround without the libm call: half away from zero, exact here.
  const int whole = static_cast<int>(aDbm);
  const double rest = aDbm - whole;
  return static_cast<int8_t>(rest >= 0.5 ? whole + 1 : (rest <= -0.5 ? whole - 1 : whole));
}

// Index of the first PSDU bit whose 4 µs slot starts at or after aTime.
int32_t FirstBitAtOrAfter(TimeUs aTime, TimeUs aPsduStart, int32_t aBits) {
  const TimeUs offset = aTime - aPsduStart;
  if (offset <= 0) return 0;
  const TimeUs bit = (offset + kBitUs - 1) / kBitUs;
  return bit > aBits ? aBits : static_cast<int32_t>(bit);
}
}  // namespace

struct Medium::Signal {
  uint32_t id;
  uint32_t node;
  bool isFrame;
  uint8_t channel;
  double centreMhz;
  double bandwidthMhz;
  double powerDbm;
  TimeUs start;
  TimeUs end;
  bool fcsValid;  // of the PSDU as sent: a receiver without bit errors reports the same
  uint8_t length;
  uint8_t psdu[kMaxPsduLength];
};

struct Medium::Reception {
  bool active = false;
  uint32_t signalId = 0;
  uint32_t txNode = 0;
  double signalMw = 0.0;
  double interferenceMw = 0.0;  // every other signal on the air at this receiver
  double rxPowerDbm = 0.0;
  double shrSinrDb = 0.0;
  // Lowest chunk SINR so far, linear: RxTrace::minSinrDb is its dB value,
  // converted only for a trace (dB is monotonic in the ratio).
  double minSinr = 0.0;
  TimeUs chunkStart = 0;
  TimeUs psduStart = 0;
  TimeUs sfdTime = 0;
  int32_t bits = 0;
  uint16_t bitErrors = 0;
  bool txFcsValid = false;  // Signal::fcsValid of the frame locked on
  int8_t rssiDbm = 0;
  uint8_t lqi = 0;
  uint8_t channel = 0;
  uint8_t length = 0;
  // The PSDU bits flipped so far (bitErrors of them: the first bit error,
  // then an injected frame error); the frame's octets stay in its Signal
  // and are copied once per delivery, not per receiver that locks on.
  int32_t flippedBits[2] = {};
};

struct Medium::NodeSlot {
  bool used = false;
  SimRadio* radio = nullptr;
  Position position;
  double totalMw = 0.0;  // energy from every signal on the air except its own
  // Set by AddSignalPowers for the signal just started: its power here and
  // totalMw before it (the other signals' sum, in the same order).
  double addedMw = 0.0;
  double othersMw = 0.0;
  Reception rx;
  bool measuring = false;
  TimeUs measureStart = 0;
  TimeUs lastChange = 0;
  double energyIntegral = 0.0;  // mW * µs
  double peakMw = 0.0;
};

namespace {
// A chunk's BER and log(1 - BER), the log-probability that one bit is
// received correctly (what the geometric draw of the first error needs).
struct BerTerms {
  double ber;
  double logKeep;  // 0 where ber is 0 (then nothing is drawn)
};
BerTerms ComputeBerTerms(double aSinr) {
  const double ber = OqpskBitErrorRate(aSinr);
  return BerTerms{ber, ber > 0.0 ? std::log1p(-ber) : 0.0};
}
}  // namespace

// Conversions on the receive path, memoised (db_memo.hpp). The BER memo
// pays off under collisions: the same pair of links overlapping at the same
// receiver gives the same SINR every time.
struct Medium::Memo {
  DbMemo<DbmToMw> dbmToMw;
  DbMemo<MwToDbm> mwToDbm;
  DbMemo<RatioToDb> ratioToDb;
  DbMemo<ComputeBerTerms, 2048> ber;
};

struct Medium::LossEntry {
  uint8_t channel = 0;  // 0: not computed
  double lossDb = 0.0;
  // The last frame power received over this link (SignalPowerAtMw), for
  // the transmit power and receive channel it was computed with: with fixed
  // positions every frame of a link arrives at the same power.
  bool hasPower = false;
  uint8_t powerRxChannel = 0;
  double powerTxDbm = 0.0;
  double powerMw = 0.0;
};

const char* RxOutcomeToString(RxOutcome aOutcome) {
  switch (aOutcome) {
    case RxOutcome::kDelivered:
      return "delivered";
    case RxOutcome::kBelowSensitivity:
      return "below_sensitivity";
    case RxOutcome::kShrNotDetected:
      return "shr_not_detected";
    case RxOutcome::kReceiverBusy:
      return "receiver_busy";
    case RxOutcome::kHalfDuplex:
      return "half_duplex";
    case RxOutcome::kReceiverOff:
      return "receiver_off";
    case RxOutcome::kAborted:
      return "aborted";
    case RxOutcome::kTruncated:
      return "truncated";
  }
  return "unknown";
}

Medium::Medium(Scheduler& aScheduler, uint64_t aSeed, const MediumConfig& aConfig)
    : mScheduler(aScheduler),
      mSeed(aSeed),
      mConfig(aConfig),
      mModel(std::make_unique<LogDistanceModel>(LogDistanceParams{}, aSeed)),
      mMemo(std::make_unique<Memo>()),
      mErrorRng(aSeed, kErrorStream),
      mFerRng(aSeed, kFrameErrorStream) {
  mNodes.reserve(64);
  mSignals.reserve(16);
  mSignalPowers.reserve(16 * mPowerStride);
  mDeliverList.reserve(64);
}

Medium::~Medium() = default;

void Medium::SetPropagationModel(std::unique_ptr<PropagationModel> aModel) {
  if (!aModel) return;
  CloseChunks(mScheduler.Now());
  mModel = std::move(aModel);
  for (LossEntry& entry : mLossCache) entry.channel = 0;
  RefreshPowers();
}

void Medium::SetLinkPathLoss(uint32_t aNodeA, uint32_t aNodeB, double aLossDb) {
  CloseChunks(mScheduler.Now());
  const uint64_t key = LinkKey(aNodeA, aNodeB);
  bool found = false;
  for (Override& entry : mOverrides) {
    if (entry.key == key) {
      entry.lossDb = aLossDb;
      found = true;
    }
  }
  if (!found) mOverrides.push_back(Override{key, aLossDb});
  RefreshPowers();
}

void Medium::SetLinkFrameErrorRate(uint32_t aNodeA, uint32_t aNodeB, double aProbability) {
  const uint64_t key = LinkKey(aNodeA, aNodeB);
  for (FerOverride& entry : mFerOverrides) {
    if (entry.key == key) {
      entry.probability = aProbability;
      return;
    }
  }
  mFerOverrides.push_back(FerOverride{key, aProbability});
}

double Medium::FrameErrorRate(uint32_t aTx, uint32_t aRx) const {
  if (!mFerOverrides.empty()) {
    const uint64_t key = LinkKey(aTx, aRx);
    for (const FerOverride& entry : mFerOverrides) {
      if (entry.key == key) return entry.probability;
    }
  }
  return mFrameErrorRate;
}

void Medium::ClearLinkPathLoss(uint32_t aNodeA, uint32_t aNodeB) {
  CloseChunks(mScheduler.Now());
  const uint64_t key = LinkKey(aNodeA, aNodeB);
  mOverrides.erase(std::remove_if(mOverrides.begin(), mOverrides.end(),
                                  [key](const Override& aEntry) { return aEntry.key == key; }),
                   mOverrides.end());
  RefreshPowers();
}

double Medium::PathLossDb(uint32_t aNodeA, uint32_t aNodeB, uint8_t aChannel) const {
  return LossDbCached(aNodeA, aNodeB, aChannel);
}

double Medium::LossDbCached(uint32_t aTx, uint32_t aRx, uint8_t aChannel) const {
  // Fast path (small enough to inline): no overrides and a cached entry.
  if (mOverrides.empty() && mLossCacheStride == mNodes.size()) {
    const LossEntry& entry = mLossCache[aTx * mLossCacheStride + aRx];
    if (entry.channel == aChannel) return entry.lossDb;
  }
  return LossDbSlow(aTx, aRx, aChannel);
}

double Medium::LossDbSlow(uint32_t aTx, uint32_t aRx, uint8_t aChannel) const {
  if (!mOverrides.empty()) {
    const uint64_t key = LinkKey(aTx, aRx);
    for (const Override& entry : mOverrides) {
      if (entry.key == key) return entry.lossDb;
    }
  }
  if (mLossCacheStride != mNodes.size()) {
    mLossCacheStride = mNodes.size();
    mLossCache.assign(mLossCacheStride * mLossCacheStride, LossEntry{});
  }
  LossEntry& entry = mLossCache[aTx * mLossCacheStride + aRx];
  if (entry.channel != aChannel) {
    entry.lossDb = mModel->PathLossDb(mNodes[aTx].position, mNodes[aRx].position, LinkKey(aTx, aRx),
                                      ChannelCentreMhz(aChannel));
    entry.channel = aChannel;
    entry.hasPower = false;  // computed from the old loss
  }
  return entry.lossDb;
}

void Medium::AddObserver(MediumObserver* aObserver) {
  if (aObserver != nullptr && std::find(mObservers.begin(), mObservers.end(), aObserver) == mObservers.end()) {
    mObservers.push_back(aObserver);
    if (aObserver->ObservesRxOutcomes()) mRxObservers.push_back(aObserver);
  }
}

void Medium::RemoveObserver(MediumObserver* aObserver) {
  mObservers.erase(std::remove(mObservers.begin(), mObservers.end(), aObserver), mObservers.end());
  mRxObservers.erase(std::remove(mRxObservers.begin(), mRxObservers.end(), aObserver), mRxObservers.end());
}

uint32_t Medium::RegisterNode(SimRadio* aRadio, const Position& aPosition) {
  // Node ids are never reused within a run, so traces stay unambiguous.
  NodeSlot slot;
  slot.used = true;
  slot.radio = aRadio;
  slot.position = aPosition;
  mNodes.push_back(slot);
  const uint32_t node = static_cast<uint32_t>(mNodes.size() - 1);
  EnsurePowerStride();
  // Signals already on the air reach it too (AddSignalPowers builds on totalMw).
  double total = 0.0;
  for (size_t i = 0; i < mSignals.size(); ++i) {
    const double power = aRadio != nullptr ? SignalPowerAtMw(mSignals[i], mNodes[node], node) : 0.0;
    PowerRow(i)[node] = power;
    total += power;
  }
  mNodes[node].totalMw = total;
  return node;
}

void Medium::EnsurePowerStride() {
  if (mPowerStride >= mNodes.size()) return;
  const size_t stride = std::max<size_t>(64, 2 * mNodes.size());
  std::vector<double> powers(mSignals.size() * stride, 0.0);
  for (size_t i = 0; i < mSignals.size(); ++i) {
    std::copy(mSignalPowers.begin() + static_cast<ptrdiff_t>(i * mPowerStride),
              mSignalPowers.begin() + static_cast<ptrdiff_t>((i + 1) * mPowerStride),
              powers.begin() + static_cast<ptrdiff_t>(i * stride));
  }
  mSignalPowers.swap(powers);
  mPowerStride = stride;
}

void Medium::UnregisterNode(uint32_t aNode) {
  if (aNode >= mNodes.size() || !mNodes[aNode].used) return;
  AbortReception(aNode);
  CloseChunks(mScheduler.Now());
  mNodes[aNode].used = false;
  mNodes[aNode].radio = nullptr;
  mNodes[aNode].measuring = false;
  RefreshPowers();
}

void Medium::SetNodePosition(uint32_t aNode, const Position& aPosition) {
  if (aNode >= mNodes.size()) return;
  CloseChunks(mScheduler.Now());
  mNodes[aNode].position = aPosition;
  if (mLossCacheStride == mNodes.size()) {
    for (size_t other = 0; other < mLossCacheStride; ++other) {
      mLossCache[aNode * mLossCacheStride + other].channel = 0;
      mLossCache[other * mLossCacheStride + aNode].channel = 0;
    }
  }
  RefreshPowers();
}

const Position& Medium::NodePosition(uint32_t aNode) const { return mNodes[aNode].position; }

double Medium::SignalPowerAtMw(const Signal& aSignal, const NodeSlot& aSlot, uint32_t aNode) const {
  if (aSignal.node == aNode || aSlot.radio == nullptr) return 0.0;
  // Fast path (small enough to inline): the link's cached frame power.
  if (aSignal.isFrame && mOverrides.empty() && mLossCacheStride == mNodes.size()) {
    const LossEntry& entry = mLossCache[aSignal.node * mLossCacheStride + aNode];
    if (entry.hasPower && entry.channel == aSignal.channel && entry.powerRxChannel == aSlot.radio->GetChannel() &&
        entry.powerTxDbm == aSignal.powerDbm) {
      return entry.powerMw;  // the same sum as SignalPowerAtMwSlow's, of the same terms
    }
  }
  return SignalPowerAtMwSlow(aSignal, aSlot, aNode);
}

double Medium::SignalPowerAtMwSlow(const Signal& aSignal, const NodeSlot& aSlot, uint32_t aNode) const {
  const uint8_t rxChannel = aSlot.radio->GetChannel();
  if (aSignal.isFrame) {
    const bool cacheable = mOverrides.empty() && mLossCacheStride == mNodes.size();
    LossEntry* entry = cacheable ? &mLossCache[aSignal.node * mLossCacheStride + aNode] : nullptr;
    const double lossDb = LossDbCached(aSignal.node, aNode, aSignal.channel);
    const double rejectionDb = mConfig.rejection.For(aSignal.channel, rxChannel);
    const double powerMw = mMemo->dbmToMw(aSignal.powerDbm - lossDb - rejectionDb);
    if (entry != nullptr) {  // still valid: the cache is resized only when not cacheable
      entry->hasPower = true;
      entry->powerRxChannel = rxChannel;
      entry->powerTxDbm = aSignal.powerDbm;
      entry->powerMw = powerMw;
    }
    return powerMw;
  }
  const double fraction = WifiInterferer::InBandFraction(aSignal.centreMhz, aSignal.bandwidthMhz, rxChannel);
  if (fraction <= 0.0) return 0.0;
  return mMemo->dbmToMw(aSignal.powerDbm - LossDbCached(aSignal.node, aNode, rxChannel)) * fraction;
}

void Medium::AddSignalPowers(const Signal& aSignal) {
  // The new signal is the last in mSignals, so adding its power to each sum
  // gives the same result, bit for bit, as RefreshPowers' sum in list order.
  mSignalPowers.resize(mSignals.size() * mPowerStride);
  double* row = PowerRow(mSignals.size() - 1);
  for (uint32_t node = 0; node < mNodes.size(); ++node) {
    NodeSlot& slot = mNodes[node];
    if (!slot.used || slot.radio == nullptr) {
      row[node] = 0.0;
      continue;
    }
    const double power = SignalPowerAtMw(aSignal, slot, node);
    row[node] = power;
    slot.addedMw = power;
    slot.othersMw = slot.totalMw;
    slot.totalMw += power;
    if (slot.rx.active) slot.rx.interferenceMw += power;
    if (slot.measuring) slot.peakMw = std::max(slot.peakMw, slot.totalMw + slot.radio->NoiseFloorMw());
  }
}

void Medium::RefreshPowers() {
  for (size_t i = 0; i < mSignals.size(); ++i) {
    double* row = PowerRow(i);
    for (uint32_t node = 0; node < mNodes.size(); ++node) {
      const NodeSlot& slot = mNodes[node];
      row[node] = slot.used && slot.radio != nullptr ? SignalPowerAtMw(mSignals[i], slot, node) : 0.0;
    }
  }
  SumStoredPowers();
}

void Medium::SumStoredPowers() {
  for (uint32_t node = 0; node < mNodes.size(); ++node) {
    NodeSlot& slot = mNodes[node];
    if (!slot.used || slot.radio == nullptr) continue;
    double total = 0.0;
    double interference = 0.0;
    for (size_t i = 0; i < mSignals.size(); ++i) {
      const double power = mSignalPowers[i * mPowerStride + node];
      total += power;
      if (!(slot.rx.active && mSignals[i].id == slot.rx.signalId)) interference += power;
    }
    slot.totalMw = total;
    slot.rx.interferenceMw = interference;
    if (slot.measuring) slot.peakMw = std::max(slot.peakMw, total + slot.radio->NoiseFloorMw());
  }
}

void Medium::CloseChunks(TimeUs aNow) {
  for (NodeSlot& slot : mNodes) {
    // Nothing to close at a radio neither receiving nor measuring energy.
    if (slot.rx.active || slot.measuring) CloseChunk(slot, aNow);
  }
}

void Medium::CloseChunk(NodeSlot& aSlot, TimeUs aNow) {
  if (!aSlot.used || aSlot.radio == nullptr) return;
  const double noiseMw = aSlot.radio->NoiseFloorMw();
  if (aSlot.measuring && aNow > aSlot.lastChange) {
    aSlot.energyIntegral += (aSlot.totalMw + noiseMw) * static_cast<double>(aNow - aSlot.lastChange);
    aSlot.lastChange = aNow;
  }
  Reception& rx = aSlot.rx;
  if (!rx.active || aNow <= rx.chunkStart) return;
  // After its first bit error a reception draws nothing more (ApplyBitErrors);
  // only a trace's lowest SINR still follows the chunks.
  if (rx.bitErrors > 0 && !TracesRx()) {
    rx.chunkStart = aNow;
    return;
  }
  const double sinr = rx.signalMw / (noiseMw + rx.interferenceMw);
  // Most chunks are clean: no new minimum and a BER of exactly 0
  // (OqpskBitErrorRate), so ApplyBitErrors would change nothing.
  if (!(sinr >= kOqpskErrorFreeSinr && sinr >= rx.minSinr)) ApplyBitErrors(rx, rx.chunkStart, aNow, sinr);
  rx.chunkStart = aNow;
}

void Medium::ApplyBitErrors(Reception& aRx, TimeUs aFrom, TimeUs aTo, double aSinr) {
  const int32_t first = FirstBitAtOrAfter(aFrom, aRx.psduStart, aRx.bits);
  const int32_t last = FirstBitAtOrAfter(aTo, aRx.psduStart, aRx.bits);
  if (last <= first) return;
  if (aSinr < aRx.minSinr) aRx.minSinr = aSinr;
  // One error is enough: CRC-16 detects every single-bit error, so the
  // frame is lost whatever its later bits; they are not drawn (a receiver
  // locked under a strong interferer would otherwise draw dozens).
  if (aRx.bitErrors > 0) return;
  // Independent errors with probability ber: the gap to the first one is
  // geometric (exact, one logarithm per chunk), drawn whenever ber > 0.
  double logUniform;
  double logKeep;
  if (aSinr >= kOqpskBerBoundMinSinr && aSinr <= kOqpskBerPositiveMaxSinr) {
    // ber > 0 here, so the draw is due; most such chunks are error-free,
    // which the bound shows without the 15-term sum: the first error is
    // past the chunk when -log(u) >= bits * -log(1 - ber), and
    // -log(1 - ber) <= ber / (1 - ber) <= bound / (1 - bound).
    logUniform = std::log(1.0 - mErrorRng.NextDouble());  // u in (0, 1]
    const double bound = OqpskBitErrorRateBound(aSinr);
    const double gapBound = static_cast<double>(last - first) * (bound / (1.0 - bound)) * (1.0 + 1e-9);
    if (-logUniform >= gapBound) return;
    logKeep = mMemo->ber(aSinr).logKeep;
  } else {
    const BerTerms terms = mMemo->ber(aSinr);
    if (!(terms.ber > 0.0)) return;
    logUniform = std::log(1.0 - mErrorRng.NextDouble());
    logKeep = terms.logKeep;
  }
  const double position = static_cast<double>(first) + std::floor(logUniform / logKeep);
  if (position >= static_cast<double>(last)) return;
  const int32_t bit = static_cast<int32_t>(position);
  aRx.flippedBits[aRx.bitErrors++] = bit;
}

void Medium::FillTrace(const Signal& aSignal, TxTrace& aTrace) const {
  aTrace.signalId = aSignal.id;
  aTrace.node = aSignal.node;
  aTrace.isFrame = aSignal.isFrame;
  aTrace.channel = aSignal.channel;
  aTrace.centreMhz = aSignal.centreMhz;
  aTrace.bandwidthMhz = aSignal.bandwidthMhz;
  aTrace.powerDbm = aSignal.powerDbm;
  aTrace.start = aSignal.start;
  aTrace.end = aSignal.end;
  aTrace.psdu = aSignal.isFrame ? aSignal.psdu : nullptr;
  aTrace.length = aSignal.length;
}

void Medium::CountRx(RxOutcome aOutcome, uint16_t aBitErrors) {
  if (aOutcome == RxOutcome::kDelivered) {
    ++mCounters.delivered;
    if (aBitErrors > 0) ++mCounters.deliveredCorrupt;
    mCounters.bitErrors += aBitErrors;
  } else {
    ++mCounters.missed[static_cast<size_t>(aOutcome)];
  }
}

void Medium::EmitRx(const RxTrace& aTrace) {
  for (MediumObserver* observer : mRxObservers) observer->HandleRxOutcome(aTrace);
}

void Medium::EmitEndOfReception(const Reception& aRx, uint32_t aNode, RxOutcome aOutcome, TimeUs aNow) {
  CountRx(aOutcome, aRx.bitErrors);
  if (!TracesRx()) return;
  RxTrace trace{};
  trace.signalId = aRx.signalId;
  trace.txNode = aRx.txNode;
  trace.rxNode = aNode;
  trace.outcome = aOutcome;
  trace.time = aNow;
  trace.rxPowerDbm = aRx.rxPowerDbm;
  trace.sinrDb = aRx.shrSinrDb;
  trace.minSinrDb = mMemo->ratioToDb(aRx.minSinr);
  trace.bitErrors = aRx.bitErrors;
  if (aOutcome == RxOutcome::kDelivered) {  // what the radio reports
    trace.rssiDbm = aRx.rssiDbm;
    trace.lqi = aRx.lqi;
  }
  EmitRx(trace);
}

Medium::Signal* Medium::FindSignal(uint32_t aSignalId) {
  for (Signal& signal : mSignals) {
    if (signal.id == aSignalId) return &signal;
  }
  return nullptr;
}

uint32_t Medium::StartFrame(uint32_t aNode, uint8_t aChannel, double aPowerDbm, const uint8_t* aPsdu,
                            uint8_t aLength) {
  const TimeUs now = mScheduler.Now();
  CloseChunks(now);
  Signal signal;
  signal.id = mNextSignalId++;
  signal.node = aNode;
  signal.isFrame = true;
  signal.channel = aChannel;
  signal.centreMhz = ChannelCentreMhz(aChannel);
  signal.bandwidthMhz = 2.0;
  signal.powerDbm = aPowerDbm;
  signal.start = now;
  signal.end = now + FrameAirtimeUs(aLength);
  signal.length = aLength;
  std::memcpy(signal.psdu, aPsdu, aLength);
  // The receivers' hardware FCS check (RxFcs), made once per frame rather
  // than at each receiver: most get it intact.
  signal.fcsValid = RawFrameFcsOk(aPsdu, aLength);
  mSignals.push_back(signal);
  ++mCounters.framesSent;

  TxTrace trace;
  FillTrace(mSignals.back(), trace);
  for (MediumObserver* observer : mObservers) observer->HandleTxStart(trace);

  const Signal& onAir = mSignals.back();
  AddSignalPowers(onAir);
  for (uint32_t node = 0; node < mNodes.size(); ++node) {
    const NodeSlot& slot = mNodes[node];
    if (node == aNode || !slot.used || slot.radio == nullptr) continue;
    if (slot.radio->GetChannel() != aChannel) continue;
    TryLock(node, onAir);
  }
  return signal.id;
}

void Medium::TryLock(uint32_t aNode, const Signal& aSignal) {
  NodeSlot& slot = mNodes[aNode];
  SimRadio& radio = *slot.radio;
  // aSignal was just added (AddSignalPowers): everything else is interference.
  const double signalMw = slot.addedMw;
  const double interferenceMw = slot.othersMw;
  const double noiseMw = radio.NoiseFloorMw();
  const double sinr = signalMw / (noiseMw + interferenceMw);

  // Decision order: what the radio is doing first, then whether the SHR is
  // heard at all (802.15.4-2006 6.9: one frame at a time, half duplex). The
  // dB values are only needed from the SHR test on (and for a trace).
  RxOutcome outcome;
  double rxPowerDbm = 0.0;
  double sinrDb = 0.0;
  if (radio.IsTransmitting()) {
    outcome = RxOutcome::kHalfDuplex;
  } else if (!radio.IsListening()) {
    outcome = RxOutcome::kReceiverOff;
  } else if (slot.rx.active) {
    outcome = RxOutcome::kReceiverBusy;  // capture: the first frame keeps the receiver
  } else if ((rxPowerDbm = mMemo->mwToDbm(signalMw)) < radio.Config().sensitivityDbm) {
    outcome = RxOutcome::kBelowSensitivity;
  } else if ((sinrDb = mMemo->ratioToDb(sinr)) < radio.Config().minShrSinrDb) {
    outcome = RxOutcome::kShrNotDetected;
  } else {
    Reception& rx = slot.rx;
    rx.active = true;
    rx.signalId = aSignal.id;
    rx.txNode = aSignal.node;
    rx.signalMw = signalMw;
    rx.interferenceMw = interferenceMw;
    rx.rxPowerDbm = rxPowerDbm;
    rx.shrSinrDb = sinrDb;
    rx.minSinr = sinr;
    rx.chunkStart = aSignal.start;
    rx.sfdTime = aSignal.start + kShrLength * kByteUs;
    rx.psduStart = aSignal.start + kShrPhrLength * kByteUs;
    rx.bits = 8 * aSignal.length;
    rx.bitErrors = 0;
    rx.txFcsValid = aSignal.fcsValid;
    // RSSI as a real receiver measures it over the SHR: all energy in band.
    rx.rssiDbm = ClampDbmToInt8(mMemo->mwToDbm(signalMw + interferenceMw + noiseMw));
    rx.lqi = LqiFromSinrDb(sinrDb);
    rx.channel = aSignal.channel;
    rx.length = aSignal.length;
    return;  // the outcome is traced when the frame ends
  }
  // Not locked: counted, and traced now (only what the decision saw).
  CountRx(outcome, 0);
  if (!TracesRx()) return;
  RxTrace trace{};
  trace.signalId = aSignal.id;
  trace.txNode = aSignal.node;
  trace.rxNode = aNode;
  trace.outcome = outcome;
  trace.time = mScheduler.Now();
  trace.rxPowerDbm = mMemo->mwToDbm(signalMw);
  trace.sinrDb = mMemo->ratioToDb(sinr);
  trace.minSinrDb = trace.sinrDb;
  EmitRx(trace);
}

uint32_t Medium::StartBurst(uint32_t aNode, double aCentreMhz, double aBandwidthMhz, double aPowerDbm,
                            TimeUs aEnd) {
  const TimeUs now = mScheduler.Now();
  CloseChunks(now);
  Signal signal;
  signal.id = mNextSignalId++;
  signal.node = aNode;
  signal.isFrame = false;
  signal.channel = 0;
  signal.centreMhz = aCentreMhz;
  signal.bandwidthMhz = aBandwidthMhz;
  signal.powerDbm = aPowerDbm;
  signal.start = now;
  signal.end = aEnd;
  signal.fcsValid = false;
  signal.length = 0;
  mSignals.push_back(signal);
  ++mCounters.bursts;
  TxTrace trace;
  FillTrace(mSignals.back(), trace);
  for (MediumObserver* observer : mObservers) observer->HandleTxStart(trace);
  AddSignalPowers(mSignals.back());
  return signal.id;
}

void Medium::EndSignal(uint32_t aSignalId) {
  Signal* found = FindSignal(aSignalId);
  if (found == nullptr) return;
  const TimeUs now = mScheduler.Now();
  CloseChunks(now);
  const Signal signal = *found;  // copy: the slot in mSignals is reused below
  const size_t index = static_cast<size_t>(found - mSignals.data());
  mSignals.erase(mSignals.begin() + static_cast<ptrdiff_t>(index));
  mSignalPowers.erase(mSignalPowers.begin() + static_cast<ptrdiff_t>(index * mPowerStride),
                      mSignalPowers.begin() + static_cast<ptrdiff_t>((index + 1) * mPowerStride));
  const bool truncated = now < signal.end;

  std::vector<uint32_t> deliveries;
  deliveries.swap(mDeliverList);
  deliveries.clear();
  for (uint32_t node = 0; node < mNodes.size(); ++node) {
    Reception& rx = mNodes[node].rx;
    if (!mNodes[node].used || !rx.active || rx.signalId != aSignalId) continue;
    rx.active = false;  // marked first so callbacks see a consistent medium
    if (truncated) {
      EmitEndOfReception(rx, node, RxOutcome::kTruncated, now);
    } else {
      deliveries.push_back(node);
    }
  }
  SumStoredPowers();

  TxTrace txTrace;
  FillTrace(signal, txTrace);
  for (MediumObserver* observer : mObservers) observer->HandleTxEnd(txTrace, truncated);

  uint8_t psdu[kMaxPsduLength];
  for (const uint32_t node : deliveries) {
    if (node >= mNodes.size() || !mNodes[node].used || mNodes[node].radio == nullptr) continue;
    Reception& rx = mNodes[node].rx;
    const double frameErrorRate = FrameErrorRate(rx.txNode, node);
    if (frameErrorRate > 0.0 && rx.length > 0 && mFerRng.Bernoulli(frameErrorRate)) {
      rx.flippedBits[rx.bitErrors++] = static_cast<int32_t>(mFerRng.Uniform(static_cast<uint32_t>(rx.length) * 8u));
      ++mCounters.injectedFrameErrors;
    }
    EmitEndOfReception(rx, node, RxOutcome::kDelivered, now);

    // A copy per delivery: callbacks may register nodes (vector growth),
    // and a receiver's bit errors are its own.
    std::memcpy(psdu, signal.psdu, rx.length);
    for (uint16_t i = 0; i < rx.bitErrors; ++i) {
      // Octets go on air LSB first (802.15.4-2006 6.3).
      const int32_t bit = rx.flippedBits[i];
      psdu[bit / 8] = static_cast<uint8_t>(psdu[bit / 8] ^ (1u << (bit % 8)));
    }
    RxFrame frame;
    frame.psdu = psdu;
    frame.length = rx.length;
    frame.rssiDbm = rx.rssiDbm;
    frame.lqi = rx.lqi;
    frame.sfdTime = rx.sfdTime;
    frame.channel = rx.channel;
    // CRC-16 detects every single-bit error: one flip of an intact frame fails it.
    const bool fcsValid = rx.bitErrors == 0   ? rx.txFcsValid
                          : rx.bitErrors == 1 && rx.txFcsValid ? false
                                                               : RawFrameFcsOk(psdu, rx.length);
    frame.fcs = fcsValid ? RxFcs::kValid : RxFcs::kInvalid;
    mNodes[node].radio->DeliverFrame(frame);
  }
  deliveries.clear();
  if (mDeliverList.capacity() < deliveries.capacity()) mDeliverList.swap(deliveries);
}

void Medium::AbortReception(uint32_t aNode) {
  if (aNode >= mNodes.size()) return;
  Reception& rx = mNodes[aNode].rx;
  if (!rx.active) return;
  // Only this receiver's state changes: the others' chunks go on.
  CloseChunk(mNodes[aNode], mScheduler.Now());
  rx.active = false;
  EmitEndOfReception(rx, aNode, RxOutcome::kAborted, mScheduler.Now());
}

void Medium::NodeChanged(uint32_t aNode) {
  (void)aNode;
  CloseChunks(mScheduler.Now());
  RefreshPowers();
}

double Medium::EnergyMw(uint32_t aNode) const { return mNodes[aNode].totalMw; }

void Medium::BeginEnergyMeasurement(uint32_t aNode) {
  NodeSlot& slot = mNodes[aNode];
  const TimeUs now = mScheduler.Now();
  // Nothing on the air changes: no receiver's chunk needs closing (a CCA in
  // every backoff of a busy network would otherwise split them all).
  slot.measuring = true;
  slot.measureStart = now;
  slot.lastChange = now;
  slot.energyIntegral = 0.0;
  slot.peakMw = slot.totalMw + slot.radio->NoiseFloorMw();
}

void Medium::ReadEnergyMeasurement(uint32_t aNode, double& aMeanMw, double& aPeakMw) {
  NodeSlot& slot = mNodes[aNode];
  const TimeUs now = mScheduler.Now();
  const double noiseMw = slot.radio->NoiseFloorMw();
  const double integral = slot.energyIntegral + (slot.totalMw + noiseMw) * static_cast<double>(now - slot.lastChange);
  const TimeUs span = now - slot.measureStart;
  aMeanMw = span > 0 ? integral / static_cast<double>(span) : slot.totalMw + noiseMw;
  aPeakMw = slot.peakMw;
}

double Medium::ToDbm(double aMw) { return mMemo->mwToDbm(aMw); }

void Medium::EndEnergyMeasurement(uint32_t aNode) {
  if (aNode < mNodes.size()) mNodes[aNode].measuring = false;
}

}  // namespace bsn::phy
