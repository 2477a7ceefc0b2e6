// SimRadio: the simulator's implementation of the Radio interface over a
// Medium, with the timing of the 2.4 GHz O-QPSK PHY (phy_constants.hpp):
// Transmit puts the SHR on the air one aTurnaroundTime after the call and
// reports TxDone when the last bit has left; CCA and ED measure the energy
// on the channel over their window. The radio is half duplex: from the
// Transmit call until TxDone it hears nothing.
//
// Interrupting an operation (Sleep, SetChannel to another channel): a
// Transmit completes with kAbort; a Cca completes with aClear = false; an
// EnergyDetect completes with the peak measured so far.
#pragma once

#include <cstdint>
#include <optional>

#include "bsn/phy/medium.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::phy {

struct SimRadioConfig {
  // Receiver noise figure over thermal kTB (2 MHz): noise floor
  // -174 + 63.0 + NF dBm, i.e. -101.0 dBm with the default 10 dB.
  double noiseFigureDb = 10.0;
  // Sets the noise floor directly instead (e.g. -107 dBm).
  std::optional<double> noiseFloorDbm;
  // SHR detection: frames weaker than this are never heard...
  double sensitivityDbm = -103.0;
  // ...nor frames whose SINR over the SHR is below this.
  double minShrSinrDb = -2.0;
  int8_t minTxPowerDbm = -30;
  int8_t maxTxPowerDbm = 10;
  int8_t txPowerDbm = 0;
  // CCA mode 1 threshold; 802.15.4-2006 6.9.9 allows at most 10 dB above the
  // -85 dBm reference sensitivity.
  int8_t ccaThresholdDbm = -75;
  uint8_t channel = kMinChannel;
};

struct SimRadioCounters {
  uint32_t txDone = 0;
  uint32_t txAborted = 0;
  uint32_t rxFrames = 0;
  uint32_t ccaClear = 0;
  uint32_t ccaBusy = 0;
  uint32_t energyDetects = 0;
};

class SimRadio final : public Radio {
 public:
  SimRadio(Medium& aMedium, const Position& aPosition, const SimRadioConfig& aConfig = {});
  ~SimRadio();
  SimRadio(const SimRadio&) = delete;
  SimRadio& operator=(const SimRadio&) = delete;

  // Radio interface (see radio.hpp for the contract of each call).
  void SetObserver(RadioObserver* aObserver) override { mObserver = aObserver; }
  uint32_t GetCaps() const override { return kCapNone; }
  Error SetChannel(uint8_t aChannel) override;
  uint8_t GetChannel() const override { return mChannel; }
  Error SetTxPower(int8_t aPowerDbm) override;
  Error SetCcaThreshold(int8_t aThresholdDbm) override;
  Error Receive() override;
  Error Sleep() override;
  bool IsReceiving() const override;
  Error Transmit(const uint8_t* aPsdu, uint8_t aLength) override;
  Error Cca() override;
  Error EnergyDetect(TimeUs aDurationUs) override;

  // Simulation controls.
  uint32_t NodeId() const { return mNode; }
  void SetPosition(const Position& aPosition);
  const Position& GetPosition() const;
  int8_t GetTxPower() const { return mTxPowerDbm; }
  double NoiseFloorDbm() const { return mNoiseFloorDbm; }
  double NoiseFloorMw() const { return mNoiseFloorMw; }
  const SimRadioConfig& Config() const { return mConfig; }
  const SimRadioCounters& Counters() const { return mCounters; }
  // True while the radio can lock onto a new frame (receiver on, not transmitting).
  bool IsListening() const { return mRxOn && mOp != Op::kTx; }
  bool IsTransmitting() const { return mOp == Op::kTx; }
  Medium& GetMedium() const { return mMedium; }

  // Called by the Medium at the end of a frame this radio was locked on.
  void DeliverFrame(const RxFrame& aFrame);

 private:
  enum class Op : uint8_t { kNone, kTx, kCca, kEd };

  void HandleTxStartTimer();
  void HandleTxEndTimer();
  void HandleMeasureTimer();
  void AbortOperation();
  void FinishMeasurement(bool aAborted);

  Medium& mMedium;
  SimRadioConfig mConfig;
  uint32_t mNode;
  RadioObserver* mObserver = nullptr;
  uint8_t mChannel;
  int8_t mTxPowerDbm;
  int8_t mCcaThresholdDbm;
  double mNoiseFloorDbm;
  double mNoiseFloorMw;
  bool mRxOn = false;
  Op mOp = Op::kNone;
  bool mTxOnAir = false;
  uint32_t mTxSignal = 0;
  TimeUs mTxSfdTime = 0;
  uint8_t mTxPsdu[kMaxPsduLength];
  uint8_t mTxLength = 0;
  Timer mTxStartTimer;
  Timer mTxEndTimer;
  Timer mMeasureTimer;
  SimRadioCounters mCounters;
};

}  // namespace bsn::phy
