// A beacon-enabled star over the simulated Medium: a coordinator sending
// beacons (receiving data without ACKs unless a test turns them on) and
// devices that track the beacon and send in the CAP with slotted CSMA-CA.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "../mac/air_log.hpp"
#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/gts_device.hpp"
#include "bsn/mac/beacon/gts_manager.hpp"
#include "bsn/mac/beacon/network_clock.hpp"
#include "bsn/mac/beacon/slotted_csma_ca.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/byte_writer.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::mac::test {

constexpr PanId kPan = 0x1234;
constexpr uint8_t kChannel = 20;

struct CoordinatorNode : phy::RadioObserver {
  CoordinatorNode(VirtualScheduler& aScheduler, phy::Medium& aMedium)
      : radio(aMedium, phy::Position{0, 0, 0}), beacons(aScheduler, radio, 0x40) {
    radio.SetObserver(this);
    (void)radio.SetChannel(kChannel);
    (void)radio.Receive();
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
    if (ParseFrame(ByteView(aFrame.psdu, aFrame.length), frame) != Error::kNone) return;
    if (deafTo && frame.IsData() && deafTo(frame.sequence)) return;  // as if the frame were lost
    if (sendAcks && frame.ackRequest && frame.fcsOk) {
      // aTurnaroundTime after the frame (the radio adds it), 7.5.6.4.2.
      ByteWriter writer(ack, sizeof(ack));
      if (WriteAck(frame.sequence, false, writer) == Error::kNone &&
          radio.Transmit(ack, static_cast<uint8_t>(writer.Length())) == Error::kNone) {
        ackInFlight = true;
      }
    }
    if (frame.IsData()) {
      ++dataFrames;
      received.push_back({frame.src.shortAddress, aFrame.sfdTime});
      if (gts != nullptr) gts->NoteUsed(frame.src.shortAddress, false);
    } else if (frame.IsCommand() && frame.command.id == CommandId::kGtsRequest && gts != nullptr &&
               frame.src.IsShort()) {
      indications.push_back(gts->HandleRequest(frame.src.shortAddress, frame.command.gts));
    }
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}

  struct Rx {
    ShortAddress src;
    TimeUs sfdTime;
  };
  phy::SimRadio radio;
  BeaconTransmitter beacons;
  GtsManager* gts = nullptr;
  bool sendAcks = false;                   // acknowledge frames that ask for it
  std::function<bool(uint8_t)> deafTo;     // by data frame sequence: true = not heard
  uint8_t ack[kAckPsduLength] = {};
  bool ackInFlight = false;
  uint32_t dataFrames = 0;
  std::vector<Rx> received;
  std::vector<GtsIndication> indications;
};

