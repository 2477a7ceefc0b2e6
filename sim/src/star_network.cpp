// The star run. Each device's MSDU starts with a 32-bit sample counter so
// the coordinator counts distinct samples (a retransmission whose ACK was
// lost is a duplicate, not a second delivery) and the latency of each.
#include "bsn/sim/star_network.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "bsn/mac/mac.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/phy/trace_hasher.hpp"
#include "bsn/sim/air_monitor.hpp"
#include "bsn/sim/channel_setup.hpp"
#include "bsn/sim/plain_mac_security.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::sim {

namespace {

using namespace bsn::mac;

constexpr PanId kPanId = 0x2b5e;
constexpr ShortAddress kCoordinatorAddress = 0x0000;
constexpr ExtendedAddress kExtendedBase = 0x00124b0000b50000ULL;
// Path loss that stands for "no link" during a blackout fault.
constexpr double kBlackoutLossDb = 300.0;
// RNG streams (VirtualScheduler::CreateRng): fixed so runs repeat.
constexpr uint64_t kCoordinatorMacStream = 1;
constexpr uint64_t kPlacementStream = 9;
constexpr uint64_t kDeviceMacStreamBase = 1000;
constexpr uint64_t kInterfererStreamBase = 7000;

struct DeviceState {
  std::vector<TimeUs> generated;  // per sample counter
  std::vector<bool> received;
  std::vector<TimeUs> latencies;
  double rssiSum = 0.0;
  double lqiSum = 0.0;
  uint64_t rxFrames = 0;
  uint64_t noAck = 0;
  uint64_t channelAccess = 0;
  uint64_t queueFull = 0;
};

class Device : public MacUpper {
 public:
  Device(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition,
         const phy::SimRadioConfig& aRadio, size_t aIndex, const StarConfig& aConfig, TimeUs aPeriod,
         SecurityLevel aSecurity)
      : mScheduler(aScheduler),
        mRadio(aMedium, aPosition, aRadio),
        mSecurity(aSecurity),
        mMac(aScheduler, mRadio, aScheduler.CreateRng(kDeviceMacStreamBase + aIndex), kExtendedBase + 1 + aIndex, *this),
        mTimer(aScheduler, &Timer::Member<Device, &Device::Send>, this),
        mIndex(aIndex),
        mConfig(aConfig),
        mPeriod(aPeriod) {
    mSecurity.Attach(mMac);
    mSecurity.AddPeer(kExtendedBase, kCoordinatorAddress, kPanId);
    Configure();
  }

  void Configure() {
    (void)mMac.MlmeSet(PibAttribute::kPanId, kPanId);
    (void)mMac.MlmeSet(PibAttribute::kShortAddress, static_cast<uint32_t>(mIndex + 1));
    (void)mMac.MlmeSet(PibAttribute::kCoordShortAddress, kCoordinatorAddress);
    (void)mMac.MlmeSet(PibAttribute::kRxOnWhenIdle, mConfig.rxOffWhenIdle ? 0 : 1);
  }

  void StartAt(TimeUs aTime) { mTimer.StartAt(aTime); }
  void StopGenerating() {
    mGenerating = false;
    mTimer.Stop();
  }
  void Reboot(bool aDown) {
    mDown = aDown;
    if (aDown) {
      mMac.MlmeResetRequest(true);
      IgnoreError(mRadio.Sleep());
    } else {
      Configure();
    }
  }

  void HandleMcpsDataConfirm(const McpsDataConfirm& aConfirm) override {
    switch (aConfirm.status) {
      case Status::kNoAck: ++mState.noAck; break;
      case Status::kChannelAccessFailure: ++mState.channelAccess; break;
      default: break;
    }
  }

  DeviceState& State() { return mState; }
  const Mac& GetMac() const { return mMac; }
  const PlainMacSecurity& Security() const { return mSecurity; }
  uint32_t NodeId() const { return mRadio.NodeId(); }

