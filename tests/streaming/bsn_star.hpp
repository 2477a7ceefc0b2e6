// A star on the BSN streaming schedule over the simulated Medium: a
// coordinator (beacons with the schedule, BsnStreamCoordinator) and devices
// (BeaconTracker + BsnStreamDevice) whose batches carry (node, first sample
// index, count). Tests can drop chosen frames at the coordinator or chosen
// beacons at a device to force retransmissions and resynchronisation.
#pragma once

#include <cstring>
#include <functional>
#include <memory>
#include <vector>

#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/bsn_stream_coordinator.hpp"
#include "bsn/mac/beacon/bsn_stream_device.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/mac/security/frame_counter.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/crc16.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::mac::test {

constexpr PanId kStreamPan = 0x0b5e;
constexpr uint8_t kStreamChannel = 20;
// The network key of a secured star and the nodes' extended addresses.
constexpr uint8_t kStreamKey[16] = {0xc0, 0xc1, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7,
                                    0xc8, 0xc9, 0xca, 0xcb, 0xcc, 0xcd, 0xce, 0xcf};
inline ExtendedAddress StreamNodeExtended(size_t aIndex) { return 0x00124b0000000100ull + aIndex; }

struct Delivery {
  uint8_t stream;
  uint8_t sequence;
  uint32_t first;  // first sample index in the batch
  uint8_t count;
  TimeUs time;
};

struct Lost {
  uint8_t stream;
  uint8_t first;
  uint8_t count;
};

struct AirFrame {
  uint32_t node;
  TimeUs start;
  TimeUs end;
  std::vector<uint8_t> psdu;
};

struct AirRecorder : phy::MediumObserver {
  std::vector<AirFrame> frames;
  void HandleTxEnd(const phy::TxTrace& aTx, bool aAborted) override {
    if (!aTx.isFrame || aAborted) return;
    frames.push_back({aTx.node, aTx.start, aTx.end, std::vector<uint8_t>(aTx.psdu, aTx.psdu + aTx.length)});
  }
};

struct UnitClock : NetworkTimeSource {
  TimeUs LocalTimeAt(TimeUs aSchedulerTime) const override { return aSchedulerTime; }
};

