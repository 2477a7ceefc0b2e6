// The IEEE 802.15.4-2006 MAC over the bsn::phy::Radio interface:
// nonbeacon and beacon-enabled PANs (mac_beacon_mode.cpp: beacons on
// schedule from MLME-START with BO < 15, MLME-SYNC beacon tracking and
// SYNC-LOSS, slotted CSMA-CA in the CAP for every frame of a beacon-enabled
// PAN, with the same ACK wait and retries), unslotted CSMA-CA, ACK and retransmission, duplicate
// rejection, filtering, ED/active/orphan scans, association and
// disassociation, indirect transmission with polling, coordinator
// realignment; an MCPS/MLME-style API (requests here, confirms and
// indications through MacUpper).
//
// One Mac per device; no heap, no globals. Everything runs in scheduler
// context. A request that fails at once returns its status and gets no
// confirm; a request that returns SUCCESS gets exactly one confirm later.
// The implementation is split by feature: mac.cpp (setup, PIB, radio
// events), mac_tx.cpp (queue, CSMA-CA, ACK wait, retries), mac_rx.cpp
// (filtering, ACK, duplicates, dispatch), mac_scan.cpp, mac_association.cpp
// (association, disassociation, orphan/realignment), mac_indirect.cpp
// (transaction queue, data requests, polling), mac_beacon_mode.cpp,
// mac_gts.cpp (MLME-GTS, data in GTSs).
#pragma once

#include <cstdint>

#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/gts_device.hpp"
#include "bsn/mac/beacon/gts_manager.hpp"
#include "bsn/mac/beacon/slotted_csma_ca.hpp"
#include "bsn/mac/csma_ca.hpp"
#include "bsn/mac/duplicate_filter.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/indirect_queue.hpp"
#include "bsn/mac/mac_pib.hpp"
#include "bsn/mac/mac_primitives.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/random.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

// A schedule that uses the radio outside the CAP (the BSN streams of
// bsn/mac/beacon: BsnStreamDevice sends in its slots, BsnStreamCoordinator
// takes the slot frames). The Mac tells it each tracked beacon and offers
// it every received frame and every transmission end before looking at
// them itself; its slots lie after the CAP, where the Mac sends nothing.
class MacScheduleClient {
 protected:
  ~MacScheduleClient() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void HandleTrackedBeacon(const TrackedBeacon& aBeacon) { (void)aBeacon; }
  // true: the frame was the schedule's (the Mac neither acknowledges nor delivers it).
  virtual bool HandleScheduleRxFrame(const phy::RxFrame& aFrame) {
    (void)aFrame;
    return false;
  }
  // true: the transmission that ended was the schedule's.
  virtual bool HandleScheduleTxDone(Error aStatus, TimeUs aSfdTime) {
    (void)aStatus, (void)aSfdTime;
    return false;
  }
};

