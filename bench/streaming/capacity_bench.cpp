#include "capacity_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "bsn/app/delta_batch.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/bsn_stream_coordinator.hpp"
#include "bsn/mac/beacon/bsn_stream_device.hpp"
#include "bsn/mac/beacon/gts_device.hpp"
#include "bsn/mac/beacon/gts_manager.hpp"
#include "bsn/mac/beacon/slotted_csma_ca.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::bench {
namespace {

using namespace bsn::mac;

constexpr PanId kPan = 0x0b5e;
constexpr uint8_t kChannel = 20;
constexpr double kLinkLossDb = 60.0;  // every link: SINR errors negligible, the frame error rate dominates
constexpr TimeUs kLatencyBoundUs = 100 * TimeUs{1000};
constexpr double kDeliveryTarget = 0.999;
constexpr TimeUs kNonbeaconBatchWindowUs = 50 * TimeUs{1000};  // nonbeacon: batch <= 50 ms of samples
constexpr uint8_t kSecurityOctets = kBsnSecurityOverhead;
// Secured runs: the network key (key id mode 0) and node k's extended address.
constexpr uint8_t kNetworkKey[crypto::kAesKeySize] = {0x42, 0x53, 0x4e, 0x20, 0x63, 0x61, 0x70, 0x61,
                                                      0x63, 0x69, 0x74, 0x79, 0x20, 0x6b, 0x65, 0x79};
ExtendedAddress NodeExtendedAddress(uint32_t aIndex) { return 0x00124b0000001000ull + aIndex; }

// A node's sampling: sample k is acquired at phase + k * period (simulator truth).
struct SampleClock {
  TimeUs phase = 0;
  TimeUs period = 0;
  TimeUs At(uint32_t aIndex) const { return phase + static_cast<TimeUs>(aIndex) * period; }
  // Samples acquired at or before aTime.
  uint32_t CountAt(TimeUs aTime) const {
    return aTime < phase ? 0u : static_cast<uint32_t>((aTime - phase) / period + 1);
  }
};

// Is the batch of aNode starting at sample aFirst one of the worst-case
// bursts? A fixed hash: the same batches in every run and mode.
bool IsBurst(const BatchSizeModel& aSize, uint32_t aNode, uint32_t aFirst) {
  if (aSize.burstEvery == 0) return false;
  uint32_t h = aNode * 0x9E3779B1u ^ aFirst * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return h % aSize.burstEvery == 0;
}

uint8_t BatchOctets(const BatchSizeModel& aSize, uint32_t aCount, bool aBurst = false) {
  const size_t linear = aSize.headerOctets + aSize.firstOctets + (aCount - 1) * aSize.deltaOctets;
  // The delta batch's length prefix grows to 2 octets from 22 samples on.
  const size_t worst = app::CalculateDeltaBatchMaxSize(aCount) - aSize.omittedHeaderOctets;
  const size_t octets = aSize.worstCaseFloor || aBurst ? std::max(linear, worst) : linear;
  return static_cast<uint8_t>(octets > 255 ? 255 : octets);
}

// Octets of node aNode's batch of aCount samples from aFirst: from the
// measured trace when there is one, else the model.
uint8_t NodeBatchOctets(const BatchSizeModel& aSize, uint32_t aNode, uint32_t aFirst, uint32_t aCount) {
  if (aSize.trace != nullptr) return aSize.trace->NodeBatchOctets(aNode, aFirst, aCount);
  return BatchOctets(aSize, aCount, IsBurst(aSize, aNode, aFirst));
}

// Most of aPending samples from aFirst that fit in aRoom octets (0: none).
uint32_t SamplesThatFit(const BatchSizeModel& aSize, uint32_t aNode, uint32_t aFirst, uint32_t aPending,
                        size_t aRoom) {
  uint32_t count = std::min(aPending, kMaxTraceBatch);
  while (count > 0 && NodeBatchOctets(aSize, aNode, aFirst, count) > aRoom) --count;
  return count;
}

// MSDU of a batch: first index (4 octets), count, node; the rest filler to
// the size model (the capacity depends on the size, not on the values). A
// batch shorter than those 6 octets (a 1-sample remainder of the overflow
// rule can be 5) goes out as 6: at most one octet's airtime too much.
constexpr size_t kBenchBatchTagOctets = 6;
uint8_t WriteBatchMsdu(const BatchSizeModel& aSize, uint32_t aNode, uint32_t aFirst, uint32_t aCount, uint8_t aPad,
                       uint8_t* aOut, size_t aRoom) {
  const uint8_t octets = NodeBatchOctets(aSize, aNode, aFirst, aCount);
  if (octets == kTraceUnencodable) return 0;
  const size_t length = std::max<size_t>(octets, kBenchBatchTagOctets) + aPad;
  if (length > aRoom) return 0;
  std::memset(aOut, 0, length);
  std::memcpy(aOut, &aFirst, 4);
  aOut[4] = static_cast<uint8_t>(aCount);
  aOut[5] = static_cast<uint8_t>(aNode);
  return static_cast<uint8_t>(length);
}

// What the coordinator side saw, per sample of the measured window.
struct Tally {
  TimeUs windowStart = 0;
  TimeUs windowEnd = 0;
  std::vector<SampleClock> clocks;
  std::vector<std::vector<bool>> seen;
  std::vector<TimeUs> latencies;
  uint64_t duplicates = 0;

