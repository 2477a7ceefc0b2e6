// The body network run: see body_network.hpp. The devices live in one Impl
// so that a fault can power one of them off (destroy it) and on (build it
// afresh) without the rest noticing anything but the radio silence.
#include "bsn/sim/body_network.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <stdexcept>

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/recording.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "bsn/phy/propagation.hpp"
#include "bsn/sim/air_monitor.hpp"
#include "bsn/sim/channel_setup.hpp"
#include "bsn/sim/crystal_clock.hpp"
#include "body_network_metrics.hpp"
#include "bsn/sim/node_device.hpp"

namespace bsn::sim {
namespace {

constexpr TimeUs kPositionUpdateUs = 10000;  // node positions and host-link delivery every 10 ms
constexpr TimeUs kCoordinatorFormUs = 500000;  // nodes are switched on after the network formed
constexpr TimeUs kJoinStaggerUs = 29000;
// mac_mode bsn: one association at a time through the 7.68 ms CAP (request,
// macResponseWaitTime 491.52 ms, poll, response, network key, all in CAPs
// 61.44 ms apart); 29 ms apart, their frames queue up at the coordinator,
// responses miss the device's wait and the nodes retry for seconds.
constexpr TimeUs kBsnJoinStaggerUs = 300000;
constexpr uint64_t kCoordinatorIeee = 0x00124b0000c00001ULL;
constexpr uint64_t kNodeIeeeBase = 0x00124b0000a00000ULL;
// Path loss that stands for "no link" during a blackout fault.
constexpr double kBlackoutLossDb = 300.0;
constexpr uint64_t kInterfererStreamBase = 7000;

// A segment's true motion, standing still (the pose at walking time 0)
// for the first standSeconds.
class SegmentTruth final : public node::TruthProvider {
 public:
  SegmentTruth(const BodyModel& aBody, const Placement& aPlacement, double aStandSeconds)
      : mBody(aBody), mPlacement(aPlacement), mStandSeconds(aStandSeconds) {}
  node::TruthState GetTruth(TimeUs aTime) const override {
    const double t = static_cast<double>(aTime) * 1e-6 - mStandSeconds;
    if (t <= 0.0) {
      node::TruthState state;
      state.orientation = mBody.SegmentOrientation(mPlacement.segment, 0.0);
      return state;  // at rest: no rotation rate, no acceleration
    }
    return mBody.SensorTruth(mPlacement, t);
  }
  Eigen::Quaterniond Orientation(double aSeconds) const {
    return mBody.SegmentOrientation(mPlacement.segment, std::max(0.0, aSeconds - mStandSeconds));
  }
  Eigen::Vector3d Position(double aSeconds) const {
    return mBody.PointPosition(mPlacement, std::max(0.0, aSeconds - mStandSeconds));
  }

 private:
  const BodyModel& mBody;
  Placement mPlacement;
  double mStandSeconds;
};

struct ByteSink final : coordinator::HostLinkSink {
  std::vector<uint8_t> pending;
  std::vector<uint8_t> all;
  size_t Write(ByteView aBytes) override {
    pending.insert(pending.end(), aBytes.data, aBytes.data + aBytes.size);
    all.insert(all.end(), aBytes.data, aBytes.data + aBytes.size);
    return aBytes.size;
  }
};

phy::Position ToPhy(const Eigen::Vector3d& aP) { return phy::Position{aP.x(), aP.y(), aP.z()}; }

Eigen::Quaterniond ToEigen(const host::Quaternion& aQ) {
  return Eigen::Quaterniond(aQ.w, aQ.x, aQ.y, aQ.z).normalized();
}

bsn_StreamMode ToStreamMode(BodyStreamMode aMode) {
  switch (aMode) {
    case BodyStreamMode::kRaw: return bsn_StreamMode_STREAM_MODE_RAW;
    case BodyStreamMode::kBoth: return bsn_StreamMode_STREAM_MODE_BOTH;
    case BodyStreamMode::kOrientation: break;
  }
  return bsn_StreamMode_STREAM_MODE_ORIENTATION;
}

// 2.4 GHz O-QPSK channel page 0: channels 11-26 (802.15.4-2006 6.1.2).
constexpr uint32_t kChannelPage0Mask = 0x07fff800;

uint32_t ChannelMask(const BodyNetworkConfig& aConfig) {
  return aConfig.channelMask != 0 ? aConfig.channelMask : 1u << aConfig.channel;
}

// Counts airtime on the channel the coordinator formed on (known once it
// formed when it had several to choose from).
class FormedChannelAirtime final : public phy::MediumObserver {
 public:
  explicit FormedChannelAirtime(uint8_t aChannel) : mChannel(aChannel), mMeter(aChannel) {}
  void SetChannel(uint8_t aChannel) {
    if (aChannel != mChannel) mMeter = AirtimeMeter(aChannel);
    mChannel = aChannel;
  }
  void HandleTxStart(const phy::TxTrace& aTx) override {
    if (mChannel != 0) mMeter.HandleTxStart(aTx);
  }
  bool ObservesRxOutcomes() const override { return false; }
  TimeUs Airtime() const { return mMeter.Airtime(); }
  uint64_t Frames() const { return mMeter.Frames(); }

