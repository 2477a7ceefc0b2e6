// Parameters of the MCPS and MLME primitives (802.15.4-2006 7.1), and the
// interface through which the MAC hands confirms and indications to the
// next higher layer.
#pragma once

#include <cstdint>

#include "bsn/mac/beacon.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/mac_command.hpp"
#include "bsn/mac/mac_constants.hpp"
#include "bsn/mac/mac_frame_security.hpp"
#include "bsn/mac/mac_status.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::mac {

// MCPS-DATA.request (7.1.1.1).
struct McpsDataRequest {
  AddressMode srcAddrMode = AddressMode::kShort;
  PanId dstPanId = 0xffff;
  MacAddress dst;
  ByteView msdu;  // Copied before the call returns.
  uint8_t msduHandle = 0;
  bool ackTx = true;       // TxOptions bit 0
  // TxOptions bit 1 (7.1.1.1): in a GTS, not the CAP. A device sends in its
  // transmit GTS (the destination is its coordinator); the PAN coordinator
  // sends in the destination device's receive GTS. INVALID_GTS: no such GTS.
  bool gts = false;
  bool indirect = false;   // TxOptions bit 2 (coordinator only)
  // SecurityLevel/KeyIdMode/KeySource/KeyIndex (7.1.1.1.1); used when the
  // Mac has a MacFrameSecurity (Mac::SetFrameSecurity), ignored otherwise.
  // Indirect frames are secured with the Mac's default security when sent.
  McpsSecurity security;
};

struct McpsDataConfirm {
  uint8_t msduHandle;
  Status status;
  TimeUs timestamp;  // SFD time of the (last) transmission
  uint8_t retries;   // retransmissions used
};

struct McpsDataIndication {
  PanId srcPanId;
  MacAddress src;
  PanId dstPanId;
  MacAddress dst;
  ByteView msdu;  // Valid during the call only.
  uint8_t mpduLinkQuality;
  int8_t rssiDbm;
  uint8_t dsn;
  TimeUs timestamp;  // SFD time
};

// PAN descriptor (Table 55).
struct PanDescriptor {
  MacAddress coordAddress;
  PanId coordPanId = 0;
  uint8_t logicalChannel = 0;
  SuperframeSpec superframe;
  bool gtsPermit = false;
  uint8_t linkQuality = 0;
  int8_t rssiDbm = 0;
  TimeUs timestamp = 0;
};

enum class ScanType : uint8_t { kEnergyDetect = 0, kActive = 1, kPassive = 2, kOrphan = 3 };

// MLME-SCAN.confirm (7.1.11.2).
struct ScanConfirm {
  Status status = Status::kSuccess;
  ScanType type = ScanType::kEnergyDetect;
  uint32_t unscannedChannels = 0;
  uint8_t resultListSize = 0;
  // ED scan: peak energy (dBm) per scanned channel, in scan order.
  uint8_t energyChannels[kNumChannels] = {};
  int8_t energyDbm[kNumChannels] = {};
  // Active scan.
  PanDescriptor panDescriptors[kMaxPanDescriptors];
};

// The next higher layer. Every call is made from scheduler context; views
// are valid during the call only. Default implementations ignore the event.
class MacUpper {
 protected:
  ~MacUpper() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void HandleMcpsDataConfirm(const McpsDataConfirm& aConfirm) { (void)aConfirm; }
  virtual void HandleMcpsDataIndication(const McpsDataIndication& aIndication) { (void)aIndication; }
  // Coordinator: a device asks to join; answer with Mac::MlmeAssociateResponse.
  virtual void HandleMlmeAssociateIndication(ExtendedAddress aDevice, const CapabilityInfo& aCapability) {
    (void)aDevice, (void)aCapability;
  }
  virtual void HandleMlmeAssociateConfirm(ShortAddress aAssocShortAddress, Status aStatus) {
    (void)aAssocShortAddress, (void)aStatus;
  }
  virtual void HandleMlmeDisassociateIndication(ExtendedAddress aDevice, uint8_t aReason) {
    (void)aDevice, (void)aReason;
  }
  virtual void HandleMlmeDisassociateConfirm(Status aStatus, const MacAddress& aDevice) {
    (void)aStatus, (void)aDevice;
  }
  // Result of a frame the MAC sent on the upper layer's behalf (association
  // response, orphan realignment).
  virtual void HandleMlmeCommStatusIndication(const MacAddress& aDst, Status aStatus) { (void)aDst, (void)aStatus; }
  virtual void HandleMlmeBeaconNotifyIndication(const PanDescriptor& aPan, ByteView aBeaconPayload) {
    (void)aPan, (void)aBeaconPayload;
  }
  virtual void HandleMlmeScanConfirm(const ScanConfirm& aConfirm) { (void)aConfirm; }
  // Coordinator: a device lost its coordinator; answer with Mac::MlmeOrphanResponse.
  virtual void HandleMlmeOrphanIndication(ExtendedAddress aOrphan) { (void)aOrphan; }
  virtual void HandleMlmePollConfirm(Status aStatus) { (void)aStatus; }
  // MLME-SYNC-LOSS.indication (7.1.15.2): BEACON_LOSS after aMaxLostBeacons
  // missed beacons of the tracked coordinator; frames waiting for the CAP
  // were confirmed CHANNEL_ACCESS_FAILURE. Call Mac::MlmeSyncRequest again
  // to search for the beacon.
  virtual void HandleMlmeSyncLossIndication(Status aReason) { (void)aReason; }
  // MLME-GTS.confirm (7.1.7.2) on the device: SUCCESS (allocated, or the
  // deallocation acknowledged), DENIED, NO_DATA (no descriptor within
  // aGTSDescPersistenceTime beacons), NO_ACK, CHANNEL_ACCESS_FAILURE.
  virtual void HandleMlmeGtsConfirm(const GtsCharacteristics& aCharacteristics, Status aStatus) {
    (void)aCharacteristics, (void)aStatus;
  }
  // MLME-GTS.indication (7.1.7.3): on the PAN coordinator, a GTS allocated
  // to aDevice or deallocated (by its request or by expiry); on a device
  // (aDevice its own address), a GTS the coordinator took back. A
  // deallocation has characteristics type 0.
  virtual void HandleMlmeGtsIndication(ShortAddress aDevice, const GtsCharacteristics& aCharacteristics) {
    (void)aDevice, (void)aCharacteristics;
  }
};