  void Init(uint32_t aNodes, uint32_t aRateHz, TimeUs aEnd, Rng& aRng) {
    const TimeUs period = kUsPerSecond / aRateHz;
    for (uint32_t i = 0; i < aNodes; ++i) {
      SampleClock clock;
      clock.period = period;
      clock.phase = static_cast<TimeUs>(aRng.Uniform(static_cast<uint32_t>(period)));
      clocks.push_back(clock);
      seen.emplace_back(clock.CountAt(aEnd) + 16, false);
    }
  }
  void Deliver(ByteView aMsdu, TimeUs aNow) {
    if (aMsdu.size < 6) return;
    uint32_t first = 0;
    std::memcpy(&first, aMsdu.data, 4);
    const uint32_t count = aMsdu.data[4];
    const uint32_t node = aMsdu.data[5];
    if (node >= clocks.size()) return;
    for (uint32_t i = first; i < first + count && i < seen[node].size(); ++i) {
      const TimeUs at = clocks[node].At(i);
      if (seen[node][i]) {
        ++duplicates;
        continue;
      }
      seen[node][i] = true;
      if (at >= windowStart && at < windowEnd) latencies.push_back(aNow - at);
    }
  }
  void Finish(CapacityRunResult& aResult) {
    for (size_t node = 0; node < clocks.size(); ++node) {
      for (uint32_t i = clocks[node].CountAt(windowStart - 1); i < clocks[node].CountAt(windowEnd - 1); ++i) ++aResult.samples;
    }
    aResult.delivered = latencies.size();
    aResult.deliveryRatio = aResult.samples ? static_cast<double>(aResult.delivered) / static_cast<double>(aResult.samples) : 0;
    if (!latencies.empty()) {
      std::sort(latencies.begin(), latencies.end());
      // p99 over the samples of the window, undelivered ones counting as infinite.
      const size_t rank = static_cast<size_t>(std::ceil(0.99 * static_cast<double>(aResult.samples)));
      aResult.p99LatencyMs = rank == 0 || rank > latencies.size()
                                 ? INFINITY
                                 : static_cast<double>(latencies[rank - 1]) / 1000.0;
    }
    aResult.duplicates = duplicates;
  }
};

// Airtime of every frame that started inside the window.
struct AirMeter : phy::MediumObserver {
  TimeUs windowStart = 0, windowEnd = 0;
  TimeUs busy = 0;
  void HandleTxEnd(const phy::TxTrace& aTx, bool) override {
    if (aTx.isFrame && aTx.start >= windowStart && aTx.start < windowEnd) busy += aTx.end - aTx.start;
  }
};

// ---------------------------------------------------------------- bsn mode

// Retransmission slots reserved per superframe: the expected resends (a lost
// batch, or a lost beacon's ACK) of a full schedule with margin.
uint8_t RetxSlotsFor(double aFrameErrorRate) { return aFrameErrorRate > 0.02 ? 4 : 2; }

struct SchedulerClock : NetworkTimeSource {
  TimeUs LocalTimeAt(TimeUs aSchedulerTime) const override { return aSchedulerTime; }
};

struct BsnCoordinatorNode : phy::RadioObserver, BsnStreamObserver {
  BsnCoordinatorNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, const BsnScheduleConfig& aConfig, Tally& aTally)
      : scheduler(aScheduler),
        radio(aMedium, phy::Position{0, 0, 0}),
        beacons(aScheduler, radio, 0),
        schedule(aScheduler, kPan, aConfig, *this),
        tally(aTally) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
    beacons.SetTimeSource(&clock);
    beacons.SetBeaconContent(&schedule);
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override { (void)beacons.HandleTxDone(aStatus, aSfdTime); }
  void HandleRxDone(const phy::RxFrame& aFrame) override { (void)schedule.HandleRxFrame(aFrame); }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
  void HandleBatch(uint8_t, ShortAddress, uint8_t, ByteView aMsdu) override { tally.Deliver(aMsdu, scheduler.Now()); }
  void HandleBatchesLost(uint8_t, uint8_t, uint8_t) override {}  // counted as undelivered samples

  VirtualScheduler& scheduler;
  phy::SimRadio radio;
  SchedulerClock clock;
  BeaconTransmitter beacons;
  BsnStreamCoordinator schedule;
  crypto::SoftwareAesEngine aes;
  Tally& tally;
};

struct BsnDeviceNode : phy::RadioObserver, BeaconTrackerObserver, BsnBatchSource {
  BsnDeviceNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition, uint32_t aIndex,
                const SampleClock& aClock, const BatchSizeModel& aSize, uint32_t aMaxPerBatch, uint8_t aBeaconOrder)
      : radio(aMedium, aPosition),
        tracker(aScheduler, *this),
        device(aScheduler, radio, *this),
        index(aIndex),
        clock(aClock),
        size(aSize),
        maxPerBatch(aMaxPerBatch),
        beaconOrder(aBeaconOrder) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override { (void)device.HandleTxDone(aStatus, aSfdTime); }
  void HandleRxDone(const phy::RxFrame& aFrame) override { (void)tracker.HandleRxFrame(aFrame); }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
  void HandleBeaconNotify(const TrackedBeacon& aBeacon) override { device.HandleBeacon(aBeacon); }
  void HandleSyncLoss(Status) override { tracker.Start(kPan, 0x0000, beaconOrder); }
  void WriteBatch(TimeUs aCloseTime, MutableByteView aOut, uint8_t& aLength) override {
    aLength = 0;
    const uint32_t upTo = clock.CountAt(aCloseTime);
    acquired = std::max(acquired, upTo);
    if (upTo <= next) return;
    // The first batch holds at most one interval's samples: anything older
    // was acquired before the node had a slot and is not offered.
    if (!started && upTo - next > maxPerBatch) next = upTo - maxPerBatch;
    started = true;
    // Overflow rule: what does not fit the slot's room waits for the next
    // batch (a spare retransmission slot or the next data slot).
    const uint32_t count = SamplesThatFit(size, index, next, upTo - next, aOut.size);
    if (count == 0) return;
    aLength = WriteBatchMsdu(size, index, next, count, 0, aOut.data, aOut.size);
    if (aLength != 0) next += count;
  }
  bool HasBacklog() const override { return next < acquired; }

  phy::SimRadio radio;
  BeaconTracker tracker;
  BsnStreamDevice device;
  uint32_t index;
  SampleClock clock;
  BatchSizeModel size;
  uint32_t maxPerBatch;
  uint8_t beaconOrder;
  uint32_t next = 0;
  uint32_t acquired = 0;
  bool started = false;
  crypto::SoftwareAesEngine aes;
  OutgoingFrameCounter frameCounter;
};

