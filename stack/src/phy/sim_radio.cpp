// SimRadio: the Radio state machine (sleep / receive / transmit / CCA / ED)
// with O-QPSK timing, on top of the Medium.
#include "bsn/phy/sim_radio.hpp"

#include <cmath>
#include <cstring>

#include "bsn/phy/error_model.hpp"

namespace bsn::phy {

namespace {
constexpr double kChannelBandwidthHz = 2.0e6;  // 802.15.4 2.4 GHz channel
}

SimRadio::SimRadio(Medium& aMedium, const Position& aPosition, const SimRadioConfig& aConfig)
    : mMedium(aMedium),
      mConfig(aConfig),
      mNode(aMedium.RegisterNode(this, aPosition)),
      mChannel(IsValidChannel(aConfig.channel) ? aConfig.channel : kMinChannel),
      mTxPowerDbm(aConfig.txPowerDbm),
      mCcaThresholdDbm(aConfig.ccaThresholdDbm),
      mNoiseFloorDbm(aConfig.noiseFloorDbm ? *aConfig.noiseFloorDbm
                                           : ThermalNoiseDbm(kChannelBandwidthHz, aConfig.noiseFigureDb)),
      mNoiseFloorMw(DbmToMw(mNoiseFloorDbm)),
      mTxStartTimer(aMedium.GetScheduler(), &Timer::Member<SimRadio, &SimRadio::HandleTxStartTimer>, this),
      mTxEndTimer(aMedium.GetScheduler(), &Timer::Member<SimRadio, &SimRadio::HandleTxEndTimer>, this),
      mMeasureTimer(aMedium.GetScheduler(), &Timer::Member<SimRadio, &SimRadio::HandleMeasureTimer>, this) {}

SimRadio::~SimRadio() {
  if (mTxOnAir) mMedium.EndSignal(mTxSignal);
  mMedium.EndEnergyMeasurement(mNode);
  mMedium.UnregisterNode(mNode);
}

Error SimRadio::SetChannel(uint8_t aChannel) {
  if (!IsValidChannel(aChannel)) return Error::kInvalidArgs;
  if (aChannel == mChannel) return Error::kNone;
  const Op interrupted = mOp;
  double peakMw = 0.0;
  if (interrupted == Op::kCca || interrupted == Op::kEd) {
    double meanMw = 0.0;
    mMedium.ReadEnergyMeasurement(mNode, meanMw, peakMw);
  }
  AbortOperation();
  mMedium.AbortReception(mNode);
  mChannel = aChannel;
  mMedium.NodeChanged(mNode);
  // Completions are reported after the state change so an observer that
  // reacts by starting a new operation sees the new channel.
  if (mObserver == nullptr) return Error::kNone;
  if (interrupted == Op::kTx) mObserver->HandleTxDone(Error::kAbort, mTxSfdTime);
  if (interrupted == Op::kCca) mObserver->HandleCcaDone(false);
  if (interrupted == Op::kEd) {
    const double dbm = std::round(MwToDbm(peakMw));
    mObserver->HandleEnergyDetectDone(static_cast<int8_t>(dbm < -128 ? -128 : (dbm > 127 ? 127 : dbm)));
  }
  return Error::kNone;
}

Error SimRadio::SetTxPower(int8_t aPowerDbm) {
  if (aPowerDbm < mConfig.minTxPowerDbm || aPowerDbm > mConfig.maxTxPowerDbm) return Error::kInvalidArgs;
  mTxPowerDbm = aPowerDbm;  // 1 dB steps: every integer in range is supported
  return Error::kNone;
}

Error SimRadio::SetCcaThreshold(int8_t aThresholdDbm) {
  mCcaThresholdDbm = aThresholdDbm;
  return Error::kNone;
}

Error SimRadio::Receive() {
  if (mOp == Op::kTx) return Error::kInvalidState;
  mRxOn = true;
  return Error::kNone;
}

Error SimRadio::Sleep() {
  const Op interrupted = mOp;
  double peakMw = 0.0;
  if (interrupted == Op::kCca || interrupted == Op::kEd) {
    double meanMw = 0.0;
    mMedium.ReadEnergyMeasurement(mNode, meanMw, peakMw);
  }
  AbortOperation();
  mRxOn = false;
  mMedium.AbortReception(mNode);
  if (mObserver == nullptr) return Error::kNone;
  if (interrupted == Op::kTx) mObserver->HandleTxDone(Error::kAbort, mTxSfdTime);
  if (interrupted == Op::kCca) mObserver->HandleCcaDone(false);
  if (interrupted == Op::kEd) {
    const double dbm = std::round(MwToDbm(peakMw));
    mObserver->HandleEnergyDetectDone(static_cast<int8_t>(dbm < -128 ? -128 : (dbm > 127 ? 127 : dbm)));
  }
  return Error::kNone;
}

bool SimRadio::IsReceiving() const { return IsListening(); }

Error SimRadio::Transmit(const uint8_t* aPsdu, uint8_t aLength) {
  if (aPsdu == nullptr || aLength == 0 || aLength > kMaxPsduLength) return Error::kInvalidArgs;
  if (mOp != Op::kNone) return Error::kBusy;
  std::memcpy(mTxPsdu, aPsdu, aLength);
  mTxLength = aLength;
  mOp = Op::kTx;
  mTxSfdTime = 0;
  // Half duplex: from here until TxDone the receiver is switched to transmit.
  mMedium.AbortReception(mNode);
  mTxStartTimer.StartIn(kTurnaroundUs);
  return Error::kNone;
}

Error SimRadio::Cca() {
  if (mOp != Op::kNone) return Error::kBusy;
  mOp = Op::kCca;
  mMedium.BeginEnergyMeasurement(mNode);
  mMeasureTimer.StartIn(kCcaDurationUs);
  return Error::kNone;
}

Error SimRadio::EnergyDetect(TimeUs aDurationUs) {
  if (aDurationUs < kEdDurationUs) return Error::kInvalidArgs;
  if (mOp != Op::kNone) return Error::kBusy;
  mOp = Op::kEd;
  mMedium.BeginEnergyMeasurement(mNode);
  mMeasureTimer.StartIn(aDurationUs);
  return Error::kNone;
}

void SimRadio::SetPosition(const Position& aPosition) { mMedium.SetNodePosition(mNode, aPosition); }
const Position& SimRadio::GetPosition() const { return mMedium.NodePosition(mNode); }

void SimRadio::DeliverFrame(const RxFrame& aFrame) {
  ++mCounters.rxFrames;
  if (mObserver != nullptr) mObserver->HandleRxDone(aFrame);
}

void SimRadio::HandleTxStartTimer() {
  const TimeUs now = mMedium.GetScheduler().Now();
  mTxSfdTime = now + kShrLength * kByteUs;
  mTxSignal = mMedium.StartFrame(mNode, mChannel, mTxPowerDbm, mTxPsdu, mTxLength);
  mTxOnAir = true;
  mTxEndTimer.StartAt(now + FrameAirtimeUs(mTxLength));
}

void SimRadio::HandleTxEndTimer() {
  mMedium.EndSignal(mTxSignal);
  mTxOnAir = false;
  mOp = Op::kNone;
  ++mCounters.txDone;
  if (mObserver != nullptr) mObserver->HandleTxDone(Error::kNone, mTxSfdTime);
}

void SimRadio::HandleMeasureTimer() {
  double meanMw = 0.0;
  double peakMw = 0.0;
  mMedium.ReadEnergyMeasurement(mNode, meanMw, peakMw);
  mMedium.EndEnergyMeasurement(mNode);
  const Op finished = mOp;
  mOp = Op::kNone;
  if (finished == Op::kCca) {
    // CCA mode 1: busy when the energy over the 8 symbols reaches the threshold.
    const bool clear = mMedium.ToDbm(meanMw) < mCcaThresholdDbm;
    ++(clear ? mCounters.ccaClear : mCounters.ccaBusy);
    if (mObserver != nullptr) mObserver->HandleCcaDone(clear);
  } else if (finished == Op::kEd) {
    ++mCounters.energyDetects;
    const double dbm = std::round(MwToDbm(peakMw));
    if (mObserver != nullptr) {
      mObserver->HandleEnergyDetectDone(static_cast<int8_t>(dbm < -128 ? -128 : (dbm > 127 ? 127 : dbm)));
    }
  }
}

void SimRadio::AbortOperation() {
  switch (mOp) {
    case Op::kTx:
      mTxStartTimer.Stop();
      mTxEndTimer.Stop();
      if (mTxOnAir) mMedium.EndSignal(mTxSignal);
      mTxOnAir = false;
      ++mCounters.txAborted;
      break;
    case Op::kCca:
    case Op::kEd:
      mMeasureTimer.Stop();
      mMedium.EndEnergyMeasurement(mNode);
      break;
    case Op::kNone:
      break;
  }
  mOp = Op::kNone;
}

}  // namespace bsn::phy