 private:
  uint8_t mChannel;
  AirtimeMeter mMeter;
};

void Validate(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions) {
  if (aConfig.nodes.empty()) throw std::invalid_argument("body network: no nodes");
  if (aConfig.seconds <= 0.0) throw std::invalid_argument("body network: seconds must be > 0");
  if (aConfig.channel < 11 || aConfig.channel > 26) throw std::invalid_argument("body network: channel 11..26");
  if ((aConfig.channelMask & ~kChannelPage0Mask) != 0) {
    throw std::invalid_argument("body network: the channel mask may hold only channels 11..26");
  }
  for (const BodyNodeSpec& node : aConfig.nodes) {
    if (!(std::fabs(node.crystalPpm) <= kMaxCrystalPpm)) {
      throw std::invalid_argument("body network: " + node.label + " crystal_ppm out of [-200, 200]");
    }
  }
  for (const FaultConfig& fault : aOptions.faults) {
    const bool needsNode = fault.kind != FaultKind::kCoordinatorRestart;
    if (needsNode && (fault.node < 1 || static_cast<size_t>(fault.node) > aConfig.nodes.size())) {
      throw std::invalid_argument("body network: fault node " + std::to_string(fault.node) + " is not one of 1.." +
                                  std::to_string(aConfig.nodes.size()));
    }
    if (fault.at < 0.0 || fault.duration <= 0.0) {
      throw std::invalid_argument("body network: a fault needs at >= 0 and duration > 0");
    }
  }
}

}  // namespace

BodyNetworkConfig LowerBody7Preset() {
  BodyNetworkConfig config;
  const BodyDimensions body;
  const Eigen::Vector3d front(0.05, 0, 0);
  auto at = [&](const char* aLabel, Segment aSegment, double aDown) {
    config.nodes.push_back({aLabel, Placement{aSegment, front + Eigen::Vector3d(0, 0, -aDown)}});
  };
  at("pelvis", Segment::kPelvis, 0.0);
  at("thigh_l", Segment::kLeftThigh, 0.5 * body.ThighM());
  at("thigh_r", Segment::kRightThigh, 0.5 * body.ThighM());
  at("shank_l", Segment::kLeftShank, 0.5 * body.ShankM());
  at("shank_r", Segment::kRightShank, 0.5 * body.ShankM());
  at("foot_l", Segment::kLeftFoot, 0.0);
  at("foot_r", Segment::kRightFoot, 0.0);
  return config;
}

struct BodyNetwork::Impl {
  // Decoded samples of one node, by short address.
  struct Decoded {
    std::vector<TimedQuaternion> samples;
    std::vector<double> latencyMs;
    uint64_t lost = 0;
    int64_t maxClockErrorUs = 0;
    std::vector<double> clockErrorsUs;  // mac_mode bsn: |stamp - true acquisition instant| per sample
  };
  // What a node did in boots that a reboot fault ended.
  struct PastBoots {
    uint64_t samplesTaken = 0;
    uint64_t framesSent = 0;
    uint64_t macRetries = 0;
    uint32_t reboots = 0;
    uint16_t shortAddress = 0xffff;  // before the last reboot
  };