uint32_t AdmissionOctets(const BatchSizeTrace& aTrace, uint32_t aSamples, double aQuantile) {
  const BatchSizeStats stats = MeasureBatchSizes(aTrace, aSamples);
  return aQuantile >= 0.99 ? stats.p99 : aQuantile >= 0.90 ? stats.p90 : stats.p50;
}

BsnScheduleConfig BsnConfigFor(const CapacityRun& aRun) {
  BsnScheduleConfig config;
  config.beaconOrder = aRun.beaconOrder;
  config.secured = aRun.secured;
  config.standardIfs = aRun.standardIfs;
  config.retxSlots = aRun.retxSlots >= 0 ? static_cast<uint8_t>(aRun.retxSlots) : RetxSlotsFor(aRun.frameErrorRate);
  return config;
}

BsnStreamRequest BsnRequestFor(const CapacityRun& aRun) {
  BsnStreamRequest request;
  request.rateHz = static_cast<uint16_t>(aRun.rateHz);
  request.headerOctets = aRun.size.headerOctets;
  request.firstSampleOctets = aRun.size.firstOctets;
  request.sampleOctets = aRun.size.deltaOctets;
  if (aRun.size.trace != nullptr) {
    // Admission on the measured quantile of the largest batch one interval
    // closes: a model that gives exactly that size at that sample count
    // (header + first sample fixed, whole octets per further sample, the
    // rest in the first sample).
    const uint32_t n = SamplesPerInterval(aRun.rateHz, aRun.beaconOrder);
    const uint32_t typical = AdmissionOctets(*aRun.size.trace, n, aRun.size.admitQuantile);
    // Header: the values' tag and length, all a steady stream's slot form
    // has besides the values (bsn/app/slot_batch_writer.hpp).
    request.headerOctets = static_cast<uint8_t>(std::min<uint32_t>(typical, 2));
    const uint32_t values = typical - request.headerOctets;
    request.sampleOctets = static_cast<uint8_t>(values / n);
    request.firstSampleOctets = static_cast<uint8_t>(values - (n - 1) * request.sampleOctets);
  }
  return request;
}

phy::Position BodyPosition(uint32_t aIndex, uint32_t aNodes) {
  const double angle = 2.0 * 3.14159265358979 * aIndex / std::max<uint32_t>(aNodes, 1);
  return phy::Position{1.0 + 0.3 * std::cos(angle), 0.3 * std::sin(angle), 0};
}

void LinkAll(phy::Medium& aMedium, const std::vector<uint32_t>& aIds) {
  for (size_t i = 0; i < aIds.size(); ++i) {
    for (size_t j = i + 1; j < aIds.size(); ++j) aMedium.SetLinkPathLoss(aIds[i], aIds[j], kLinkLossDb);
  }
}

// What every run shares: the air with its frame error rate, the measured
// window (samples acquired in it count) and a 1 s drain for the last
// retransmissions.
struct RunBase {
  explicit RunBase(const CapacityRun& aRun)
      : scheduler(aRun.seed),
        medium(scheduler, aRun.seed),
        windowStart(static_cast<TimeUs>(aRun.warmupSeconds * kUsPerSecond)),
        windowEnd(windowStart + static_cast<TimeUs>(aRun.seconds * kUsPerSecond)),
        end(windowEnd + kUsPerSecond) {
    medium.SetFrameErrorRate(aRun.frameErrorRate);
    medium.AddObserver(&air);
    air.windowStart = windowStart;
    air.windowEnd = windowEnd;
    tally.windowStart = windowStart;
    tally.windowEnd = windowEnd;
    Rng phases = scheduler.CreateRng(77);
    tally.Init(aRun.nodes, aRun.rateHz, end, phases);
  }
  void Finish(CapacityRunResult& aResult) {
    tally.Finish(aResult);
    aResult.channelUtilisation = static_cast<double>(air.busy) / static_cast<double>(windowEnd - windowStart);
  }
  VirtualScheduler scheduler;
  phy::Medium medium;
  AirMeter air;
  Tally tally;
  TimeUs windowStart, windowEnd, end;
};

CapacityRunResult RunBsn(const CapacityRun& aRun) {
  CapacityRunResult result;
  RunBase base(aRun);
  VirtualScheduler& scheduler = base.scheduler;
  phy::Medium& medium = base.medium;
  Tally& tally = base.tally;

  const BsnScheduleConfig config = BsnConfigFor(aRun);
  BsnCoordinatorNode coordinator(scheduler, medium, config, tally);
  if (config.secured) coordinator.schedule.EnableSecurity(coordinator.aes, kNetworkKey);
  const BsnStreamRequest request = BsnRequestFor(aRun);
  std::vector<std::unique_ptr<BsnDeviceNode>> devices;
  std::vector<uint32_t> ids{coordinator.radio.NodeId()};
  for (uint32_t i = 0; i < aRun.nodes; ++i) {
    const BsnAdmission admission = coordinator.schedule.Admit(static_cast<ShortAddress>(0x0100 + i), request);
    if (admission.status != BsnAdmissionStatus::kAdmitted) {
      result.admitted = false;
      result.admission = BsnAdmissionStatusToString(admission.status);
      result.shortfallMs = static_cast<double>(admission.shortfallUs) / 1000.0;
      return result;
    }
    devices.push_back(std::make_unique<BsnDeviceNode>(scheduler, medium, BodyPosition(i, aRun.nodes), i,
                                                      tally.clocks[i], aRun.size, admission.samplesPerBatch,
                                                      config.beaconOrder));
    BsnDeviceConfig deviceConfig;
    deviceConfig.panId = kPan;
    deviceConfig.shortAddress = static_cast<ShortAddress>(0x0100 + i);
    deviceConfig.stream = admission.stream;
    deviceConfig.guardUs = config.guardUs;
    deviceConfig.standardIfs = config.standardIfs;
    devices.back()->device.Configure(deviceConfig);
    if (config.secured) {
      // CCM* for real on every slot frame (ENC-MIC-32, implicit key).
      BsnDeviceSecurity security;
      security.aes = &devices.back()->aes;
      std::memcpy(security.key, kNetworkKey, sizeof(kNetworkKey));
      security.extendedAddress = NodeExtendedAddress(i);
      security.frameCounter = &devices.back()->frameCounter;
      devices.back()->device.SetSecurity(security);
      IgnoreError(coordinator.schedule.SetStreamExtendedAddress(deviceConfig.shortAddress, NodeExtendedAddress(i)));
    }
    devices.back()->tracker.Start(kPan, 0x0000, config.beaconOrder);
    ids.push_back(devices.back()->radio.NodeId());
  }
  result.admission = "admitted";
  LinkAll(medium, ids);
  BeaconStartParams params;
  params.panId = kPan;
  params.beaconOrder = config.beaconOrder;
  params.superframeOrder = config.superframeOrder;
  params.finalCapSlot = config.finalCapSlot;
  params.firstBeaconTime = 10 * TimeUs{1000};
  if (coordinator.beacons.Start(params) != Error::kNone) {
    result.admitted = false;
    result.admission = "beacon_start_failed";
    return result;
  }
  scheduler.RunUntil(base.end);
  for (auto& device : devices) result.retransmissions += device->device.Counters().retransmitted;
  result.securityFailures = coordinator.schedule.Counters().securityFailures + coordinator.schedule.Counters().replayed;
  for (auto& device : devices) result.securityFailures += device->device.Counters().securityErrors;
  base.Finish(result);
  return result;
}

