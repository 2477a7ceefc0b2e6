#include "bsn/sim/range_test.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "bsn/mac/mac.hpp"
#include "bsn/phy/error_model.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/channel_setup.hpp"
#include "bsn/sim/plain_mac_security.hpp"
#include "bsn/sim/run_summary.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {

namespace {

using namespace bsn::mac;

constexpr PanId kPanId = 0x2b5f;
// MAC header (FC 2, DSN 1, PAN 2, dst 2, src 2 with PAN ID compression) + FCS 2.
constexpr int kMacOverhead = 11;
// Pause between one frame's confirm and the next request.
constexpr TimeUs kGapUs = 2000;

struct Receiver : MacUpper {
  std::vector<bool> seen;
  uint64_t distinct = 0;
  void HandleMcpsDataIndication(const McpsDataIndication& aIndication) override {
    if (aIndication.msdu.size < 4) return;
    const uint8_t* p = aIndication.msdu.data;
    const uint32_t counter = p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
    if (counter < seen.size() && !seen[counter]) {
      seen[counter] = true;
      ++distinct;
    }
  }
};

// The sender: next frame a little after each confirm; remembers which
// attempt is about to go on the air.
class Sender : public MacUpper, public MacTraceObserver {
 public:
  Sender(Scheduler& aScheduler, int aFrames, int aPayload, const McpsSecurity& aSecurity)
      : mTimer(aScheduler, &Timer::Member<Sender, &Sender::Send>, this),
        mFrames(aFrames),
        mPayload(aPayload),
        mSecurity(aSecurity) {}
  void SetMac(Mac* aMac) { mMac = aMac; }
  void Begin() { mTimer.StartIn(kGapUs); }

  void HandleMcpsDataConfirm(const McpsDataConfirm& aConfirm) override {
    mRetries += aConfirm.retries;
    if (mSent < mFrames) mTimer.StartIn(kGapUs);
  }
  void HandleTxStart(uint8_t aSequence, uint8_t aAttempt, TimeUs aNow) override {
    (void)aSequence, (void)aNow;
    mAttempt = aAttempt;
  }

  uint8_t CurrentAttempt() const { return mAttempt; }
  uint64_t Retries() const { return mRetries; }

 private:
  void Send() {
    uint8_t msdu[kMaxPsduLength] = {};
    const uint32_t counter = static_cast<uint32_t>(mSent);
    for (int i = 0; i < 4; ++i) msdu[i] = static_cast<uint8_t>(counter >> (8 * i));
    McpsDataRequest request;
    request.dst = MacAddress::Short(0x0000);
    request.dstPanId = kPanId;
    request.msdu = ByteView(msdu, static_cast<size_t>(mPayload));
    request.msduHandle = static_cast<uint8_t>(counter);
    request.ackTx = true;
    request.security = mSecurity;
    ++mSent;
    if (mMac->McpsDataRequest(request) != Status::kSuccess && mSent < mFrames) mTimer.StartIn(kGapUs);
  }

  Timer mTimer;
  Mac* mMac = nullptr;
  int mFrames;
  int mPayload;
  McpsSecurity mSecurity;
  int mSent = 0;
  uint8_t mAttempt = 0;
  uint64_t mRetries = 0;
};

// Follows each first attempt from the sender's radio to the coordinator's.
class FirstAttemptMeter : public phy::MediumObserver {
 public:
  FirstAttemptMeter(const Sender& aSender, uint32_t aSenderNode, uint32_t aReceiverNode)
      : mSender(aSender), mSenderNode(aSenderNode), mReceiverNode(aReceiverNode) {}
  void HandleTxStart(const phy::TxTrace& aTx) override {
    if (!aTx.isFrame || aTx.node != mSenderNode || aTx.length <= kAckPsduLength) return;
    if (mSender.CurrentAttempt() == 0) {
      mFirstSignals[aTx.signalId] = false;
      ++mFirstAttempts;
    }
  }
  void HandleRxOutcome(const phy::RxTrace& aRx) override {
    if (aRx.rxNode != mReceiverNode || aRx.txNode != mSenderNode) return;
    const bool good = aRx.outcome == phy::RxOutcome::kDelivered && aRx.bitErrors == 0;
    if (good) {
      rssiSum += aRx.rssiDbm;
      lqiSum += aRx.lqi;
      ++goodFrames;
    }
    auto it = mFirstSignals.find(aRx.signalId);
    if (it == mFirstSignals.end()) return;
    if (good) ++mFirstGood;
    mFirstSignals.erase(it);
  }
  uint64_t FirstAttempts() const { return mFirstAttempts; }
  uint64_t FirstGood() const { return mFirstGood; }
  double rssiSum = 0.0;
  double lqiSum = 0.0;
  uint64_t goodFrames = 0;