struct StreamCoordinator : phy::RadioObserver, BsnStreamObserver {
  StreamCoordinator(VirtualScheduler& aScheduler, phy::Medium& aMedium, const BsnScheduleConfig& aConfig)
      : scheduler(aScheduler),
        radio(aMedium, phy::Position{0, 0, 0}),
        beacons(aScheduler, radio, 0),
        schedule(aScheduler, kStreamPan, aConfig, *this) {
    radio.SetObserver(this);
    (void)radio.SetChannel(kStreamChannel);
    (void)radio.Receive();
    beacons.SetTimeSource(&clock);
    beacons.SetBeaconContent(&schedule);
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override { (void)beacons.HandleTxDone(aStatus, aSfdTime); }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    Frame frame;
    if (drop && ParseFrame(ByteView(aFrame.psdu, aFrame.length), frame) == Error::kNone && frame.IsData() &&
        drop(frame)) {
      return;
    }
    if (tamper) {
      // An attacker's copy: changed octets, FCS recomputed so only CCM* can tell.
      std::vector<uint8_t> psdu(aFrame.psdu, aFrame.psdu + aFrame.length);
      if (tamper(psdu)) {
        const uint16_t fcs = Crc16Itu(psdu.data(), psdu.size() - 2);
        psdu[psdu.size() - 2] = static_cast<uint8_t>(fcs);
        psdu[psdu.size() - 1] = static_cast<uint8_t>(fcs >> 8);
        phy::RxFrame copy = aFrame;
        copy.psdu = psdu.data();
        (void)schedule.HandleRxFrame(copy);
        return;
      }
    }
    (void)schedule.HandleRxFrame(aFrame);
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
  void HandleBatch(uint8_t aStream, ShortAddress, uint8_t aSequence, ByteView aMsdu) override {
    uint32_t first = 0;
    if (aMsdu.size >= 6) std::memcpy(&first, aMsdu.data, 4);
    deliveries.push_back({aStream, aSequence, first, aMsdu.size >= 6 ? aMsdu.data[4] : uint8_t{0}, scheduler.Now()});
  }
  void HandleBatchesLost(uint8_t aStream, uint8_t aFirst, uint8_t aCount) override {
    lost.push_back({aStream, aFirst, aCount});
  }
  Error Start(const BsnScheduleConfig& aConfig) {
    BeaconStartParams params;
    params.panId = kStreamPan;
    params.beaconOrder = aConfig.beaconOrder;
    params.superframeOrder = aConfig.superframeOrder;
    params.finalCapSlot = aConfig.finalCapSlot;
    params.firstBeaconTime = 10000;
    return beacons.Start(params);
  }
  std::vector<Delivery> Of(uint8_t aStream) const {
    std::vector<Delivery> out;
    for (const Delivery& d : deliveries) {
      if (d.stream == aStream) out.push_back(d);
    }
    return out;
  }

  VirtualScheduler& scheduler;
  phy::SimRadio radio;
  UnitClock clock;
  BeaconTransmitter beacons;
  BsnStreamCoordinator schedule;
  std::function<bool(const Frame&)> drop;  // true: the coordinator does not hear this data frame
  std::function<bool(std::vector<uint8_t>&)> tamper;  // true: it hears the changed PSDU instead
  crypto::SoftwareAesEngine aes;
  std::vector<Delivery> deliveries;
  std::vector<Lost> lost;
};

struct StreamNode : phy::RadioObserver, BeaconTrackerObserver, BsnBatchSource {
  StreamNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, uint32_t aIndex, uint32_t aRateHz,
             uint8_t aBeaconOrder)
      : radio(aMedium, phy::Position{1.0 + 0.1 * aIndex, 0, 0}),
        tracker(aScheduler, *this),
        device(aScheduler, radio, *this),
        index(aIndex),
        period(kUsPerSecond / aRateHz),
        phase(static_cast<TimeUs>(aIndex) * 137 % (kUsPerSecond / aRateHz)),
        beaconOrder(aBeaconOrder) {
    radio.SetObserver(this);
    (void)radio.SetChannel(kStreamChannel);
    (void)radio.Receive();
  }
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override { (void)device.HandleTxDone(aStatus, aSfdTime); }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    if ((aFrame.psdu[0] & 7) == 0 && dropBeacon && dropBeacon(beaconsSeen++)) return;
    (void)tracker.HandleRxFrame(aFrame);
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
  void HandleBeaconNotify(const TrackedBeacon& aBeacon) override { device.HandleBeacon(aBeacon); }
  void HandleSyncLoss(Status) override {
    ++syncLosses;
    tracker.Start(kStreamPan, 0x0000, beaconOrder);  // MLME-SYNC again
  }
  // Batches of 8 + 6 + sampleOctets (n - 1) octets: first sample index,
  // count, node, filler. As many samples as fit the slot's room; the rest
  // wait for the next batch (overflow rule).
  void WriteBatch(TimeUs aCloseTime, MutableByteView aOut, uint8_t& aLength) override {
    aLength = 0;
    const uint32_t upTo = aCloseTime < phase ? 0 : static_cast<uint32_t>((aCloseTime - phase) / period + 1);
    acquired = upTo > acquired ? upTo : acquired;
    if (upTo <= next || aOut.size < 14) return;
    uint32_t count = upTo - next;
    const uint32_t fits = static_cast<uint32_t>((aOut.size - 14) / sampleOctets + 1);
    if (count > fits) count = fits;
    if (count > 255) count = 255;
    const size_t length = 14 + sampleOctets * (count - 1);
    std::memset(aOut.data, 0, length);
    std::memcpy(aOut.data, &next, 4);
    aOut.data[4] = static_cast<uint8_t>(count);
    aOut.data[5] = static_cast<uint8_t>(index);
    aLength = static_cast<uint8_t>(length);
    largestBatch = length > largestBatch ? length : largestBatch;
    next += count;
  }
  bool HasBacklog() const override { return next < acquired; }
  TimeUs SampleTime(uint32_t aIndex) const { return phase + static_cast<TimeUs>(aIndex) * period; }