// ----------------------------------------------------------- nonbeacon mode

struct NonbeaconCoordinatorUpper : MacUpper {
  Tally* tally = nullptr;
  Scheduler* scheduler = nullptr;
  void HandleMcpsDataIndication(const McpsDataIndication& aIndication) override {
    tally->Deliver(aIndication.msdu, scheduler->Now());
  }
};

struct NonbeaconDevice : MacUpper {
  NonbeaconDevice(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition, uint32_t aIndex,
                  const SampleClock& aClock, const CapacityRun& aRun, uint32_t aPerFrame)
      : radio(aMedium, aPosition),
        mac(aScheduler, radio, aScheduler.CreateRng(1000 + aIndex), 0x00124b0000002000ULL + aIndex, *this),
        timer(aScheduler, &Timer::Member<NonbeaconDevice, &NonbeaconDevice::Send>, this),
        index(aIndex),
        clock(aClock),
        run(aRun),
        perFrame(aPerFrame) {}
  // The frame goes to the MAC when its last sample is acquired.
  void Arm() { timer.StartAt(clock.At(next + perFrame - 1)); }
  void Send() {
    uint8_t msdu[kBsnMaxMsdu];
    const uint8_t pad = run.secured ? kSecurityOctets : 0;
    const uint8_t length = WriteBatchMsdu(run.size, index, next, perFrame, pad, msdu, sizeof(msdu));
    next += perFrame;
    McpsDataRequest request;
    request.dst = MacAddress::Short(0x0000);
    request.dstPanId = kPan;
    request.msdu = ByteView(msdu, length);
    request.msduHandle = static_cast<uint8_t>(next);
    request.ackTx = true;
    IgnoreError(mac.McpsDataRequest(request) == Status::kSuccess ? Error::kNone : Error::kNoBufs);
    Arm();
  }
  phy::SimRadio radio;
  Mac mac;
  Timer timer;
  uint32_t index;
  SampleClock clock;
  CapacityRun run;
  uint32_t perFrame;
  uint32_t next = 0;
};

uint32_t NonbeaconSamplesPerFrame(const CapacityRun& aRun) {
  // As the node app does, as many samples as fit in the frame, but at most
  // 50 ms of them so the latency bound stays reachable.
  const uint32_t byTime = std::max<uint32_t>(1, static_cast<uint32_t>(aRun.rateHz * kNonbeaconBatchWindowUs / kUsPerSecond));
  uint32_t fit = 1;
  // Nonbeacon data frame MHR with destination: 11 octets incl. FCS.
  while (fit < byTime && BatchOctets(aRun.size, fit + 1) + (aRun.secured ? kSecurityOctets : 0) + 11 <= 127) ++fit;
  return fit;
}

CapacityRunResult RunNonbeacon(const CapacityRun& aRun) {
  CapacityRunResult result;
  RunBase base(aRun);
  VirtualScheduler& scheduler = base.scheduler;
  phy::Medium& medium = base.medium;
  Tally& tally = base.tally;

  NonbeaconCoordinatorUpper upper;
  upper.tally = &tally;
  upper.scheduler = &scheduler;
  phy::SimRadio coordinatorRadio(medium, phy::Position{0, 0, 0});
  Mac coordinator(scheduler, coordinatorRadio, scheduler.CreateRng(1), 0x00124b0000000001ULL, upper);
  IgnoreError(coordinator.MlmeSet(PibAttribute::kShortAddress, 0x0000) == Status::kSuccess ? Error::kNone : Error::kFailed);
  IgnoreError(coordinator.MlmeStartRequest(kPan, kChannel) == Status::kSuccess ? Error::kNone : Error::kFailed);
  std::vector<uint32_t> ids{coordinatorRadio.NodeId()};
  std::vector<std::unique_ptr<NonbeaconDevice>> devices;
  const uint32_t perFrame = NonbeaconSamplesPerFrame(aRun);
  for (uint32_t i = 0; i < aRun.nodes; ++i) {
    devices.push_back(std::make_unique<NonbeaconDevice>(scheduler, medium, BodyPosition(i, aRun.nodes), i,
                                                        tally.clocks[i], aRun, perFrame));
    NonbeaconDevice& d = *devices.back();
    IgnoreError(d.radio.SetChannel(kChannel));
    IgnoreError(d.mac.MlmeSet(PibAttribute::kPanId, kPan) == Status::kSuccess ? Error::kNone : Error::kFailed);
    IgnoreError(d.mac.MlmeSet(PibAttribute::kShortAddress, 0x0100 + i) == Status::kSuccess ? Error::kNone : Error::kFailed);
    if (aRun.tunedCsma) {
      // The PIB's own maxima (Table 86): macMaxCSMABackoffs 5, macMaxBE 8, macMaxFrameRetries 7.
      for (const auto& [attribute, value] : {std::pair<PibAttribute, uint32_t>{PibAttribute::kMaxCsmaBackoffs, 5},
                                             {PibAttribute::kMaxBe, 8},
                                             {PibAttribute::kMaxFrameRetries, 7}}) {
        IgnoreError(d.mac.MlmeSet(attribute, value) == Status::kSuccess ? Error::kNone : Error::kFailed);
      }
    }
    d.Arm();
    ids.push_back(d.radio.NodeId());
  }
  LinkAll(medium, ids);
  scheduler.RunUntil(base.end);
  for (auto& d : devices) {
    const MacCounters& counters = d->mac.Counters();
    result.retransmissions += counters.txRetries;
    result.noAck += counters.txNoAck;
    result.channelAccessFailures += counters.txChannelAccessFailures;
    result.queueOverflows += counters.txQueueOverflows;
  }
  base.Finish(result);
  return result;
}