 private:
  const Sender& mSender;
  uint32_t mSenderNode;
  uint32_t mReceiverNode;
  std::map<uint32_t, bool> mFirstSignals;
  uint64_t mFirstAttempts = 0;
  uint64_t mFirstGood = 0;
};

std::string Number(double aValue, const char* aFormat = "%.6g") {
  if (!std::isfinite(aValue)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), aFormat, aValue);
  return text;
}

}  // namespace

double AnalyticalPer(double aRxPowerDbm, double aSnrDb, int aPsduLength, double aSensitivityDbm,
                     double aMinShrSinrDb) {
  if (aRxPowerDbm < aSensitivityDbm || aSnrDb < aMinShrSinrDb) return 1.0;
  return phy::PacketErrorRate(aSnrDb, static_cast<uint16_t>(aPsduLength));
}

int RangePsduLength(int aPayload, SecurityLevel aLevel) {
  return aPayload + kMacOverhead + SecurityOverheadOctets(aLevel);
}

RangePoint RunRangePoint(const RangeTestConfig& aConfig, double aDistanceM) {
  if (aConfig.payload < 4 || aConfig.payload > MaxPlainMacPayload(aConfig.security)) {
    throw std::invalid_argument("payload must be 4.." + std::to_string(MaxPlainMacPayload(aConfig.security)) +
                                " octets at security " + SecurityLevelName(aConfig.security) + " (got " +
                                std::to_string(aConfig.payload) + ")");
  }
  VirtualScheduler scheduler(aConfig.seed);
  phy::Medium medium(scheduler, aConfig.seed);
  medium.SetPropagationModel(CreateChannelModel(aConfig.channel, aConfig.seed));
  const phy::SimRadioConfig radioConfig = MakeRadioConfig(aConfig.channel, aConfig.radioChannel, aConfig.txPowerDbm);

  constexpr ExtendedAddress kCoordinatorExt = 0x00124b0000c00000ULL;
  constexpr ExtendedAddress kDeviceExt = 0x00124b0000c00001ULL;
  // Declared before the Macs that hold their hooks.
  PlainMacSecurity coordinatorSecurity(aConfig.security);
  PlainMacSecurity deviceSecurity(aConfig.security);
  coordinatorSecurity.AddPeer(kDeviceExt, 0x0001, kPanId);
  deviceSecurity.AddPeer(kCoordinatorExt, 0x0000, kPanId);
  Receiver receiver;
  receiver.seen.assign(static_cast<size_t>(aConfig.frames), false);
  phy::SimRadio coordinatorRadio(medium, phy::Position{0, 0, 0}, radioConfig);
  Mac coordinator(scheduler, coordinatorRadio, scheduler.CreateRng(1), kCoordinatorExt, receiver);
  coordinatorSecurity.Attach(coordinator);
  (void)coordinator.MlmeSet(PibAttribute::kShortAddress, 0x0000);
  (void)coordinator.MlmeStartRequest(kPanId, static_cast<uint8_t>(aConfig.radioChannel));

  Sender sender(scheduler, aConfig.frames, aConfig.payload, deviceSecurity.RequestSecurity());
  phy::SimRadio deviceRadio(medium, phy::Position{aDistanceM, 0, 0}, radioConfig);
  Mac device(scheduler, deviceRadio, scheduler.CreateRng(2), kDeviceExt, sender);
  deviceSecurity.Attach(device);
  (void)device.MlmeSet(PibAttribute::kPanId, kPanId);
  (void)device.MlmeSet(PibAttribute::kShortAddress, 0x0001);
  (void)device.MlmeSet(PibAttribute::kRxOnWhenIdle, 1);
  device.SetTraceObserver(&sender);
  sender.SetMac(&device);

  FirstAttemptMeter meter(sender, deviceRadio.NodeId(), coordinatorRadio.NodeId());
  medium.AddObserver(&meter);
  sender.Begin();
  // Every frame ends within (retries + 1) x ~10 ms; run until idle.
  while (scheduler.NextEventTime() != kTimeNever) scheduler.RunUntil(scheduler.NextEventTime());
  medium.RemoveObserver(&meter);

  RangePoint point;
  point.distanceM = aDistanceM;
  point.txPowerDbm = aConfig.txPowerDbm;
  point.payloadBytes = aConfig.payload;
  point.psduBytes = RangePsduLength(aConfig.payload, aConfig.security);
  point.security = SecurityLevelName(aConfig.security);
  point.securityRejected = coordinator.Counters().rxSecurityFailures - coordinator.Counters().rxReplays;
  point.counterRejected = coordinator.Counters().rxReplays;
  point.micFailures = coordinatorSecurity.Counters().securityError;
  point.frames = aConfig.frames;
  const double loss = medium.PathLossDb(deviceRadio.NodeId(), coordinatorRadio.NodeId(),
                                        static_cast<uint8_t>(aConfig.radioChannel));
  const double rxPower = aConfig.txPowerDbm - loss;
  point.snrDb = rxPower - coordinatorRadio.NoiseFloorDbm();
  point.analyticalPer = AnalyticalPer(rxPower, point.snrDb, point.psduBytes,
                                      radioConfig.sensitivityDbm, radioConfig.minShrSinrDb);
  point.firstAttempts = meter.FirstAttempts();
  point.perFirstAttempt = meter.FirstAttempts() ? 1.0 - static_cast<double>(meter.FirstGood()) /
                                                            static_cast<double>(meter.FirstAttempts())
                                                : 1.0;
  point.deliveryAfterRetries = static_cast<double>(receiver.distinct) / static_cast<double>(aConfig.frames);
  point.meanRetries = static_cast<double>(sender.Retries()) / static_cast<double>(aConfig.frames);
  point.rssiDbm = meter.goodFrames ? meter.rssiSum / static_cast<double>(meter.goodFrames) : NAN;
  point.lqi = meter.goodFrames ? meter.lqiSum / static_cast<double>(meter.goodFrames) : NAN;
  return point;
}