class Mac final : public phy::RadioObserver,
                  private BeaconTrackerObserver,
                  private SlottedCsmaObserver,
                  private BeaconContent,
                  private GtsDeviceObserver,
                  private GtsExpiryObserver {
 public:
  // aRng drives CSMA-CA backoffs and the initial DSN/BSN (a seeded stream
  // in simulation). aExtendedAddress is aExtendedAddress of 7.4.1.
  Mac(Scheduler& aScheduler, phy::Radio& aRadio, Rng aRng, ExtendedAddress aExtendedAddress, MacUpper& aUpper);
  ~Mac();
  Mac(const Mac&) = delete;
  Mac& operator=(const Mac&) = delete;

  // ---- PIB (MLME-GET / MLME-SET) ----
  const MacPib& Pib() const { return mPib; }
  Status MlmeGet(PibAttribute aAttribute, uint32_t& aValue) const { return mPib.Get(aAttribute, aValue); }
  Status MlmeSet(PibAttribute aAttribute, uint32_t aValue);
  Status SetBeaconPayload(ByteView aPayload);
  ExtendedAddress GetExtendedAddress() const { return mExtendedAddress; }
  uint8_t GetChannel() const { return mRadio.GetChannel(); }
  Status SetChannel(uint8_t aChannel);  // phyCurrentChannel (MLME-SET of the PHY PIB)

  // ---- MLME ----
  // MLME-RESET: aborts everything, PIB back to defaults if aSetDefaultPib.
  void MlmeResetRequest(bool aSetDefaultPib);
  // MLME-START for a nonbeacon PAN (BO = SO = 15): become the PAN
  // coordinator of aPanId on aChannel, receiver on when idle.
  Status MlmeStartRequest(PanId aPanId, uint8_t aChannel, bool aPanCoordinator = true);
  // MLME-START with beacon and superframe order. With BO < 15 (PAN
  // coordinator only, else INVALID_PARAMETER) beacons go out on schedule
  // carrying macBeaconPayload (after the content hook's octets), macBSN,
  // macAssociationPermit and macBattLifeExt; beacon requests are then
  // ignored (7.5.2.1.2) and the coordinator's own frames use slotted
  // CSMA-CA in its CAP. INVALID_PARAMETER: orders outside
  // 0 <= SO <= BO <= 14 or a CAP under aMinCAPLength.
  Status MlmeStartRequest(const MlmeStartParams& aParams);
  // MLME-SYNC.request(TrackBeacon = TRUE) (7.1.15.1): search for the beacon
  // of macCoordShortAddress in macPANId on aChannel, then follow it every
  // beacon interval (a one-off sync without tracking is not offered). From
  // then on frames go in the CAP with slotted CSMA-CA. With
  // macRxOnWhenIdle false the receiver is on only around each expected
  // beacon (and while transmitting, waiting or polling). Loss:
  // MacUpper::HandleMlmeSyncLossIndication. INVALID_PARAMETER: no PAN or
  // no short coordinator address set, a bad channel, or a coordinator
  // sending its own beacons.
  Status MlmeSyncRequest(uint8_t aChannel);
  // The beacon the device tracks (valid while synchronised).
  bool IsBeaconSynchronised() const { return mTracker.IsSynchronised(); }
  const SuperframeSync& TrackedSync() const { return mTracker.Sync(); }
  const BeaconTracker& Tracker() const { return mTracker; }
  const BeaconTransmitter& BeaconSchedule() const { return mBeaconTx; }
  const SlottedCsmaCounters& SlottedCounters() const { return mSlotted.Counters(); }
  // Beacon content hooks of a beacon-enabled coordinator (the BSN
  // schedule): superframe/GTS fields and payload octets ahead of
  // macBeaconPayload; and the network time stamped into each beacon. The
  // Mac's own GTSs (MLME-START with gtsPermit) and a hook lay out the CFP
  // each their own way, so they do not combine: INVALID_PARAMETER while
  // the Mac runs GTSs (and MLME-START refuses gtsPermit with a hook set).
  Status SetBeaconContent(BeaconContent* aContent);
  void SetBeaconTimeSource(const NetworkTimeSource* aSource);
  void SetScheduleClient(MacScheduleClient* aClient) { mScheduleClient = aClient; }
  // MLME-SCAN: ED, active or orphan scan over the channels of aChannelMask
  // (bit k = channel k), aScanDuration 0..14 (ED/active: aBaseSuperframeDuration
  // * (2^n + 1) symbols per channel; orphan: macResponseWaitTime).
  Status MlmeScanRequest(ScanType aType, uint32_t aChannelMask, uint8_t aScanDuration);
  // MLME-ASSOCIATE.request (device): confirm after the coordinator's answer.
  Status MlmeAssociateRequest(uint8_t aChannel, PanId aCoordPanId, const MacAddress& aCoordAddress,
                              const CapabilityInfo& aCapability);
  // MLME-ASSOCIATE.response (coordinator): queued for indirect delivery;
  // MLME-COMM-STATUS.indication reports the outcome.
  Status MlmeAssociateResponse(ExtendedAddress aDevice, ShortAddress aAssocShortAddress, AssociationStatus aStatus);
  // MLME-DISASSOCIATE.request: a device to its coordinator (direct), or a
  // coordinator to a device (aTxIndirect: held until the device polls).
  Status MlmeDisassociateRequest(const MacAddress& aDevice, PanId aDevicePanId, DisassociationReason aReason,
                                 bool aTxIndirect);
  // MLME-ORPHAN.response (coordinator): realign an orphan that is a member.
  Status MlmeOrphanResponse(ExtendedAddress aOrphan, ShortAddress aShortAddress, bool aAssociatedMember);
  // MLME-POLL.request: data request to the coordinator; MLME-POLL.confirm
  // with SUCCESS when a frame came, NO_DATA when none was pending.
  Status MlmePollRequest(const MacAddress& aCoordAddress, PanId aCoordPanId);

  // MLME-GTS.request (7.1.7.1, 7.5.7.1): a device tracking its PAN
  // coordinator's beacon asks for (allocation) or gives back
  // (deallocation) a GTS; the GTS request command goes in the CAP with
  // slotted CSMA-CA, the ACK wait and retries. MLME-GTS.confirm follows.
  // NO_SHORT_ADDRESS: macShortAddress 0xfffe/0xffff; NO_BEACON: not
  // synchronised; INVALID_PARAMETER: a length of 0 or over 15, another
  // request pending, or a deallocation of a GTS the device does not have.
  Status MlmeGtsRequest(const GtsCharacteristics& aCharacteristics);
  // The PAN coordinator's GTSs (MLME-START with gtsPermit) and a device's.
  bool RunsGts() const { return mGtsCoordinator; }
  const GtsManager& GtsAllocations() const { return mGtsManager; }
  const GtsDevice& DeviceGts() const { return mGts; }

  // ---- MCPS ----
  Status McpsDataRequest(const ::bsn::mac::McpsDataRequest& aRequest);
  // Transactions waiting in the indirect queue.
  uint8_t PendingTransactions() const { return mIndirect.Size(); }

  const MacCounters& Counters() const { return mCounters; }
  // Frame security (mac_security_step.cpp): with aSecurity set, outgoing
  // data frames are secured per their request's McpsSecurity, the MAC's
  // own data requests and disassociation notifications and indirect data
  // per aDefault; every received frame (secured or not) passes the
  // incoming procedure after filtering and its ACK, before duplicate
  // rejection and delivery; rejections are counted and dropped. nullptr
  // (the default): no security, request parameters ignored, secured
  // frames received are dropped as rxSecurityFailures.
  void SetFrameSecurity(MacFrameSecurity* aSecurity, const McpsSecurity& aDefault = McpsSecurity{}) {
    mFrameSecurity = aSecurity;
    mDefaultSecurity = aDefault;
  }
  void SetTraceObserver(MacTraceObserver* aObserver) { mTrace = aObserver; }

  // RadioObserver.
  void HandleTxDone(Error aStatus, TimeUs aSfdTime) override;
  void HandleRxDone(const phy::RxFrame& aFrame) override;
  void HandleCcaDone(bool aClear) override;
  void HandleEnergyDetectDone(int8_t aMaxEnergyDbm) override;

 private:
  enum class TxPurpose : uint8_t {
    kData,
    kIndirect,           // A transaction sent after a data request
    kBeacon,
    kBeaconRequest,
    kAssociationRequest,
    kDataRequest,        // MLME-POLL
    kAssociationPoll,    // data request during association
    kDisassociation,
    kOrphanNotification,
    kRealignment,
    kGtsRequest,
  };
  enum class TxState : uint8_t { kIdle, kBackoff, kCca, kTransmitting, kWaitAck };
  enum class RadioOp : uint8_t { kNone, kCca, kTx, kAck, kEd };
  enum class AssocState : uint8_t { kIdle, kRequest, kWaitResponseTime, kPoll, kWaitFrame };
  enum class PollState : uint8_t { kIdle, kRequest, kWaitFrame };

  struct TxJob {
    uint8_t psdu[kMaxPsduLength];
    uint8_t length;
    uint8_t sequence;
    bool ackRequest;
    TxPurpose purpose;
    uint8_t handle;
    int8_t transaction;  // Indirect queue slot for kIndirect
    MacAddress dst;
  };

  // mac_beacon_mode.cpp
  bool BeaconEnabled() const;
  SuperframeSync CurrentSync() const;
  void StartSlotted();
  void FailSlottedLater(Status aStatus);
  bool RadioOwnedElsewhere() const { return mBeaconTx.IsTransmitting() || mSlotted.OwnsRadio() || mGts.OwnsRadio(); }
  void ArmBeaconWindow();
  void HandleBeaconWindowTimer();
  void HandleBeaconTxDone();
  // BeaconTrackerObserver, SlottedCsmaObserver, BeaconContent.
  void HandleBeaconNotify(const TrackedBeacon& aBeacon) override;
  void HandleSyncLoss(Status aReason) override;
  void HandleSlottedTxDone(Status aStatus, TimeUs aSfdTime) override;
  void UpdateBeacon(BeaconFields& aFields) override;
  Error WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) override;

  // mac_gts.cpp
  void StartGts(const MlmeStartParams& aParams);
  Status McpsDataInGts(Frame& aFrame, const ::bsn::mac::McpsDataRequest& aRequest);
  void HandleGtsRequestFrame(const Frame& aFrame);
  void HandleGtsRequestTxDone(Status aStatus);
  void NoteGtsUse(const Frame& aFrame, const phy::RxFrame& aRx);
  void ServeReceiveGts();
  // GtsDeviceObserver, GtsExpiryObserver.
  void HandleGtsConfirm(const GtsCharacteristics& aCharacteristics, Status aStatus) override;
  void HandleGtsDeallocated(bool aReceiveOnly) override;
  void HandleGtsFrameDone(uint8_t aHandle, Status aStatus, TimeUs aSfdTime, uint8_t aRetries) override;
  void HandleGtsReceiveWindow(bool aOpen) override;
  void HandleGtsExpired(const Gts& aGts) override;

  // mac.cpp
  void ResetState();
  void UpdateReceiver();
  bool WantsReceiver() const;
  MacAddress OwnAddress(AddressMode aMode) const;
  AddressMode PreferredSourceMode() const;

  // mac_tx.cpp. aSecurity: secure the frame so (nullptr: send it as it is).
  Error EnqueueFrame(Frame& aFrame, TxPurpose aPurpose, uint8_t aHandle, int8_t aTransaction = -1,
                     const McpsSecurity* aSecurity = nullptr);
  void StartNextTx();
  void StartCsma(bool aFirstAttempt);
  void ScheduleBackoff(TimeUs aNotBefore);
  void HandleBackoffTimer();
  void HandleAckTimer();
  void DoCca();
  void TransmitCurrent();
  void FinishCurrent(Status aStatus, bool aFramePending);
  void AfterRadioOp();
  void HandleTxComplete(const TxJob& aJob, Status aStatus, bool aFramePending);
  void DropStaleAssociationResponses(const MacAddress& aDevice);
  uint8_t NextDsn() { return mPib.dsn++; }

  // mac_security_step.cpp
  // Writes aFrame into aPsdu, secured when aSecurity and a MacFrameSecurity
  // are set; kSecurity with mLastSecurityStatus saying why.
  Error WriteTxFrame(Frame& aFrame, const McpsSecurity* aSecurity, uint8_t* aPsdu, uint8_t& aLength);
  const McpsSecurity* DefaultSecurity() const { return mFrameSecurity != nullptr ? &mDefaultSecurity : nullptr; }
  // Incoming procedure on a received frame: copies it into aPlain,
  // re-parses aFrame there and unsecures it. false: rejected (counted).
  bool UnsecureRxFrame(const phy::RxFrame& aRx, uint8_t* aPlain, Frame& aFrame);

  // mac_rx.cpp
  bool PreFilterRx(const phy::RxFrame& aRx);
  bool PassesFilter(const Frame& aFrame) const;
  bool AcceptsDestination(bool aHasDstPanId, PanId aDstPanId, const MacAddress& aDst) const;
  void SendAck(const Frame& aFrame);
  void HandleBeaconFrame(const Frame& aFrame, const phy::RxFrame& aRx);
  void HandleDataFrame(const Frame& aFrame, const phy::RxFrame& aRx);
  void HandleCommandFrame(const Frame& aFrame, const phy::RxFrame& aRx);
  void SendBeacon();

  // mac_scan.cpp
  void ScanNextChannel();
  void HandleScanTimer();
  void FinishScan(Status aStatus);
  void HandleRealignmentForScan(const Frame& aFrame);

  // mac_association.cpp
  void HandleAssociationRequestFrame(const Frame& aFrame);
  void HandleAssociationResponseFrame(const Frame& aFrame);
  void HandleDisassociationFrame(const Frame& aFrame);
  void HandleAssociationTxDone(TxPurpose aPurpose, Status aStatus, bool aFramePending);
  void FinishAssociation(ShortAddress aAddress, Status aStatus);
  void ClearAssociation();

  // mac_indirect.cpp
  void HandleDataRequestFrame(const Frame& aFrame);
  void HandleIndirectTimer();
  void ScheduleIndirectExpiry();
  void ReportTransaction(const Transaction& aTransaction, Status aStatus);
  void HandlePollTxDone(Status aStatus, bool aFramePending);
  void HandleResponseTimer();
  void FinishPoll(Status aStatus);

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  Rng mRng;
  ExtendedAddress mExtendedAddress;
  MacUpper& mUpper;
  MacTraceObserver* mTrace = nullptr;
  MacPib mPib;
  MacCounters mCounters;
  MacFrameSecurity* mFrameSecurity = nullptr;
  McpsSecurity mDefaultSecurity;
  Status mLastSecurityStatus = Status::kSuccess;

  // Transmit path.
  TxJob mQueue[kTxQueueCapacity];
  uint8_t mQueueHead = 0;
  uint8_t mQueueCount = 0;
  TxJob mCurrent;
  TxState mTxState = TxState::kIdle;
  RadioOp mRadioOp = RadioOp::kNone;
  bool mCcaDeferred = false;
  CsmaCa mCsma;
  uint8_t mRetries = 0;
  TimeUs mIfsUntil = 0;      // No new CCA before this (SIFS/LIFS after our frame)
  TimeUs mLastSfdTime = 0;
  uint8_t mAckPsdu[kAckPsduLength];
  Timer mBackoffTimer;
  Timer mAckTimer;

  // Receive path.
  DuplicateFilter mDuplicates;

  // Indirect transmission and polling.
  IndirectQueue mIndirect;
  Timer mIndirectTimer;
  PollState mPollState = PollState::kIdle;
  MacAddress mPollCoordinator;
  Timer mResponseTimer;  // association wait, poll frame wait

  // Association (device side).
  AssocState mAssocState = AssocState::kIdle;
  MacAddress mAssocCoordinator;
  PanId mAssocPanId = 0xffff;
  // Disassociation requested by this device (cleared when its frame completes).
  MacAddress mDisassocDevice;

  // Scanning.
  bool mScanning = false;
  ScanConfirm mScan;
  uint32_t mScanMask = 0;
  uint8_t mScanChannel = 0;      // current channel (0 before the first)
  uint8_t mScanDuration = 0;
  PanId mScanSavedPanId = 0xffff;
  uint8_t mScanSavedChannel = 0;
  Timer mScanTimer;

  // Beacon-enabled PAN (mac_beacon_mode.cpp).
  BeaconTransmitter mBeaconTx;
  BeaconTracker mTracker;
  SlottedCsmaTransmitter mSlotted;
  BeaconContent* mBeaconContent = nullptr;
  MacScheduleClient* mScheduleClient = nullptr;
  bool mWaitingForBeacon = false;  // mCurrent waits for the first beacon
  Status mSlottedFailure = Status::kSuccess;  // confirmed from the backoff timer, not inside the request
  bool mInBeaconWindow = false;
  Timer mBeaconWindowTimer;

  // GTSs (mac_gts.cpp): the manager on the PAN coordinator (beacon
  // content while mGtsCoordinator), the GTS transmitter on both sides.
  GtsManager mGtsManager;
  GtsDevice mGts;
  bool mGtsCoordinator = false;
  bool mGtsRequestInFlight = false;  // the command is in the CAP queue
  GtsCharacteristics mGtsRequest;
};

}  // namespace bsn::mac