// ---------------------------------------------------------------- gts mode

constexpr uint8_t kGtsOrder = 2;  // BO = SO = 2: 16 slots of 3.84 ms, no inactive portion

struct GtsCoordinatorNode : phy::RadioObserver {
  GtsCoordinatorNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, Tally& aTally)
      : scheduler(aScheduler),
        radio(aMedium, phy::Position{0, 0, 0}),
        beacons(aScheduler, radio, 0),
        manager(SuperframeTiming(kGtsOrder, kGtsOrder)),
        tally(aTally) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
    beacons.SetBeaconContent(&manager);
    manager.SetPermit(true);
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override {
    if (ackInFlight) {
      ackInFlight = false;
      return;
    }
    (void)beacons.HandleTxDone(aStatus, aSfdTime);
  }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    Frame frame;
    if (ParseFrame(ByteView(aFrame.psdu, aFrame.length), frame) != Error::kNone || !frame.fcsOk ||
        aFrame.fcs == phy::RxFcs::kInvalid || !frame.src.IsShort()) {
      return;
    }
    // The ACK aTurnaroundTime after the frame (the CFP's rule, 7.5.6.4.2;
    // the radio adds the turnaround). A resend whose ACK was lost is acked
    // again and counted once (Tally drops duplicates).
    if (frame.ackRequest) {
      ByteWriter writer(ack, sizeof(ack));
      if (WriteAck(frame.sequence, false, writer) == Error::kNone &&
          radio.Transmit(ack, static_cast<uint8_t>(writer.Length())) == Error::kNone) {
        ackInFlight = true;
      }
    }
    if (frame.IsData()) {
      manager.NoteUsed(frame.src.shortAddress, false);
      tally.Deliver(frame.payload, scheduler.Now());
    } else if (frame.IsCommand() && frame.command.id == CommandId::kGtsRequest) {
      (void)manager.HandleRequest(frame.src.shortAddress, frame.command.gts);
    }
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}

  VirtualScheduler& scheduler;
  phy::SimRadio radio;
  BeaconTransmitter beacons;
  GtsManager manager;
  Tally& tally;
  uint8_t ack[kAckPsduLength];
  bool ackInFlight = false;
};

struct GtsDeviceNode : phy::RadioObserver, BeaconTrackerObserver, SlottedCsmaObserver, GtsDeviceObserver {
  GtsDeviceNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition, uint32_t aIndex,
                const SampleClock& aClock, const CapacityRun& aRun, uint8_t aSlots, uint32_t aMaxPerBatch)
      : radio(aMedium, aPosition),
        tracker(aScheduler, *this),
        csma(aScheduler, radio, aScheduler.CreateRng(3000 + aIndex), *this),
        gts(aScheduler, radio, *this),
        closeTimer(aScheduler, &Timer::Member<GtsDeviceNode, &GtsDeviceNode::HandleCloseTimer>, this),
        index(aIndex),
        clock(aClock),
        run(aRun),
        slots(aSlots),
        maxPerBatch(aMaxPerBatch) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override {
    csma.HandleTxDone(aStatus, aSfdTime);
    gts.HandleTxDone(aStatus, aSfdTime);
  }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    gts.HandleRxFrame(aFrame);
    (void)tracker.HandleRxFrame(aFrame);
  }
  void HandleCcaDone(bool aClear) override { csma.HandleCcaDone(aClear); }
  void HandleEnergyDetectDone(int8_t) override {}
  void HandleBeaconNotify(const TrackedBeacon& aBeacon) override {
    csma.UpdateSync(tracker.Sync());
    gts.HandleBeacon(aBeacon, tracker.Sync());
    if (!requested && aBeacon.bsn % 8 == index % 8) {  // spread the requests over the CAPs
      GtsCharacteristics request;
      request.length = slots;
      request.allocation = true;
      requested = gts.Request(request, kPan, Address(), static_cast<uint8_t>(index), csma, tracker.Sync()) == Error::kNone;
    }
    for (uint8_t i = 0; i < aBeacon.fields.gtsCount; ++i) {
      if (aBeacon.fields.gts[i].shortAddress == Address()) startSlot = aBeacon.fields.gts[i].startSlot;
    }
    // Close the batch just before the GTS (one backoff period for the queue
    // to reach the radio), so the samples wait as little as they can.
    if (granted && startSlot != 0) {
      const SuperframeTiming timing(kGtsOrder, kGtsOrder);
      closeTimer.StartAt(aBeacon.shrStart + timing.SlotStartUs(startSlot) - kUnitBackoffUs);
    }
  }
  void HandleCloseTimer() { QueueBatch(closeTimer.GetScheduler().Now()); }
  void HandleSyncLoss(Status) override { tracker.Start(kPan, 0x0000, kGtsOrder); }
  void HandleSlottedTxDone(Status, TimeUs) override {}
  void HandleGtsConfirm(const GtsCharacteristics&, Status aStatus) override {
    granted = aStatus == Status::kSuccess;
    if (!granted) requested = false;  // ask again
  }
  void HandleGtsDeallocated(bool) override { granted = false; requested = false; }
  ShortAddress Address() const { return static_cast<ShortAddress>(0x0100 + index); }
  // The samples since the last batch go out in this superframe's GTS, with
  // an ACK request: GtsDevice resends in the GTS while it fits, a batch it
  // could not finish waits in its queue for the next GTS.
  void QueueBatch(TimeUs aNow) {
    const uint32_t upTo = clock.CountAt(aNow);
    // The first batch holds at most one interval: older samples were taken
    // before the node had a GTS and are not offered.
    if (!started && upTo > next + maxPerBatch) next = upTo - maxPerBatch;
    started = true;
    // After a missed beacon (no GTS, no close) two intervals wait: one
    // frame each, the older first.
    while (next < upTo) {
      const uint32_t count = std::min(upTo - next, maxPerBatch);
      uint8_t msdu[kBsnMaxMsdu];
      const uint8_t length =
          WriteBatchMsdu(run.size, index, next, count, run.secured ? kSecurityOctets : 0, msdu, sizeof(msdu));
      if (length == 0) return;
      Frame frame;
      frame.type = static_cast<uint8_t>(FrameType::kData);
      frame.sequence = sequence;
      frame.ackRequest = true;
      frame.panIdCompression = true;
      frame.dstPanId = kPan;
      frame.dst = MacAddress::Short(0x0000);
      frame.srcPanId = kPan;
      frame.src = MacAddress::Short(Address());
      frame.payload = ByteView(msdu, length);
      uint8_t psdu[phy::kMaxPsduLength];
      ByteWriter writer(psdu, sizeof(psdu));
      if (WriteFrame(frame, writer) != Error::kNone ||
          gts.Queue(psdu, static_cast<uint8_t>(writer.Length())) != Error::kNone) {
        return;  // queue full: the samples wait for the next close
      }
      ++sequence;
      next += count;
    }
  }


  phy::SimRadio radio;
  BeaconTracker tracker;
  SlottedCsmaTransmitter csma;
  GtsDevice gts;
  Timer closeTimer;
  uint32_t index;
  SampleClock clock;
  CapacityRun run;
  uint8_t slots;
  uint8_t startSlot = 0;
  uint32_t maxPerBatch;
  bool requested = false;
  bool granted = false;
  bool started = false;
  uint32_t next = 0;
  uint8_t sequence = 0;
};

