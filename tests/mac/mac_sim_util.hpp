// Multi-node MAC scenarios in virtual time over the simulated Medium: a
// node is a SimRadio + Mac + a MacUpper that records what it is told.
#pragma once

#include <memory>
#include <vector>

#include "air_log.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::mac::test {

struct Recorder : MacUpper {
  struct Received {
    McpsDataIndication indication;
    std::vector<uint8_t> msdu;
  };
  std::vector<McpsDataConfirm> dataConfirms;
  std::vector<Received> received;
  std::vector<std::pair<ShortAddress, Status>> associateConfirms;
  std::vector<ExtendedAddress> associateIndications;
  std::vector<std::pair<MacAddress, Status>> commStatus;
  std::vector<ScanConfirm> scans;
  std::vector<Status> polls;
  std::vector<std::pair<ExtendedAddress, uint8_t>> disassociateIndications;
  std::vector<std::pair<Status, MacAddress>> disassociateConfirms;
  std::vector<ExtendedAddress> orphans;
  std::vector<TimeUs> dataConfirmTimes;
  std::vector<Status> syncLosses;
  std::vector<std::vector<uint8_t>> beaconPayloads;
  std::vector<std::pair<GtsCharacteristics, Status>> gtsConfirms;
  std::vector<std::pair<ShortAddress, GtsCharacteristics>> gtsIndications;

  Mac* mac = nullptr;
  Scheduler* scheduler = nullptr;
  // Coordinator policy: address for each associating device (0 = deny).
  ShortAddress nextAddress = 0;
  ShortAddress orphanAddress = 0;

  void HandleMcpsDataConfirm(const McpsDataConfirm& aConfirm) override {
    dataConfirms.push_back(aConfirm);
    dataConfirmTimes.push_back(scheduler != nullptr ? scheduler->Now() : 0);
  }
  void HandleMcpsDataIndication(const McpsDataIndication& aIndication) override {
    received.push_back({aIndication, std::vector<uint8_t>(aIndication.msdu.begin(), aIndication.msdu.end())});
  }
  void HandleMlmeAssociateIndication(ExtendedAddress aDevice, const CapabilityInfo& aCapability) override {
    (void)aCapability;
    associateIndications.push_back(aDevice);
    if (mac != nullptr) {
      IgnoreStatus(mac->MlmeAssociateResponse(aDevice, nextAddress,
                                              nextAddress != 0 ? AssociationStatus::kSuccess
                                                               : AssociationStatus::kPanAccessDenied));
    }
  }
  void HandleMlmeAssociateConfirm(ShortAddress aAddress, Status aStatus) override {
    associateConfirms.emplace_back(aAddress, aStatus);
  }
  void HandleMlmeCommStatusIndication(const MacAddress& aDst, Status aStatus) override {
    commStatus.emplace_back(aDst, aStatus);
  }
  void HandleMlmeSyncLossIndication(Status aReason) override { syncLosses.push_back(aReason); }
  void HandleMlmeGtsConfirm(const GtsCharacteristics& aCharacteristics, Status aStatus) override {
    gtsConfirms.emplace_back(aCharacteristics, aStatus);
  }
  void HandleMlmeGtsIndication(ShortAddress aDevice, const GtsCharacteristics& aCharacteristics) override {
    gtsIndications.emplace_back(aDevice, aCharacteristics);
  }
  void HandleMlmeBeaconNotifyIndication(const PanDescriptor& aPan, ByteView aPayload) override {
    (void)aPan;
    beaconPayloads.emplace_back(aPayload.begin(), aPayload.end());
  }
  void HandleMlmeScanConfirm(const ScanConfirm& aConfirm) override { scans.push_back(aConfirm); }
  void HandleMlmePollConfirm(Status aStatus) override { polls.push_back(aStatus); }
  void HandleMlmeDisassociateIndication(ExtendedAddress aDevice, uint8_t aReason) override {
    disassociateIndications.emplace_back(aDevice, aReason);
  }
  void HandleMlmeDisassociateConfirm(Status aStatus, const MacAddress& aDevice) override {
    disassociateConfirms.emplace_back(aStatus, aDevice);
  }
  void HandleMlmeOrphanIndication(ExtendedAddress aOrphan) override {
    orphans.push_back(aOrphan);
    if (mac != nullptr) IgnoreStatus(mac->MlmeOrphanResponse(aOrphan, orphanAddress, orphanAddress != 0));
  }
  static void IgnoreStatus(Status) {}
};