  Impl(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions)
      : config(aConfig),
        options(aOptions),
        scheduler(aConfig.seed),
        medium(scheduler, aConfig.seed),
        body(MakeBodyModel(aConfig)),
        coordinatorTruth(body, aConfig.coordinator, aConfig.standSeconds),
        airtime(ChannelMask(aConfig) == (1u << aConfig.channel) ? aConfig.channel : 0),
        decoder([this](const host::Event& aEvent) { HandleEvent(aEvent); }),
        tick(scheduler, &Timer::Member<Impl, &Impl::HandleTick>, this),
        joinTimer(scheduler, &Timer::Member<Impl, &Impl::HandleJoinTimer>, this) {
    if (aConfig.channelModel) {
      medium.SetPropagationModel(CreateChannelModel(*aConfig.channelModel, aConfig.seed));
      radioConfig = MakeRadioConfig(*aConfig.channelModel, aConfig.channel, aConfig.txPowerDbm);
    } else {
      medium.SetPropagationModel(std::make_unique<phy::OnBodyCm3Model>(phy::OnBodyCm3Params{}, aConfig.seed));
    }
    medium.AddObserver(&airtime);
    if (!options.pcapPath.empty()) {
      sniffer = std::make_unique<phy::PcapSniffer>(medium, options.pcapPath);
      if (!sniffer->Ok()) throw std::runtime_error("cannot write pcap '" + options.pcapPath + "'");
    }
    radioConfig.txPowerDbm = aConfig.txPowerDbm;
    coordinatorRadio = std::make_unique<phy::SimRadio>(medium, ToPhy(coordinatorTruth.Position(0)), radioConfig);
    StartCoordinator();
    for (size_t i = 0; i < config.nodes.size(); ++i) {
      flash.push_back(std::make_unique<SimFlash>());
      truths.push_back(std::make_unique<SegmentTruth>(body, config.nodes[i].placement, config.standSeconds));
      nodes.push_back(MakeNode(i));
    }
    past.resize(nodes.size());
    if (!config.recordPath.empty()) recording = std::make_unique<host::RecordingWriter>(config.recordPath);
    interference =
        std::make_unique<InterferenceSources>(scheduler, medium, options.interference, config.seed, kInterfererStreamBase);
    for (const FaultConfig& fault : options.faults) AddFault(fault);
    tick.StartIn(kPositionUpdateUs);
    joinTimer.StartAt(kCoordinatorFormUs);
  }

  ~Impl() { medium.RemoveObserver(&airtime); }

  std::unique_ptr<NodeDevice> MakeNode(size_t aIndex) {
    const BodyNodeSpec& spec = config.nodes[aIndex];
    NodeDeviceConfig nodeConfig;
    nodeConfig.ieeeAddress = kNodeIeeeBase + aIndex + 1;
    nodeConfig.streamId = static_cast<uint32_t>(100 + 10 * aIndex);
    nodeConfig.channelMask = ChannelMask(config);
    nodeConfig.crystalPpm = spec.crystalPpm;
    nodeConfig.rxOnWhenIdle = !spec.rxOffWhenIdle;
    nodeConfig.radio = radioConfig;
    nodeConfig.radio.txPowerDbm = spec.txPowerDbm.value_or(config.txPowerDbm);
    nodeConfig.app.rateHz = RateHz(aIndex);
    nodeConfig.app.streamMode = ToStreamMode(spec.streamMode);
    nodeConfig.app.algorithm = spec.algorithm;
    nodeConfig.app.label = spec.label.c_str();
    nodeConfig.frameCounterStore = flash[aIndex].get();  // survives a reboot, as flash does
    nodeConfig.bsnSlots = config.macMode == BodyMacMode::kBsn;
    const double t = static_cast<double>(scheduler.Now()) * 1e-6;
    auto node = std::make_unique<NodeDevice>(scheduler, medium, ToPhy(truths[aIndex]->Position(t)), *truths[aIndex],
                                             nodeConfig);
    if (node->SettingsStatus() != Error::kNone) {
      throw std::invalid_argument("body network: node settings rejected for " + config.nodes[aIndex].label);
    }
    if (coordinator) Commission(*node, nodeConfig.ieeeAddress);
    return node;
  }