std::vector<double> ParseDistanceRange(const std::string& aText) {
  double from = 0, to = 0, step = 0;
  char tail = 0;
  const int fields = std::sscanf(aText.c_str(), "%lf:%lf:%lf%c", &from, &to, &step, &tail);
  if (fields == 1 && aText.find(':') == std::string::npos && from > 0) return {from};
  if (fields != 3 || !(from > 0) || !(to >= from) || !(step > 0) || (to - from) / step > 10000) {
    throw std::invalid_argument("--distance expects A:B:STEP in metres with 0 < A <= B, STEP > 0 (e.g. 10:150:10), got '" +
                                aText + "'");
  }
  std::vector<double> distances;
  for (int i = 0;; ++i) {
    const double d = from + step * i;
    if (d > to + 1e-9) break;
    distances.push_back(d);
  }
  return distances;
}

std::string FormatRangeJson(const std::vector<RangePoint>& aPoints) {
  std::ostringstream out;
  out << "[";
  for (size_t i = 0; i < aPoints.size(); ++i) {
    const RangePoint& p = aPoints[i];
    out << (i ? "," : "") << "{\"distance_m\":" << Number(p.distanceM) << ",\"tx_power_dbm\":" << p.txPowerDbm
        << ",\"payload_bytes\":" << p.payloadBytes << ",\"psdu_bytes\":" << p.psduBytes
        << ",\"security\":" << JsonString(p.security) << ",\"security_rejected\":" << p.securityRejected
        << ",\"mic_failures\":" << p.micFailures << ",\"counter_rejected\":" << p.counterRejected << ",\"frames\":" << p.frames << ",\"rssi_dbm\":" << Number(p.rssiDbm)
        << ",\"snr_db\":" << Number(p.snrDb) << ",\"lqi\":" << Number(p.lqi)
        << ",\"per_first_attempt\":" << Number(p.perFirstAttempt)
        << ",\"delivery_after_retries\":" << Number(p.deliveryAfterRetries)
        << ",\"mean_retries\":" << Number(p.meanRetries) << ",\"analytical_per\":" << Number(p.analyticalPer) << "}";
  }
  out << "]\n";
  return out.str();
}

std::string FormatRangeCsv(const std::vector<RangePoint>& aPoints) {
  std::ostringstream out;
  out << "distance_m,tx_power_dbm,payload_bytes,psdu_bytes,security,frames,rssi_dbm,snr_db,lqi,per_first_attempt,delivery_after_retries,"
         "mean_retries,analytical_per\n";
  for (const RangePoint& p : aPoints) {
    out << Number(p.distanceM) << "," << p.txPowerDbm << "," << p.payloadBytes << "," << p.psduBytes << ","
        << p.security << "," << p.frames << ","
        << Number(p.rssiDbm) << "," << Number(p.snrDb) << "," << Number(p.lqi) << "," << Number(p.perFirstAttempt)
        << "," << Number(p.deliveryAfterRetries) << "," << Number(p.meanRetries) << "," << Number(p.analyticalPer)
        << "\n";
  }
  return out.str();
}

std::string FormatRangeText(const std::vector<RangePoint>& aPoints) {
  std::ostringstream out;
  out << "| distance m | RSSI dBm | SNR dB | LQI   | PER 1st attempt | analytical PER | delivery after retries | mean retries |\n";
  out << "|------------|----------|--------|-------|-----------------|----------------|------------------------|--------------|\n";
  char line[256];
  auto cell = [](double aValue) { return std::isfinite(aValue) ? Number(aValue, "%.1f") : std::string("-"); };
  for (const RangePoint& p : aPoints) {
    std::snprintf(line, sizeof(line), "| %10.1f | %8s | %6.2f | %5s | %15.4f | %14.4f | %22.4f | %12.3f |\n", p.distanceM,
                  cell(p.rssiDbm).c_str(), p.snrDb, cell(p.lqi).c_str(), p.perFirstAttempt,
                  p.analyticalPer, p.deliveryAfterRetries, p.meanRetries);
    out << line;
  }
  return out.str();
}

}  // namespace bsn::sim