struct Node {
  Node(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition, uint64_t aStream,
       ExtendedAddress aExt)
      : radio(aMedium, aPosition), mac(aScheduler, radio, aScheduler.CreateRng(aStream), aExt, upper) {
    upper.mac = &mac;
    upper.scheduler = &aScheduler;
  }
  phy::SimRadio radio;
  Recorder upper;
  Mac mac;
};

constexpr PanId kPan = 0xabcd;
constexpr uint8_t kChannel = 15;

// A coordinator (short 0x0000) and devices; all links at a fixed 60 dB loss
// (strong, error-free) unless a test changes them.
struct Star {
  explicit Star(size_t aDevices, uint64_t aSeed = 7) : scheduler(aSeed), medium(scheduler, aSeed) {
    medium.AddObserver(&air);
    coordinator = std::make_unique<Node>(scheduler, medium, phy::Position{0, 0, 0}, 1, 0x00124b0000000001ULL);
    IgnoreStatus(coordinator->mac.MlmeSet(PibAttribute::kShortAddress, 0x0000));
    IgnoreStatus(coordinator->mac.MlmeStartRequest(kPan, kChannel));
    IgnoreStatus(coordinator->mac.MlmeSet(PibAttribute::kAssociationPermit, 1));
    for (size_t i = 0; i < aDevices; ++i) {
      devices.push_back(std::make_unique<Node>(scheduler, medium, phy::Position{1.0 + static_cast<double>(i), 0, 0},
                                               100 + i, 0x00124b0000001000ULL + i));
      IgnoreError(devices.back()->radio.SetChannel(kChannel));
    }
    for (size_t i = 0; i < aDevices + 1; ++i) {
      for (size_t j = i + 1; j < aDevices + 1; ++j) medium.SetLinkPathLoss(NodeId(i), NodeId(j), 60.0);
    }
  }
  uint32_t NodeId(size_t aIndex) const {
    return aIndex == 0 ? coordinator->radio.NodeId() : devices[aIndex - 1]->radio.NodeId();
  }
  // Gives device i short address 0x0001 + i in the PAN without association.
  void Join(size_t aIndex) {
    Mac& mac = devices[aIndex]->mac;
    IgnoreStatus(mac.MlmeSet(PibAttribute::kPanId, kPan));
    IgnoreStatus(mac.MlmeSet(PibAttribute::kShortAddress, static_cast<uint32_t>(0x0001 + aIndex)));
    IgnoreStatus(mac.MlmeSet(PibAttribute::kCoordShortAddress, 0x0000));
  }
  static void IgnoreStatus(Status) {}

  VirtualScheduler scheduler;
  phy::Medium medium;
  AirLog air;
  std::unique_ptr<Node> coordinator;
  std::vector<std::unique_ptr<Node>> devices;
};

// MLME-START of a beacon-enabled PAN kPan on kChannel, first beacon at aStartTime.
inline MlmeStartParams BeaconStart(uint8_t aBo, uint8_t aSo, TimeUs aStartTime) {
  MlmeStartParams params;
  params.panId = kPan;
  params.channel = kChannel;
  params.beaconOrder = aBo;
  params.superframeOrder = aSo;
  params.startTime = aStartTime;
  return params;
}

inline McpsDataRequest DataTo(ShortAddress aDst, ByteView aMsdu, uint8_t aHandle, bool aAck = true) {
  McpsDataRequest request;
  request.dst = MacAddress::Short(aDst);
  request.dstPanId = kPan;
  request.msdu = aMsdu;
  request.msduHandle = aHandle;
  request.ackTx = aAck;
  return request;
}

}  // namespace bsn::mac::test