  uint16_t RateHz(size_t aIndex) const {
    return config.nodes[aIndex].rateHz != 0 ? config.nodes[aIndex].rateHz : config.rateHz;
  }

  // Security: the coordinator admits a node it was commissioned with (the
  // node's install code, as an installer would enter it).
  void Commission(NodeDevice& aNode, uint64_t aIeee) {
    IgnoreError(coordinator->App().CommissionNode(aIeee, aNode.InstallCode()));
  }

  void StartCoordinator() {
    coordinator::CoordinatorDeviceSecurity security;
    security.frameCounterStore = &coordinatorFlash;  // a restart resumes above every counter sent
    coordinator::CoordinatorBsnConfig bsn;
    bsn.schedule = config.bsnSchedule;
    coordinator = std::make_unique<coordinator::CoordinatorDevice>(
        scheduler, *coordinatorRadio, scheduler.CreateRng(1), scheduler.CreateRng(2), kCoordinatorIeee, sink, security,
        config.macMode == BodyMacMode::kBsn ? &bsn : nullptr);
    coordinator::CoordinatorConfig coordinatorConfig;
    coordinatorConfig.nlme.channelMask = ChannelMask(config);
    // After a restart it comes back on the network it saved (as firmware
    // keeps it in flash): forming anew would scan a channel its own nodes
    // keep busy and give the nodes a PAN they do not know.
    const Error status = savedNetwork ? coordinator->App().Restore(coordinatorConfig, *savedNetwork)
                                      : coordinator->App().Start(coordinatorConfig);
    if (status != Error::kNone) {
      throw std::runtime_error("body network: the coordinator did not start");
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i]) Commission(*nodes[i], kNodeIeeeBase + i + 1);
    }
  }

  // Nodes are switched on 29 ms apart (spreads their 200 ms batch phases;
  // 300 ms with mac_mode bsn), each retrying its join until it succeeds.
  void HandleJoinTimer() {
    if (nextJoin >= nodes.size()) return;
    if (nodes[nextJoin]) IgnoreError(nodes[nextJoin]->Join());
    ++nextJoin;
    if (nextJoin < nodes.size()) {
      joinTimer.StartIn(config.macMode == BodyMacMode::kBsn ? kBsnJoinStaggerUs : kJoinStaggerUs);
    }
  }

  void AddFault(const FaultConfig& aFault) {
    std::function<void(bool)> action;
    const size_t index = static_cast<size_t>(std::max(aFault.node, 1) - 1);
    switch (aFault.kind) {
      case FaultKind::kBlackout:
        action = [this, index](bool aDown) { SetBlackout(index, aDown); };
        break;
      case FaultKind::kNodeReboot:
        action = [this, index](bool aDown) { PowerNode(index, !aDown); };
        break;
      case FaultKind::kCoordinatorRestart:
        action = [this](bool aDown) { PowerCoordinator(!aDown); };
        break;
    }
    faults.push_back(std::make_unique<FaultAction>(scheduler, std::move(action)));
    faults.back()->Schedule(static_cast<TimeUs>(aFault.at * 1e6),
                            static_cast<TimeUs>((aFault.at + aFault.duration) * 1e6));
  }

  void SetBlackout(size_t aIndex, bool aDown) {
    blackout.resize(nodes.size(), false);
    blackout[aIndex] = aDown;
    ApplyBlackout(aIndex);
  }
  void ApplyBlackout(size_t aIndex) {
    if (!nodes[aIndex] || aIndex >= blackout.size()) return;
    const uint32_t a = coordinatorRadio->NodeId();
    const uint32_t b = nodes[aIndex]->Radio().NodeId();
    if (blackout[aIndex]) {
      medium.SetLinkPathLoss(a, b, kBlackoutLossDb);
    } else {
      medium.ClearLinkPathLoss(a, b);
    }
  }

  // A reboot is a power cycle: the node (radio, MAC, NWK, app state) is
  // gone while off and comes back as a fresh device that joins again.
  void PowerNode(size_t aIndex, bool aOn) {
    if (!aOn) {
      if (!nodes[aIndex]) return;
      const node::NodeAppCounters& counters = nodes[aIndex]->App().GetCounters();
      past[aIndex].samplesTaken += counters.samplesTaken;
      past[aIndex].framesSent += FramesSent(counters);
      past[aIndex].macRetries += nodes[aIndex]->Mac().Counters().txRetries;
      ++past[aIndex].reboots;
      past[aIndex].shortAddress = nodes[aIndex]->ShortAddress();
      nodes[aIndex].reset();
      return;
    }
    if (nodes[aIndex]) return;
    nodes[aIndex] = MakeNode(aIndex);
    ApplyBlackout(aIndex);
    if (aIndex < nextJoin) IgnoreError(nodes[aIndex]->Join());
  }

  // A coordinator restart loses its node table and network state; the
  // radio (and its place on the medium) stays.
  void PowerCoordinator(bool aOn) {
    if (!aOn) {
      if (!coordinator) return;
      if (coordinator->App().IsFormed()) savedNetwork = coordinator->App().Network();
      AccumulateCoordinatorFrames();
      coordinator.reset();
      IgnoreError(coordinatorRadio->Sleep());
      return;
    }
    if (!coordinator) StartCoordinator();
  }

  static uint64_t FramesSent(const node::NodeAppCounters& aCounters) {
    return uint64_t{aCounters.orientationBatchesSent} + aCounters.rawBatchesSent + aCounters.calibrationStatesSent +
           aCounters.statusesSent + aCounters.infosSent + aCounters.responsesSent;
  }

  void AccumulateCoordinatorFrames() {
    for (const coordinator::NodeRecord& record : coordinator->App().Nodes()) {
      if (record.inUse) pastFramesReceived[record.shortAddress] += record.framesReceived;
    }
  }

  // Moves the radios with the body and hands the host-link bytes on.
  void HandleTick() {
    const double t = static_cast<double>(scheduler.Now()) * 1e-6;
    if (coordinator && coordinator->App().IsFormed()) {
      airtime.SetChannel(coordinator->App().Channel());
      networkEpoch = scheduler.Now() - coordinator->App().NetworkTime();
    }
    coordinatorRadio->SetPosition(ToPhy(coordinatorTruth.Position(t)));
    for (size_t i = 0; i < nodes.size(); ++i) {
      if (nodes[i]) nodes[i]->Radio().SetPosition(ToPhy(truths[i]->Position(t)));
    }
    Deliver();
    tick.StartIn(kPositionUpdateUs);
  }

  // A sample's stamp in virtual time: nonbeacon nodes stamp their own
  // clock (virtual time plus their crystal error), BSN nodes the
  // coordinator's network time (virtual time since it formed).
  TimeUs StampToVirtual(TimeUs aStamp) const {
    return config.macMode == BodyMacMode::kBsn ? aStamp + networkEpoch : aStamp;
  }

  void Deliver() {
    if (sink.pending.empty()) return;
    const ByteView bytes(sink.pending.data(), sink.pending.size());
    decoder.Feed(scheduler.Now(), bytes);
    if (recording) recording->Write(scheduler.Now(), bytes);
    if (handler) handler(scheduler.Now(), bytes);
    sink.pending.clear();
  }

  void HandleEvent(const host::Event& aEvent) {
    const auto* sample = std::get_if<host::OrientationSample>(&aEvent);
    if (sample == nullptr) return;
    Decoded& d = decoded[sample->header.shortAddress];
    if (sample->header.flags & host::kSampleLost) {
      ++d.lost;
      return;
    }
    const TimeUs stamp = StampToVirtual(sample->header.networkTimeUs);
    d.samples.push_back({stamp, ToEigen(sample->quaternion)});
    // How far the stamp is from the true time the sample was taken: the
    // node's crystal error accumulated since it was powered (a nonbeacon
    // node's stamp is its own clock's reading at the sample).
    // A BSN node's stamp is the coordinator's rebuilt t(0) + index x
    // period: its error is against the instant the node truly took that
    // sample index (the node samples on the disciplined network clock).
    for (const std::unique_ptr<NodeDevice>& node : nodes) {
      if (!node || !node->IsJoined() || node->ShortAddress() != sample->header.shortAddress) continue;
      TimeUs acquired = 0;
      if (config.macMode != BodyMacMode::kBsn) {
        acquired = node->LocalClock().ToTrue(stamp);
      } else if (!node->SlotSampleInstants().InstantOf(sample->header.sampleIndex, acquired)) {
        continue;
      }
      const TimeUs error = stamp - acquired;
      const TimeUs magnitude = error < 0 ? -error : error;
      d.maxClockErrorUs = std::max<int64_t>(d.maxClockErrorUs, magnitude);
      if (config.macMode == BodyMacMode::kBsn) d.clockErrorsUs.push_back(static_cast<double>(magnitude));
    }
    // Latency: host receive time (virtual) minus the sample's time.
    d.latencyMs.push_back(static_cast<double>(scheduler.Now() - stamp) * 1e-3);
  }

  BodyNetworkResult Summarise();

  BodyNetworkConfig config;
  BodyRunOptions options;
  VirtualScheduler scheduler;
  phy::Medium medium;
  BodyModel body;
  SegmentTruth coordinatorTruth;
  FormedChannelAirtime airtime;
  std::unique_ptr<phy::PcapSniffer> sniffer;
  phy::SimRadioConfig radioConfig;
  std::unique_ptr<phy::SimRadio> coordinatorRadio;
  ByteSink sink;
  SimFlash coordinatorFlash;
  std::optional<nwk::NetworkParameters> savedNetwork;  // what the coordinator keeps in flash once formed
  std::vector<std::unique_ptr<SimFlash>> flash;  // per node, outlives its NodeDevice
  std::unique_ptr<coordinator::CoordinatorDevice> coordinator;
  std::vector<std::unique_ptr<SegmentTruth>> truths;
  std::vector<std::unique_ptr<NodeDevice>> nodes;
  std::vector<PastBoots> past;
  std::vector<bool> blackout;
  std::map<uint16_t, uint64_t> pastFramesReceived;
  std::map<uint16_t, Decoded> decoded;
  host::HostLinkDecoder decoder;
  std::unique_ptr<host::RecordingWriter> recording;
  std::unique_ptr<InterferenceSources> interference;
  std::vector<std::unique_ptr<FaultAction>> faults;
  HostLinkHandler handler;
  Timer tick;
  Timer joinTimer;
  size_t nextJoin = 0;
  TimeUs networkEpoch = 0;  // virtual time at network time 0 (when the coordinator formed)
  bool finished = false;
  std::chrono::steady_clock::time_point wallStart = std::chrono::steady_clock::now();
};