CapacityRunResult RunGts(const CapacityRun& aRun) {
  CapacityRunResult result;
  RunBase base(aRun);
  const SuperframeTiming timing(kGtsOrder, kGtsOrder);
  // Slots for one interval's batch and one resend: frame (11-octet MHR +
  // FCS with a destination), macAckWaitDuration, the frame again, its ACK
  // aTurnaroundTime later (11 octets on air) and LIFS inside the GTS.
  const uint32_t samples = static_cast<uint32_t>((static_cast<uint64_t>(aRun.rateHz) * timing.BeaconIntervalUs() + kUsPerSecond - 1) / kUsPerSecond);
  const uint32_t mpdu = BatchOctets(aRun.size, samples) + (aRun.secured ? kSecurityOctets : 0) + 11;
  const TimeUs frameUs = static_cast<TimeUs>(6 + mpdu) * 32;
  const TimeUs need = 2 * frameUs + kAckWaitUs + 192 + phy::FrameAirtimeUs(kAckPsduLength) + 640;
  const uint8_t slots = static_cast<uint8_t>((need + timing.SlotDurationUs() - 1) / timing.SlotDurationUs());
  GtsCoordinatorNode coordinator(base.scheduler, base.medium, base.tally);
  std::vector<uint32_t> ids{coordinator.radio.NodeId()};
  std::vector<std::unique_ptr<GtsDeviceNode>> devices;
  for (uint32_t i = 0; i < aRun.nodes; ++i) {
    devices.push_back(std::make_unique<GtsDeviceNode>(base.scheduler, base.medium, BodyPosition(i, aRun.nodes), i,
                                                      base.tally.clocks[i], aRun, slots, samples));
    devices.back()->tracker.Start(kPan, 0x0000, kGtsOrder);
    ids.push_back(devices.back()->radio.NodeId());
  }
  LinkAll(base.medium, ids);
  BeaconStartParams params;
  params.panId = kPan;
  params.beaconOrder = kGtsOrder;
  params.superframeOrder = kGtsOrder;
  params.firstBeaconTime = 10 * TimeUs{1000};
  if (coordinator.beacons.Start(params) != Error::kNone) {
    result.admitted = false;
    return result;
  }
  base.scheduler.RunUntil(base.end);
  result.admission = "granted";
  for (auto& device : devices) {
    result.retransmissions += device->gts.Counters().retries;
    if (!device->granted) {
      result.admitted = false;
      result.admission = "gts_denied";
    }
  }
  base.Finish(result);
  return result;
}

uint32_t BsnAdmissionLimit(const CapacityRun& aRun) {
  BsnSchedulePlan plan(BsnConfigFor(aRun));
  CapacityRun run = aRun;
  run.size.trace = run.size.traces ? &run.size.traces->For(run.rateHz) : nullptr;
  const BsnStreamRequest request = BsnRequestFor(run);
  uint32_t admitted = 0;
  while (admitted < kBsnMaxStreams &&
         plan.Admit(static_cast<ShortAddress>(0x0100 + admitted), request).status == BsnAdmissionStatus::kAdmitted) {
    ++admitted;
  }
  return admitted;
}

}  // namespace

BatchSizeModel DeltaBatchWorstCase() {
  BatchSizeModel model;
  const size_t one = app::CalculateDeltaBatchMaxSize(1);
  model.deltaOctets = static_cast<uint8_t>(app::CalculateDeltaBatchMaxSize(2) - one);
  model.firstOctets = model.deltaOctets;
  model.headerOctets = static_cast<uint8_t>(one - model.firstOctets);
  model.worstCaseFloor = true;
  model.name = "delta-batch worst case";
  return model;
}

BatchSizeModel DeltaBatchTypicalFullHeader() {
  BatchSizeModel model;
  model.headerOctets = static_cast<uint8_t>(app::CalculateDeltaBatchMaxSize(1) - 6);  // 22 with the values tag and length
  model.firstOctets = 6;
  model.deltaOctets = 4;
  model.burstEvery = 30;
  model.name = "delta-batch typical, full header, 1 batch in 30 at the worst case";
  return model;
}