 private:
  void Send() {
    if (!mGenerating) return;
    const uint32_t counter = static_cast<uint32_t>(mState.generated.size());
    mState.generated.push_back(mScheduler.Now());
    mState.received.push_back(false);
    mTimer.StartIn(mPeriod);
    if (mDown) return;  // sample lost: the device is rebooting
    uint8_t msdu[kMaxPsduLength] = {};
    msdu[0] = static_cast<uint8_t>(counter);
    msdu[1] = static_cast<uint8_t>(counter >> 8);
    msdu[2] = static_cast<uint8_t>(counter >> 16);
    msdu[3] = static_cast<uint8_t>(counter >> 24);
    McpsDataRequest request;
    request.dst = MacAddress::Short(kCoordinatorAddress);
    request.dstPanId = kPanId;
    request.msdu = ByteView(msdu, static_cast<size_t>(mConfig.payload));
    request.msduHandle = static_cast<uint8_t>(counter);
    request.ackTx = true;
    request.security = mSecurity.RequestSecurity();
    if (mMac.McpsDataRequest(request) != Status::kSuccess) ++mState.queueFull;
  }

  VirtualScheduler& mScheduler;
  phy::SimRadio mRadio;
  PlainMacSecurity mSecurity;  // before mMac: the Mac holds its hook
  Mac mMac;
  Timer mTimer;
  size_t mIndex;
  StarConfig mConfig;
  TimeUs mPeriod;
  bool mGenerating = true;
  bool mDown = false;
  DeviceState mState;
};

class Coordinator : public MacUpper {
 public:
  Coordinator(VirtualScheduler& aScheduler, phy::Medium& aMedium, const Scenario& aScenario, SecurityLevel aSecurity)
      : mRadio(aMedium, ToPosition(aScenario.coordinator.position),
               MakeRadioConfig(aScenario.channel, aScenario.coordinator.channel, aScenario.coordinator.txPowerDbm)),
        mSecurity(aSecurity),
        mMac(aScheduler, mRadio, aScheduler.CreateRng(kCoordinatorMacStream), kExtendedBase, *this),
        mScheduler(aScheduler),
        mChannel(static_cast<uint8_t>(aScenario.coordinator.channel)) {
    mSecurity.Attach(mMac);
    // Device i has extended address kExtendedBase + 1 + i and short i + 1.
    for (int i = 0; i < aScenario.star.nodes; ++i) {
      mSecurity.AddPeer(kExtendedBase + 1 + static_cast<uint64_t>(i), static_cast<ShortAddress>(i + 1), kPanId);
    }
    Start();
  }

  void Start() {
    (void)mMac.MlmeSet(PibAttribute::kShortAddress, kCoordinatorAddress);
    (void)mMac.MlmeStartRequest(kPanId, mChannel);
  }
  void Restart(bool aDown) {
    if (aDown) {
      mMac.MlmeResetRequest(true);
      IgnoreError(mRadio.Sleep());
    } else {
      Start();
    }
  }

  void SetDevices(std::vector<std::unique_ptr<Device>>* aDevices) { mDevices = aDevices; }