BodyNetworkResult BodyNetwork::Impl::Summarise() {
  BodyNetworkResult result;
  result.macMode = config.macMode == BodyMacMode::kBsn ? "bsn" : "nonbeacon";
  if (coordinator && coordinator->BsnStreams() != nullptr && coordinator->BsnStreams()->Schedule() != nullptr) {
    const mac::BsnStreamCoordinator& schedule = *coordinator->BsnStreams()->Schedule();
    result.bsnSecured = schedule.Plan().Config().secured;
    result.bsnSlotFrames = schedule.Counters().frames;
    result.bsnSecurityFailures = schedule.Counters().securityFailures;
    result.bsnReplayed = schedule.Counters().replayed;
  }
  const int64_t fromUs = static_cast<int64_t>(config.kneeFromSeconds * 1e6);
  std::map<std::string, size_t> byLabel;
  std::vector<double> allLatencies;
  std::map<uint16_t, uint64_t> framesReceived = pastFramesReceived;
  if (coordinator) {
    for (const coordinator::NodeRecord& record : coordinator->App().Nodes()) {
      if (record.inUse) framesReceived[record.shortAddress] += record.framesReceived;
    }
  }
  for (size_t i = 0; i < nodes.size(); ++i) {
    BodyNodeResult r;
    r.label = config.nodes[i].label;
    r.samplesExpected = past[i].samplesTaken;
    r.framesSent = past[i].framesSent;
    r.macRetries = past[i].macRetries;
    r.reboots = past[i].reboots;
    r.crystalPpm = config.nodes[i].crystalPpm;
    if (nodes[i]) {
      r.joined = nodes[i]->IsJoined();
      r.shortAddress = nodes[i]->IsJoined() ? nodes[i]->ShortAddress() : past[i].shortAddress;
      r.samplesExpected += nodes[i]->App().GetCounters().samplesTaken;
      r.framesSent += FramesSent(nodes[i]->App().GetCounters());
      r.macRetries += nodes[i]->Mac().Counters().txRetries;
      if (config.macMode == BodyMacMode::kBsn) {
        const mac::BsnDeviceCounters& slots = nodes[i]->SlotLink().DeviceCounters();
        r.slotFrames = slots.sent;
        r.slotRetransmissions = slots.retransmitted;
        r.framesSent += slots.sent + slots.spareBatches;  // retransmissions are copies, spare batches new
        const node::SlotStreamClient& stream = nodes[i]->StreamClient();
        r.stream = node::StreamStatusToString(stream.Status());
        if (stream.Status() == bsn_StreamStatus_STREAM_STATUS_ADMITTED) r.bsnStream = stream.LastResponse().stream;
      }
    }
    const Decoded& d = decoded[r.shortAddress];
    r.samplesReceived = d.samples.size();
    r.samplesLost = d.lost;
    r.maxClockErrorMs = static_cast<double>(d.maxClockErrorUs) * 1e-3;
    r.clockErrorMaxUs = static_cast<double>(d.maxClockErrorUs);
    r.clockErrorP50Us = Percentile(d.clockErrorsUs, 0.50);
    r.clockErrorP99Us = Percentile(d.clockErrorsUs, 0.99);
    r.deliveredPercent = r.samplesExpected == 0 ? 0.0
                                                : 100.0 * static_cast<double>(r.samplesReceived) /
                                                      static_cast<double>(r.samplesExpected);
    if (coordinator) {
      for (const coordinator::NodeRecord& record : coordinator->App().Nodes()) {
        if (!record.inUse || record.shortAddress != r.shortAddress || record.framesReceived == 0) continue;
        r.hasLink = true;
        r.rssiDbm = record.rssiDbm;
        r.lqi = record.lqi;
      }
    }
    r.latencyP50Ms = Percentile(d.latencyMs, 0.50);
    r.latencyP99Ms = Percentile(d.latencyMs, 0.99);
    allLatencies.insert(allLatencies.end(), d.latencyMs.begin(), d.latencyMs.end());
    const Eigen::Vector3d rms =
        RmsRollPitchYawDeg(d.samples, fromUs, [&](double aSeconds) { return truths[i]->Orientation(aSeconds); });
    r.rmsRollDeg = rms.x();
    r.rmsPitchDeg = rms.y();
    r.rmsYawDeg = rms.z();
    result.samplesExpected += r.samplesExpected;
    result.samplesReceived += r.samplesReceived;
    result.framesSent += r.framesSent;
    result.framesDelivered += framesReceived[r.shortAddress];
    byLabel[r.label] = i;
    result.nodes.push_back(r);
  }
  result.deliveryRatio = result.samplesExpected == 0 ? 0.0
                                                     : static_cast<double>(result.samplesReceived) /
                                                           static_cast<double>(result.samplesExpected);
  if (!allLatencies.empty()) {
    result.latencyMeanMs =
        std::accumulate(allLatencies.begin(), allLatencies.end(), 0.0) / static_cast<double>(allLatencies.size());
  }
  result.latencyP99Ms = Percentile(allLatencies, 0.99);
  auto knee = [&](const char* aThigh, const char* aShank, size_t& aPairs) {
    aPairs = 0;
    if (!byLabel.count(aThigh) || !byLabel.count(aShank)) return 0.0;
    const size_t a = byLabel[aThigh], b = byLabel[aShank];
    const int64_t halfPeriodUs = 500000 / RateHz(a);
    return KneeRmsDeg(decoded[result.nodes[a].shortAddress].samples, decoded[result.nodes[b].shortAddress].samples,
                      fromUs, halfPeriodUs, aPairs, [&](int64_t aThighUs, int64_t aShankUs) {
                        return BodyModel::KneeFlexionDeg(truths[a]->Orientation(aThighUs * 1e-6),
                                                         truths[b]->Orientation(aShankUs * 1e-6));
                      });
  };
  result.kneeRmsErrorLeftDeg = knee("thigh_l", "shank_l", result.kneePairsLeft);
  result.kneeRmsErrorRightDeg = knee("thigh_r", "shank_r", result.kneePairsRight);
  result.simSeconds = static_cast<double>(scheduler.Now()) * 1e-6;
  result.channelUtilisation =
      scheduler.Now() > 0 ? static_cast<double>(airtime.Airtime()) / static_cast<double>(scheduler.Now()) : 0.0;
  result.airFrames = airtime.Frames();
  result.formed = coordinator && coordinator->App().IsFormed();
  result.channel = result.formed ? coordinator->App().Channel() : 0;
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  result.hostLinkBytes = sink.all;
  return result;
}

