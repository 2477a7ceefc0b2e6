// Shared helpers for the PHY tests: a RadioObserver that records every
// upcall with the virtual time it came at, and a MediumObserver that keeps
// the rx outcomes.
#pragma once

#include <cstdint>
#include <vector>

#include "bsn/phy/medium.hpp"
#include "bsn/phy/raw_frame.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::phy::test {

struct ReceivedFrame {
  std::vector<uint8_t> psdu;
  int8_t rssiDbm;
  uint8_t lqi;
  TimeUs sfdTime;
  TimeUs at;
  uint8_t channel;
  bool FcsOk() const { return RawFrameFcsOk(psdu.data(), psdu.size()); }
};

class Recorder : public RadioObserver {
 public:
  explicit Recorder(Scheduler& aScheduler) : mScheduler(aScheduler) {}
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override {
    txStatus.push_back(aStatus);
    txSfd.push_back(aSfdTime);
    txAt.push_back(mScheduler.Now());
  }
  void HandleRxDone(const RxFrame& aFrame) override {
    // The simulated radio checks the FCS as hardware does; the MAC takes its word.
    EXPECT_EQ(aFrame.fcs, RawFrameFcsOk(aFrame.psdu, aFrame.length) ? RxFcs::kValid : RxFcs::kInvalid);
    frames.push_back(ReceivedFrame{std::vector<uint8_t>(aFrame.psdu, aFrame.psdu + aFrame.length), aFrame.rssiDbm,
                                   aFrame.lqi, aFrame.sfdTime, mScheduler.Now(), aFrame.channel});
  }
  void HandleCcaDone(bool aClear) override {
    cca.push_back(aClear);
    ccaAt.push_back(mScheduler.Now());
  }
  void HandleEnergyDetectDone(int8_t aMaxEnergyDbm) override { ed.push_back(aMaxEnergyDbm); }

  std::vector<Error> txStatus;
  std::vector<TimeUs> txSfd;
  std::vector<TimeUs> txAt;
  std::vector<ReceivedFrame> frames;
  std::vector<bool> cca;
  std::vector<TimeUs> ccaAt;
  std::vector<int8_t> ed;

 private:
  Scheduler& mScheduler;
};

class OutcomeLog : public MediumObserver {
 public:
  void HandleRxOutcome(const RxTrace& aRx) override { outcomes.push_back(aRx); }
  void HandleTxStart(const TxTrace& aTx) override { starts.push_back(aTx); }
  // Outcomes at one receiver for one signal.
  std::vector<RxOutcome> For(uint32_t aRxNode, uint32_t aTxNode) const {
    std::vector<RxOutcome> result;
    for (const RxTrace& trace : outcomes) {
      if (trace.rxNode == aRxNode && trace.txNode == aTxNode) result.push_back(trace.outcome);
    }
    return result;
  }
  std::vector<RxTrace> outcomes;
  std::vector<TxTrace> starts;
};

// A raw data frame with aPayload payload octets (PSDU = aPayload + 11).
inline std::vector<uint8_t> MakeFrame(uint8_t aSequence, size_t aPayload) {
  std::vector<uint8_t> psdu(kMaxPsduLength);
  RawFrameFields fields;
  fields.sequence = aSequence;
  const uint8_t length = BuildRawDataFrame(fields, aPayload, psdu.data(), psdu.size());
  psdu.resize(length);
  return psdu;
}

}  // namespace bsn::phy::test