  phy::SimRadio radio;
  BeaconTracker tracker;
  BsnStreamDevice device;
  uint32_t index;
  TimeUs period;
  TimeUs phase;
  uint8_t beaconOrder;
  uint32_t next = 0;
  uint32_t acquired = 0;      // samples acquired up to the last batch close
  size_t sampleOctets = 4;    // octets per sample after the first
  size_t largestBatch = 0;
  uint32_t beaconsSeen = 0;
  uint32_t syncLosses = 0;
  std::function<bool(uint32_t)> dropBeacon;  // by beacon count at this node
  crypto::SoftwareAesEngine aes;
  OutgoingFrameCounter frameCounter;
};

inline BsnStreamRequest OrientationRequest(uint16_t aRateHz) {
  BsnStreamRequest request;
  request.rateHz = aRateHz;
  request.headerOctets = 6;
  request.firstSampleOctets = 8;
  request.sampleOctets = 4;
  return request;
}

struct StreamStar {
  StreamStar(size_t aNodes, uint32_t aRateHz, const BsnScheduleConfig& aConfig = {}, uint64_t aSeed = 5)
      : config(aConfig), scheduler(aSeed), medium(scheduler, aSeed) {
    medium.AddObserver(&air);
    coordinator = std::make_unique<StreamCoordinator>(scheduler, medium, config);
    if (config.secured) coordinator->schedule.EnableSecurity(coordinator->aes, kStreamKey);
    for (size_t i = 0; i < aNodes; ++i) {
      nodes.push_back(std::make_unique<StreamNode>(scheduler, medium, static_cast<uint32_t>(i), aRateHz,
                                                   config.beaconOrder));
      admissions.push_back(coordinator->schedule.Admit(static_cast<ShortAddress>(0x0100 + i),
                                                       OrientationRequest(static_cast<uint16_t>(aRateHz))));
      BsnDeviceConfig device;
      device.panId = kStreamPan;
      device.shortAddress = static_cast<ShortAddress>(0x0100 + i);
      device.stream = admissions.back().stream;
      nodes.back()->device.Configure(device);
      if (config.secured) {
        // The network key on both sides (key id mode 0), the node's
        // extended address for the nonce.
        BsnDeviceSecurity security;
        security.aes = &nodes.back()->aes;
        std::memcpy(security.key, kStreamKey, sizeof(kStreamKey));
        security.extendedAddress = StreamNodeExtended(i);
        security.frameCounter = &nodes.back()->frameCounter;
        nodes.back()->device.SetSecurity(security);
        (void)coordinator->schedule.SetStreamExtendedAddress(device.shortAddress, StreamNodeExtended(i));
      }
      nodes.back()->tracker.Start(kStreamPan, 0x0000, config.beaconOrder);
    }
    std::vector<uint32_t> ids{coordinator->radio.NodeId()};
    for (auto& node : nodes) ids.push_back(node->radio.NodeId());
    for (size_t i = 0; i < ids.size(); ++i) {
      for (size_t j = i + 1; j < ids.size(); ++j) medium.SetLinkPathLoss(ids[i], ids[j], 60.0);
    }
  }
  Error Start() { return coordinator->Start(config); }

  BsnScheduleConfig config;
  VirtualScheduler scheduler;
  phy::Medium medium;
  AirRecorder air;
  std::unique_ptr<StreamCoordinator> coordinator;
  std::vector<std::unique_ptr<StreamNode>> nodes;
  std::vector<BsnAdmission> admissions;
};

}  // namespace bsn::mac::test