BatchSizeModel DeltaBatchTypical() {
  // Index (tag + 5), period (tag + 3: <= 1 s) and time (tag + 5) at their
  // longest, and the dropped component (tag + 1, in the values' field number
  // instead): what CalculateDeltaBatchMaxSize counts and the slot form omits.
  constexpr uint8_t kOmitted = 18;
  BatchSizeModel model = DeltaBatchTypicalFullHeader();
  model.omittedHeaderOctets = kOmitted;
  model.headerOctets = static_cast<uint8_t>(model.headerOctets - kOmitted);  // 4: a flag change, values tag and length
  model.name = "slot-form delta batch typical, 1 batch in 30 at the worst case";
  return model;
}

BatchSizeModel DeltaBatchMeasured(const TraceSpec& aSpec) {
  BatchSizeModel model = DeltaBatchTypical();  // sizes the nonbeacon and GTS frames' sample counts
  model.burstEvery = 0;
  model.traces = std::make_shared<BatchSizeTraceSet>(aSpec);
  model.name = aSpec.body == TraceBody::kLowerBody7 ? "measured: lower-body-7 walking trace, admission on p90"
                                                    : "measured: full-body-15 walking trace, admission on p90";
  return model;
}

const char* StreamMacModeName(StreamMacMode aMode) {
  switch (aMode) {
    case StreamMacMode::kNonbeacon: return "nonbeacon";
    case StreamMacMode::kGts: return "gts";
    case StreamMacMode::kBsn: return "bsn";
  }
  return "unknown";
}

CapacityRunResult RunCapacity(const CapacityRun& aRun) {
  CapacityRun run = aRun;
  run.size.trace = run.size.traces ? &run.size.traces->For(run.rateHz) : nullptr;
  switch (run.mode) {
    case StreamMacMode::kBsn: return RunBsn(run);
    case StreamMacMode::kGts: return RunGts(run);
    case StreamMacMode::kNonbeacon: break;
  }
  return RunNonbeacon(run);
}

bool MeetsTarget(const CapacityRunResult& aResult) {
  return aResult.admitted && aResult.samples > 0 && aResult.deliveryRatio >= kDeliveryTarget &&
         aResult.p99LatencyMs <= static_cast<double>(kLatencyBoundUs) / 1000.0;
}

namespace {

CapacityPoint Bisect(const CapacityRun& aRun, uint32_t aUpper) {
  CapacityRun run = aRun;
  CapacityPoint point{run.mode,        run.rateHz, run.frameErrorRate, run.secured, 0, CapacityRunResult{}, 0,
                      run.beaconOrder, run.standardIfs, run.tunedCsma};
  uint32_t upper = aUpper;
  if (run.mode == StreamMacMode::kBsn) upper = std::min(upper, BsnAdmissionLimit(run));
  // Invariant: lo passes (0 trivially), hi fails. The top goes first: the
  // schedule usually carries all it admits.
  uint32_t lo = 0;
  uint32_t hi = upper + 1;
  uint32_t probe = upper;
  while (hi - lo > 1) {
    run.nodes = probe;
    const CapacityRunResult result = RunCapacity(run);
    ++point.runs;
    if (MeetsTarget(result)) {
      lo = probe;
      point.maxNodes = probe;
      point.atMax = result;
    } else {
      hi = probe;
      if (point.maxNodes == 0 && probe == 1) point.atMax = result;  // what one node gets
    }
    probe = lo + (hi - lo) / 2;
  }
  return point;
}

}  // namespace

CapacityPoint FindCapacity(StreamMacMode aMode, uint32_t aRateHz, double aFrameErrorRate, bool aSecured,
                           const CapacityRun& aBase, uint32_t aUpper) {
  CapacityRun run = aBase;
  run.mode = aMode;
  run.rateHz = aRateHz;
  run.frameErrorRate = aFrameErrorRate;
  run.secured = aSecured;
  if (aMode != StreamMacMode::kBsn) return Bisect(run, aUpper);
  // BO 2 carries more nodes; BO 1 halves the batching delay, which a lossy
  // channel's retransmissions (one interval later) need for p99 <= 100 ms.
  run.beaconOrder = 2;
  CapacityPoint best = Bisect(run, aUpper);
  run.beaconOrder = 1;
  const CapacityPoint shorter = Bisect(run, aUpper);
  if (shorter.maxNodes > best.maxNodes) {
    const uint32_t runs = best.runs;
    best = shorter;
    best.runs += runs;
  } else {
    best.runs += shorter.runs;
  }
  return best;
}