struct DeviceNode : phy::RadioObserver, BeaconTrackerObserver, SlottedCsmaObserver, GtsDeviceObserver {
  DeviceNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, double aX, uint64_t aStream, int32_t aPpb = 0,
             TimeUs aOffset = 0)
      : radio(aMedium, phy::Position{aX, 0, 0}),
        tracker(aScheduler, *this),
        csma(aScheduler, radio, aScheduler.CreateRng(aStream), *this),
        gts(aScheduler, radio, *this),
        clock(aPpb, aOffset),
        dropRng(aScheduler.CreateRng(aStream + 5000)) {
    radio.SetObserver(this);
    (void)radio.SetChannel(kChannel);
    (void)radio.Receive();
  }
  // RadioObserver
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override {
    csma.HandleTxDone(aStatus, aSfdTime);
    gts.HandleTxDone(aStatus, aSfdTime);
  }
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    // Frame errors on the beacon (independent per node) when a test asks.
    if (beaconDropProbability > 0 && (aFrame.psdu[0] & 7) == 0 && dropRng.Bernoulli(beaconDropProbability)) return;
    gts.HandleRxFrame(aFrame);
    (void)tracker.HandleRxFrame(aFrame);
  }
  void HandleCcaDone(bool aClear) override { csma.HandleCcaDone(aClear); }
  void HandleEnergyDetectDone(int8_t) override {}
  // BeaconTrackerObserver
  void HandleBeaconNotify(const TrackedBeacon& aBeacon) override {
    beaconShrs.push_back(aBeacon.shrStart);
    lastPayload.assign(aBeacon.payload.begin(), aBeacon.payload.end());
    TimeUs network = 0;
    if (ParseBeaconTimestamp(aBeacon.payload, network) == Error::kNone) {
      discipline.AddSync(clock.LocalTimeAt(aBeacon.sfdTime), network);
    }
    csma.UpdateSync(tracker.Sync());
    gts.HandleBeacon(aBeacon, tracker.Sync());
  }
  void HandleSyncLoss(Status aReason) override {
    syncLosses.push_back(aReason);
    if (resyncOnLoss) tracker.Start(kPan, 0x0000, 2);  // the next higher layer's MLME-SYNC again
  }
  // SlottedCsmaObserver
  void HandleSlottedTxDone(Status aStatus, TimeUs) override { txDone.push_back(aStatus); }
  // GtsDeviceObserver
  void HandleGtsConfirm(const GtsCharacteristics&, Status aStatus) override { gtsConfirms.push_back(aStatus); }
  void HandleGtsDeallocated(bool) override { ++gtsDeallocations; }

  // A data frame to the coordinator (into the CAP, or queued for the GTS),
  // an ACK requested only when asked.
  Error SendData(uint8_t aSequence, uint8_t aPayloadLength = 30, bool aInGts = false, bool aAckRequest = false) {
    Frame frame;
    frame.type = static_cast<uint8_t>(FrameType::kData);
    frame.sequence = aSequence;
    frame.ackRequest = aAckRequest;
    frame.panIdCompression = true;
    frame.dstPanId = kPan;
    frame.dst = MacAddress::Short(0x0000);
    frame.srcPanId = kPan;
    frame.src = MacAddress::Short(shortAddress);
    uint8_t payload[100] = {};
    frame.payload = ByteView(payload, aPayloadLength);
    uint8_t psdu[127];
    ByteWriter writer(psdu, sizeof(psdu));
    BSN_RETURN_IF_ERROR(WriteFrame(frame, writer));
    if (aInGts) return gts.Queue(psdu, static_cast<uint8_t>(writer.Length()));
    return csma.Send(tracker.Sync(), psdu, static_cast<uint8_t>(writer.Length()), false);
  }

  phy::SimRadio radio;
  BeaconTracker tracker;
  SlottedCsmaTransmitter csma;
  GtsDevice gts;
  DriftingClock clock;
  ShortAddress shortAddress = 0x0100;
  Rng dropRng;
  double beaconDropProbability = 0.0;
  bool resyncOnLoss = false;
  std::vector<Status> gtsConfirms;
  int gtsDeallocations = 0;
  ClockDiscipline discipline;
  std::vector<TimeUs> beaconShrs;
  std::vector<uint8_t> lastPayload;
  std::vector<Status> syncLosses;
  std::vector<Status> txDone;
};

struct BeaconStar {
  explicit BeaconStar(size_t aDevices, uint64_t aSeed = 3) : scheduler(aSeed), medium(scheduler, aSeed) {
    medium.AddObserver(&air);
    coordinator = std::make_unique<CoordinatorNode>(scheduler, medium);
    for (size_t i = 0; i < aDevices; ++i) {
      devices.push_back(std::make_unique<DeviceNode>(scheduler, medium, 1.0 + static_cast<double>(i), 100 + i));
    }
    LinkAll();
  }
  void LinkAll() {
    std::vector<uint32_t> ids{coordinator->radio.NodeId()};
    for (auto& device : devices) ids.push_back(device->radio.NodeId());
    for (size_t i = 0; i < ids.size(); ++i) {
      for (size_t j = i + 1; j < ids.size(); ++j) medium.SetLinkPathLoss(ids[i], ids[j], 60.0);
    }
  }

  VirtualScheduler scheduler;
  phy::Medium medium;
  AirLog air;
  std::unique_ptr<CoordinatorNode> coordinator;
  std::vector<std::unique_ptr<DeviceNode>> devices;
};

}  // namespace bsn::mac::test