  void HandleMcpsDataIndication(const McpsDataIndication& aIndication) override {
    if (!aIndication.src.IsShort() || aIndication.msdu.size < 4 || mDevices == nullptr) return;
    const size_t index = static_cast<size_t>(aIndication.src.shortAddress) - 1;
    if (aIndication.src.shortAddress == 0 || index >= mDevices->size()) return;
    DeviceState& state = (*mDevices)[index]->State();
    const uint8_t* p = aIndication.msdu.data;
    const uint32_t counter = static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
                             (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
    ++state.rxFrames;
    state.rssiSum += aIndication.rssiDbm;
    state.lqiSum += aIndication.mpduLinkQuality;
    if (counter >= state.received.size() || state.received[counter]) return;
    state.received[counter] = true;
    state.latencies.push_back(mScheduler.Now() - state.generated[counter]);
  }

  uint32_t NodeId() const { return mRadio.NodeId(); }
  const Mac& GetMac() const { return mMac; }
  const PlainMacSecurity& Security() const { return mSecurity; }

 private:
  phy::SimRadio mRadio;
  PlainMacSecurity mSecurity;  // before mMac: the Mac holds its hook
  Mac mMac;
  VirtualScheduler& mScheduler;
  uint8_t mChannel;
  std::vector<std::unique_ptr<Device>>* mDevices = nullptr;
};

double Percentile(std::vector<TimeUs>& aValues, double aFraction) {
  if (aValues.empty()) return 0.0;
  std::sort(aValues.begin(), aValues.end());
  const size_t index = std::min(aValues.size() - 1, static_cast<size_t>(aFraction * static_cast<double>(aValues.size())));
  return static_cast<double>(aValues[index]) / 1000.0;
}

}  // namespace

RunSummary RunStar(const Scenario& aScenario, const RunOptions& aOptions) {
  if (aScenario.kind != "star") throw ScenarioError("scenario kind '" + aScenario.kind + "' cannot run yet");
  const auto wallStart = std::chrono::steady_clock::now();
  const StarConfig& star = aScenario.star;
  SecurityLevel security = SecurityLevel::kNone;
  if (!ParseSecurityLevelName(star.security, security)) {
    throw ScenarioError("security '" + star.security + "' is not a level this run knows");
  }
  if (star.payload > MaxPlainMacPayload(security)) {
    throw ScenarioError("payload " + std::to_string(star.payload) + " does not fit a frame at security " +
                        star.security + " (at most " + std::to_string(MaxPlainMacPayload(security)) + ")");
  }
  VirtualScheduler scheduler(aScenario.seed);
  phy::Medium medium(scheduler, aScenario.seed);
  medium.SetPropagationModel(CreateChannelModel(aScenario.channel, aScenario.seed));
  phy::TraceHasher hasher;
  AirtimeMeter airtime;
  if (aOptions.traceHash) medium.AddObserver(&hasher);
  medium.AddObserver(&airtime);
  std::unique_ptr<phy::PcapSniffer> sniffer;
  if (!aOptions.pcapPath.empty()) {
    sniffer = std::make_unique<phy::PcapSniffer>(medium, aOptions.pcapPath);
    if (!sniffer->Ok()) throw std::runtime_error("cannot write pcap '" + aOptions.pcapPath + "'");
  }

  Coordinator coordinator(scheduler, medium, aScenario, security);
  std::vector<std::unique_ptr<Device>> devices;
  coordinator.SetDevices(&devices);
  Rng placement = scheduler.CreateRng(kPlacementStream);
  const TimeUs nominalPeriod = static_cast<TimeUs>(std::llround(1e6 / star.rate));
  const Vec3 centre = aScenario.coordinator.position;
  for (int i = 0; i < star.nodes; ++i) {
    const double angle = 2.0 * M_PI * i / star.nodes;
    const phy::Position position{centre.x + star.distance * std::cos(angle), centre.y + star.distance * std::sin(angle),
                                 centre.z};
    // Crystal error: each device's period is off by up to +-crystal_ppm.
    const double ppm = star.crystalPpm * (2.0 * placement.NextDouble() - 1.0);
    const TimeUs period = static_cast<TimeUs>(std::llround(static_cast<double>(nominalPeriod) * (1.0 + ppm * 1e-6)));
    devices.push_back(std::make_unique<Device>(
        scheduler, medium, position,
        MakeRadioConfig(aScenario.channel, aScenario.coordinator.channel, star.txPowerDbm), static_cast<size_t>(i),
        star, std::max<TimeUs>(period, 1), security));
    devices.back()->StartAt(static_cast<TimeUs>(placement.Uniform(static_cast<uint32_t>(nominalPeriod))));
  }

  InterferenceSources interferers(scheduler, medium, aScenario.interference, aScenario.seed, kInterfererStreamBase);

  std::vector<std::unique_ptr<FaultAction>> faults;
  for (const FaultConfig& fault : aScenario.faults) {
    std::function<void(bool)> action;
    switch (fault.kind) {
      case FaultKind::kBlackout: {
        const uint32_t a = coordinator.NodeId();
        const uint32_t b = devices[static_cast<size_t>(fault.node - 1)]->NodeId();
        action = [&medium, a, b](bool aDown) {
          if (aDown) {
            medium.SetLinkPathLoss(a, b, kBlackoutLossDb);
          } else {
            medium.ClearLinkPathLoss(a, b);
          }
        };
        break;
      }
      case FaultKind::kNodeReboot: {
        Device* device = devices[static_cast<size_t>(fault.node - 1)].get();
        action = [device](bool aDown) { device->Reboot(aDown); };
        break;
      }
      case FaultKind::kCoordinatorRestart:
        action = [&coordinator](bool aDown) { coordinator.Restart(aDown); };
        break;
    }
    faults.push_back(std::make_unique<FaultAction>(scheduler, std::move(action)));
    faults.back()->Schedule(static_cast<TimeUs>(fault.at * 1e6), static_cast<TimeUs>((fault.at + fault.duration) * 1e6));
  }

  const TimeUs end = static_cast<TimeUs>(aScenario.duration * 1e6);
  constexpr TimeUs kProgressStep = 100000;
  for (TimeUs t = 0; t < end;) {
    t = std::min(end, t + kProgressStep);
    scheduler.RunUntil(t);
    if (aOptions.progress) aOptions.progress(static_cast<double>(t) / static_cast<double>(end));
  }
  for (auto& device : devices) device->StopGenerating();
  interferers.StopAll();
  // Let frames in flight finish: the worst case with the default PIB is
  // (macMaxFrameRetries + 1) x (5 backoffs + airtime + ACK wait), well under
  // the default drain of 0.5 s.
  scheduler.RunFor(static_cast<TimeUs>(std::llround(star.drain * 1e6)));
  if (sniffer) {
    sniffer->Flush();
    if (!sniffer->Ok()) throw std::runtime_error("write to pcap '" + aOptions.pcapPath + "' failed");
  }

  RunSummary summary;
  summary.scenario = aScenario.name;
  summary.seed = aScenario.seed;
  std::vector<TimeUs> allLatencies;
  for (size_t i = 0; i < devices.size(); ++i) {
    DeviceState& state = devices[i]->State();
    NodeSummary node;
    node.label = "node" + std::to_string(i + 1);
    node.sent = state.generated.size();
    node.delivered = static_cast<uint64_t>(std::count(state.received.begin(), state.received.end(), true));
    node.lost = node.sent - node.delivered;
    node.deliveredPercent = node.sent ? 100.0 * static_cast<double>(node.delivered) / static_cast<double>(node.sent) : 0.0;
    allLatencies.insert(allLatencies.end(), state.latencies.begin(), state.latencies.end());
    node.latencyP50Ms = Percentile(state.latencies, 0.50);
    node.latencyP99Ms = Percentile(state.latencies, 0.99);
    node.rssiDbm = state.rxFrames ? state.rssiSum / static_cast<double>(state.rxFrames) : NAN;
    node.lqi = state.rxFrames ? state.lqiSum / static_cast<double>(state.rxFrames) : NAN;
    node.retries = devices[i]->GetMac().Counters().txRetries;
    node.noAck = state.noAck;
    node.channelAccessFailures = state.channelAccess;
    node.queueFull = state.queueFull;
    summary.network.framesSent += node.sent;
    summary.network.framesDelivered += node.delivered;
    summary.nodes.push_back(node);
  }
  NetworkSummary& network = summary.network;
  network.security = star.security;
  // Every frame the coordinator's incoming security procedure refused (or,
  // in clear, a secured frame it has no key for); MIC failures among them.
  const MacCounters& macCounters = coordinator.GetMac().Counters();
  network.securityRejected = macCounters.rxSecurityFailures - macCounters.rxReplays;
  network.counterRejected = macCounters.rxReplays;
  network.micFailures = coordinator.Security().Counters().securityError;
  network.deliveryRatio = network.framesSent
                              ? static_cast<double>(network.framesDelivered) / static_cast<double>(network.framesSent)
                              : 0.0;
  if (!allLatencies.empty()) {
    network.latencyMeanMs = std::accumulate(allLatencies.begin(), allLatencies.end(), 0.0) /
                            static_cast<double>(allLatencies.size()) / 1000.0;
  }
  network.latencyP99Ms = Percentile(allLatencies, 0.99);
  network.simSeconds = aScenario.duration;
  network.channelUtilisation = static_cast<double>(airtime.Airtime()) / static_cast<double>(end);
  network.airFrames = airtime.Frames();
  network.hasTraceHash = aOptions.traceHash;
  network.traceHash = aOptions.traceHash ? hasher.Hash() : 0;
  network.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  medium.RemoveObserver(&hasher);
  medium.RemoveObserver(&airtime);
  return summary;
}

}  // namespace bsn::sim