// MLME-START.request (7.1.14.1) of a PAN coordinator. beaconOrder 15 (the
// default): a nonbeacon PAN. 0 <= superframeOrder <= beaconOrder <= 14: a
// beacon every aBaseSuperframeDuration * 2^BO symbols, the first one's SHR
// at startTime (0 or a past time: as soon as the radio can), its active
// portion aBaseSuperframeDuration * 2^SO symbols (7.5.1.1).
struct MlmeStartParams {
  PanId panId = 0xffff;
  uint8_t channel = 11;
  bool panCoordinator = true;
  uint8_t beaconOrder = 15;
  uint8_t superframeOrder = 15;
  bool battLifeExt = false;
  TimeUs startTime = 0;
  // macGTSPermit with a beacon schedule: the Mac runs the GTS manager
  // (7.5.7) as the beacon's superframe and GTS fields. Not together with a
  // beacon content hook (Mac::SetBeaconContent): INVALID_PARAMETER.
  bool gtsPermit = false;
};

// MAC counters (frames, not octets).
struct MacCounters {
  uint32_t txFrames = 0;            // Frames put on air (retransmissions and ACKs included)
  uint32_t txAcks = 0;
  uint32_t txRetries = 0;           // Retransmissions after a missing ACK
  uint32_t txSuccess = 0;           // Requests confirmed SUCCESS
  uint32_t txNoAck = 0;             // Requests dropped after macMaxFrameRetries
  uint32_t txChannelAccessFailures = 0;  // Requests dropped by CSMA-CA
  uint32_t ccaBusy = 0;             // CCAs that found the channel busy
  uint32_t txQueueOverflows = 0;    // Requests refused (TRANSACTION_OVERFLOW)
  uint32_t transactionsExpired = 0;
  uint32_t rxFrames = 0;            // Frames with a good FCS that passed the filter
  uint32_t rxDuplicates = 0;
  uint32_t rxFcsErrors = 0;
  uint32_t rxMalformed = 0;
  uint32_t rxFiltered = 0;          // Dropped by address/PAN filtering
  uint32_t rxAcks = 0;
  // Frame security (Mac::SetFrameSecurity): received frames the incoming
  // procedure rejected (all statuses, replays included) and, of those,
  // replays and stale counters (COUNTER_ERROR); requests whose outgoing
  // procedure failed. MacSecurity::Counters() breaks them down by status.
  uint32_t rxSecurityFailures = 0;
  uint32_t rxReplays = 0;
  uint32_t txSecurityFailures = 0;
  // Beacon-enabled PAN: beacons this coordinator sent; beacons of the
  // tracked coordinator received; synchronisation losses.
  uint32_t txBeacons = 0;
  uint32_t rxTrackedBeacons = 0;
  uint32_t syncLosses = 0;
};

// Optional hook for tests and tools: the CSMA-CA and retry steps as they happen.
class MacTraceObserver {
 protected:
  ~MacTraceObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void HandleCsmaBackoff(uint8_t aNb, uint8_t aBe, uint32_t aPeriods, TimeUs aNow) {
    (void)aNb, (void)aBe, (void)aPeriods, (void)aNow;
  }
  virtual void HandleCca(bool aClear, TimeUs aNow) { (void)aClear, (void)aNow; }
  virtual void HandleTxStart(uint8_t aSequence, uint8_t aAttempt, TimeUs aNow) {
    (void)aSequence, (void)aAttempt, (void)aNow;
  }
  virtual void HandleTxResult(uint8_t aSequence, Status aStatus, TimeUs aNow) {
    (void)aSequence, (void)aStatus, (void)aNow;
  }
};

}  // namespace bsn::mac