namespace {

std::string SizeSource(const BatchSizeModel& aSize) {
  char text[256];
  if (aSize.traces) {
    const TraceSpec& spec = aSize.traces->Spec();
    std::snprintf(text, sizeof(text), "trace %s %s (slot-form delta batches of the fused orientation), admission on p%.0f",
                  TraceBodyName(spec.body), sim::MotionKindName(spec.motion), aSize.admitQuantile * 100.0);
  } else {
    std::snprintf(text, sizeof(text), "model %u + %u + (n-1)*%u octets (%s)", aSize.headerOctets, aSize.firstOctets,
                  aSize.deltaOctets, aSize.name);
  }
  return text;
}

void PrintAssumptions(const CapacityBenchOptions& aOptions, std::ostream& aOut) {
  const BatchSizeModel& size = aOptions.size;
  const BsnScheduleConfig config;
  char line[2048];
  std::snprintf(line, sizeof(line),
                "# assumptions: one channel (2.4 GHz O-QPSK), all links 60 dB path loss (SINR errors negligible), random\n"
                "#   frame loss at the stated frame error rate on every frame (beacons and ACKs included), seed %llu;\n"
                "#   batch sizes: %s; secured = +%u octets\n"
                "#   per frame (aux header with key id mode 0 + MIC-32, CCM* applied); %.0f s warm-up, samples acquired in the next\n"
                "#   %.0f s counted, 1 s drain; target >= 99.9 %% delivered once and p99 latency (acquisition to the\n"
                "#   coordinator MAC, undelivered = infinite) <= 100 ms; bisection on the node count.\n"
                "#   nonbeacon: bsn::mac::Mac unslotted CSMA-CA with ACK, <= 50 ms of samples per frame; default PIB (4 backoffs,\n"
                "#   BE 3-5, 3 retries) or tuned (the PIB maxima: 5 backoffs, BE 3-8, 7 retries).\n"
                "#   bsn: BO 1 (30.72 ms) or 2 (61.44 ms), the better (column bo); SO 0, CAP to slot %u, retransmission\n"
                "#   slots 2 (1 %% frame error) or 4 (5 %%), guard %lld us + slot gap (LIFS 640 us, the standard IFS, or\n"
                "#   aTurnaroundTime 192 us: a receiver that empties its buffer in time) per slot, one data slot per node per BI,\n"
                "#   group ACK in the next beacon, ring of %u batches; node count capped by admission control.\n"
                "#   gts: BO = SO = 2, one transmit GTS per node by GTS request (<= 7) sized for the interval's batch and one\n"
                "#   resend, ACK requested (macMaxFrameRetries 3, resent in the GTS while the transaction fits, else in the\n"
                "#   next). max_nodes 0: the figures are those of the 1-node run.\n",
                static_cast<unsigned long long>(aOptions.seed), SizeSource(size).c_str(), kBsnSecurityOverhead, 2.0, aOptions.seconds, config.finalCapSlot,
                static_cast<long long>(config.guardUs), kBsnRingDepth);
  aOut << line;
}

}  // namespace

int PrintCapacityBench(const CapacityBenchOptions& aOptions, bool aJson, std::ostream& aOut) {
  std::vector<CapacityPoint> points;
  CapacityRun base;
  base.seconds = aOptions.seconds;
  base.seed = aOptions.seed;
  base.size = aOptions.size;
  std::vector<bool> securedModes{false};
  if (aOptions.secured) securedModes.push_back(true);
  for (const StreamMacMode mode : aOptions.modes) {
    // Variants: bsn with LIFS or the turnaround gap, nonbeacon with the
    // default or the maximum CSMA-CA backoffs and retries.
    std::vector<bool> variants{true};
    if ((mode == StreamMacMode::kBsn && aOptions.turnaroundGap) ||
        (mode == StreamMacMode::kNonbeacon && aOptions.tunedCsma)) {
      variants.push_back(false);
    }
    for (const bool standard : variants) {
      base.standardIfs = mode != StreamMacMode::kBsn || standard;
      base.tunedCsma = mode == StreamMacMode::kNonbeacon && !standard;
      for (const bool secured : securedModes) {
        for (const double fer : aOptions.frameErrorRates) {
          for (const uint32_t rate : aOptions.rates) {
            const uint32_t upper = mode == StreamMacMode::kBsn ? 64 : mode == StreamMacMode::kGts ? kMaxGtsDescriptors : 48;
          points.push_back(FindCapacity(mode, rate, fer, secured, base, upper));
          }
        }
      }
    }
  }
  char line[1024];
  if (aJson) {
    aOut << "[";
    for (size_t i = 0; i < points.size(); ++i) {
      const CapacityPoint& p = points[i];
      std::snprintf(line, sizeof(line),
                    "%s\n  {\"mac_mode\": \"%s\", \"rate_hz\": %u, \"frame_error_rate\": %.3f, \"secured\": %s, "
                    "\"max_nodes\": %u, \"delivery_ratio\": %.5f, \"p99_latency_ms\": %.2f, \"channel_utilisation\": %.4f, "
                    "\"beacon_order\": %d, \"slot_gap\": \"%s\", \"csma\": \"%s\", \"virtual_seconds\": %.1f, \"runs\": %u, "
                    "\"size_source\": \"%s\"}",
                    i == 0 ? "" : ",", StreamMacModeName(p.mode), p.rateHz, p.frameErrorRate, p.secured ? "true" : "false",
                    p.maxNodes, p.atMax.deliveryRatio, std::isfinite(p.atMax.p99LatencyMs) ? p.atMax.p99LatencyMs : -1.0,
                    p.atMax.channelUtilisation, p.mode == StreamMacMode::kBsn ? p.beaconOrder : 15,
                    p.mode != StreamMacMode::kBsn ? "-" : p.standardIfs ? "lifs" : "turnaround",
                    p.mode != StreamMacMode::kNonbeacon ? "-" : p.tunedCsma ? "tuned" : "default", aOptions.seconds, p.runs,
                    aOptions.size.traces ? "trace" : "model");
      aOut << line;
    }
    aOut << "\n]\n";
    return 0;
  }
  aOut << "Streaming capacity on one channel (issue 9)\n";
  PrintAssumptions(aOptions, aOut);
  aOut << "\n| mac_mode | bo | variant | secured | rate Hz | frame error | max nodes | delivery | p99 latency ms | channel util | retransmissions | runs |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CapacityPoint& p : points) {
    std::snprintf(line, sizeof(line), "| %s | %s | %s | %s | %u | %.0f %% | %u | %.3f %% | %.1f | %.1f %% | %llu | %u |\n",
                  StreamMacModeName(p.mode), p.mode == StreamMacMode::kBsn ? std::to_string(p.beaconOrder).c_str() : "-",
                  p.mode == StreamMacMode::kNonbeacon ? (p.tunedCsma ? "tuned CSMA" : "default CSMA")
                  : p.mode == StreamMacMode::kBsn     ? (p.standardIfs ? "LIFS" : "turnaround")
                                                      : "-",
                  p.secured ? "yes" : "no", p.rateHz, p.frameErrorRate * 100.0, p.maxNodes,
                  p.atMax.deliveryRatio * 100.0, p.atMax.p99LatencyMs, p.atMax.channelUtilisation * 100.0,
                  static_cast<unsigned long long>(p.atMax.retransmissions), p.runs);
    aOut << line;
  }
  return 0;
}

}  // namespace bsn::bench