BodyNetwork::BodyNetwork(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions) {
  Validate(aConfig, aOptions);
  mImpl = std::make_unique<Impl>(aConfig, aOptions);
}

BodyNetwork::~BodyNetwork() = default;

void BodyNetwork::SetHostLinkHandler(HostLinkHandler aHandler) { mImpl->handler = std::move(aHandler); }

void BodyNetwork::InjectHostBytes(ByteView aBytes) {
  if (mImpl->coordinator) mImpl->coordinator->App().FeedHostBytes(aBytes);  // a restarting coordinator hears nothing
}

void BodyNetwork::RunUntil(TimeUs aTime) { mImpl->scheduler.RunUntil(std::min(aTime, End())); }

TimeUs BodyNetwork::Now() const { return mImpl->scheduler.Now(); }

TimeUs BodyNetwork::End() const { return static_cast<TimeUs>(mImpl->config.seconds * 1e6); }

size_t BodyNetwork::NodeCount() const { return mImpl->nodes.size(); }

NodeDevice& BodyNetwork::Node(size_t aIndex) {
  if (aIndex >= mImpl->nodes.size() || !mImpl->nodes[aIndex]) throw std::out_of_range("body network: no such node");
  return *mImpl->nodes[aIndex];
}

coordinator::CoordinatorDevice& BodyNetwork::Coordinator() {
  if (!mImpl->coordinator) throw std::logic_error("body network: the coordinator is off");
  return *mImpl->coordinator;
}

BodyNetworkResult BodyNetwork::Finish() {
  if (mImpl->finished) throw std::logic_error("body network: Finish() called twice");
  mImpl->finished = true;
  mImpl->tick.Stop();
  mImpl->interference->StopAll();
  mImpl->Deliver();
  if (mImpl->recording) mImpl->recording->Close();
  if (mImpl->sniffer) {
    mImpl->sniffer->Flush();
    if (!mImpl->sniffer->Ok()) throw std::runtime_error("write to pcap '" + mImpl->options.pcapPath + "' failed");
  }
  return mImpl->Summarise();
}

BodyNetworkResult RunBodyNetwork(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions) {
  BodyNetwork network(aConfig, aOptions);
  constexpr TimeUs kProgressStep = 100000;
  while (!network.Done()) {
    network.RunUntil(network.Now() + kProgressStep);
    if (aOptions.progress) {
      aOptions.progress(static_cast<double>(network.Now()) / static_cast<double>(network.End()));
    }
  }
  return network.Finish();
}

}  // namespace bsn::sim
