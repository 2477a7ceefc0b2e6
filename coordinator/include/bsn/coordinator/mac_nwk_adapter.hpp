// The thin adapter between the 802.15.4 MAC (bsn::mac::Mac, MCPS/MLME
// requests with MacUpper confirms) and the NWK layer's view of it
// (nwk::MlmeSap + nwk::McpsDataSink, confirms through MlmeObserver and
// NwkDataService::HandleMacData). It adds the two things the coordinator
// application needs from the receive path that the NWK interfaces do not
// carry: the admission decision on MLME-ASSOCIATE.indication (allow-list)
// and the PHY metadata of the MCPS-DATA.indication being processed (SFD
// time, RSSI), which stays readable while the NWK and APS deliver that
// frame synchronously. It also chooses direct or indirect transmission per
// destination (rx-off-when-idle children are served from the MAC's
// indirect queue, 802.15.4-2006 7.5.6.3). Works for any device role; the
// test nodes use it too. nwk::MacAdapter (nwk/) does the same binding
// without those three additions; ED levels use its EnergyFromDbm so both
// compare channels on one scale.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/nwk/mac_adapter.hpp"
#include "bsn/nwk/mlme_sap.hpp"
#include "bsn/nwk/nlde.hpp"
#include "bsn/nwk/nwk_data_service.hpp"

namespace bsn::coordinator {

// MLME-SCAN duration exponent n: (2^n + 1) * aBaseSuperframeDuration symbols
// per channel (802.15.4-2006 7.1.11.1, Table 67). n = 3 is 138 ms.
constexpr uint8_t kDefaultScanDuration = 3;
static_assert(kDefaultScanDuration <= 14, "802.15.4-2006 Table 67: ScanDuration 0..14");

// PHY/MAC facts about the data frame currently being delivered upward.
struct RxMetadata {
  bool valid = false;
  uint16_t macSource = 0xffff;
  TimeUs sfdTime = 0;  // Scheduler time at the end of the SFD.
  int8_t rssiDbm = 0;
  uint8_t lqi = 0;
};

// Decisions the adapter asks of the application above.
class AdapterPolicy {
 protected:
  ~AdapterPolicy() = default;  // never deleted through the interface: no heap in the core

 public:
  // MLME-ASSOCIATE.indication: false refuses the device with
  // PAN_ACCESS_DENIED before the NWK sees the request.
  virtual bool AllowAssociation(uint64_t aDevice, uint8_t aCapability) = 0;
  // True if frames to NWK neighbour aShortAddress must wait in the
  // indirect queue for its data request (its receiver is off when idle).
  virtual bool IsRxOffWhenIdle(uint16_t aShortAddress) = 0;
  // The association response to aDevice was acknowledged (aDelivered) or
  // not: the device now knows its address and listens at it.
  virtual void HandleAssociationResponseSent(uint64_t aDevice, bool aDelivered) {
    (void)aDevice;
    (void)aDelivered;
  }
};

struct AdapterCounters {
  uint32_t associationsRefused = 0;  // Refused by AdapterPolicy::AllowAssociation.
  uint32_t rxNotShortSource = 0;     // Data frames from an extended source address: the NWK needs a short one.
  uint32_t txDirect = 0;
  uint32_t txIndirect = 0;
  uint32_t txFailures = 0;           // NO_ACK, CHANNEL_ACCESS_FAILURE, TRANSACTION_EXPIRED confirms.
  uint32_t txChannelAccessRetries = 0;  // Frames sent again after CHANNEL_ACCESS_FAILURE.
};

// Direct unicasts sent again after CHANNEL_ACCESS_FAILURE (a busy channel:
// another network, or a rogue flooding it). The MAC retries only a missing
// ACK (macMaxFrameRetries); a sensor batch is sent once, so a few ms of busy
// channel would lose it. Two more CSMA-CA rounds, for up to 4 frames in flight.
constexpr uint8_t kChannelAccessRetries = 2;
constexpr size_t kChannelAccessRetrySlots = 4;

class MacNwkAdapter final : public mac::MacUpper, public nwk::MlmeSap, public nwk::McpsDataSink {
 public:
  // Built before the MAC (the MAC's MacUpper is this adapter); nothing may
  // be called before Bind.
  MacNwkAdapter() = default;
  // mac::MacUpper's destructor is public and virtual, so this class has a
  // deleting destructor; this deallocation function keeps it from pulling
  // the global operator delete into bare-metal builds (never allocated with new).
  static void operator delete(void*, size_t) {}

  // The MAC below, the NWK above (the NLME observes management, aData
  // receives frames); aPolicy may be null (admit everyone, send everything
  // directly).
  void Bind(mac::Mac& aMac, nwk::MlmeObserver& aNlme, nwk::NwkDataService& aData, AdapterPolicy* aPolicy) {
    mMac = &aMac;
    mNlme = &aNlme;
    mData = &aData;
    mPolicy = aPolicy;
  }

  // The frame being delivered; valid only inside the NWK/APS indications
  // that a MCPS-DATA.indication triggers synchronously.
  const RxMetadata& CurrentRx() const { return mCurrentRx; }
  const AdapterCounters& Counters() const { return mCounters; }
  void SetScanDuration(uint8_t aDuration) { mScanDuration = aDuration; }

  // Beacon-enabled PAN (docs/streaming.md, "Wiring into the body network").
  // Coordinator: the network the NWK starts sends beacons with these orders
  // (MLME-START with BO/SO; 15/15, the default, is a nonbeacon PAN).
  void SetBeaconOrders(uint8_t aBeaconOrder, uint8_t aSuperframeOrder) {
    mBeaconOrder = aBeaconOrder;
    mSuperframeOrder = aSuperframeOrder;
  }
  // Device: before associating with a parent whose beacons say BO < 15 it
  // tracks them (MLME-SYNC), so the association and every later frame go
  // in the CAP with slotted CSMA-CA; after a SYNC-LOSS it searches again.
  void SetTrackBeacons(bool aTrack) { mTrackBeacons = aTrack; }
  bool TracksBeacons() const { return mTrackBeacons; }

  // nwk::MlmeSap.
  uint64_t ExtendedAddress() const override { return mMac->GetExtendedAddress(); }
  Error StartEdScan(uint32_t aChannelMask) override;
  Error StartActiveScan(uint32_t aChannelMask) override;
  Error StartNetwork(uint16_t aPanId, uint8_t aChannel, bool aPanCoordinator) override;
  Error Associate(uint8_t aChannel, uint16_t aPanId, uint16_t aCoordShortAddress, uint8_t aCapability) override;
  Error RespondAssociation(uint64_t aDevice, uint16_t aShortAddress, uint8_t aStatus) override;
  void SetShortAddress(uint16_t aAddress) override;
  void SetPanId(uint16_t aPanId) override;
  void SetChannel(uint8_t aChannel) override;
  void SetAssociationPermit(bool aPermit) override;
  void SetBeaconPayload(ByteView aPayload) override;
  void Reset() override;

  // nwk::McpsDataSink.
  Error SendMacData(uint16_t aMacDst, ByteView aMsdu) override;

  // mac::MacUpper.
  void HandleMcpsDataConfirm(const mac::McpsDataConfirm& aConfirm) override;
  void HandleMcpsDataIndication(const mac::McpsDataIndication& aIndication) override;
  void HandleMlmeAssociateIndication(mac::ExtendedAddress aDevice, const mac::CapabilityInfo& aCapability) override;
  void HandleMlmeAssociateConfirm(mac::ShortAddress aAssocShortAddress, mac::Status aStatus) override;
  void HandleMlmeCommStatusIndication(const mac::MacAddress& aDst, mac::Status aStatus) override;
  void HandleMlmeBeaconNotifyIndication(const mac::PanDescriptor& aPan, ByteView aBeaconPayload) override;
  void HandleMlmeScanConfirm(const mac::ScanConfirm& aConfirm) override;
  void HandleMlmeSyncLossIndication(mac::Status aReason) override;

 private:
  // Outstanding MCPS-DATA requests, by handle, so a failed confirm can
  // name its destination to the NLME (parent loss detection).
  static constexpr size_t kHandleSlots = 16;

  // A direct unicast kept until its confirm, to send again after a
  // channel access failure.
  struct RetrySlot {
    bool inUse = false;
    uint8_t handle = 0;
    uint8_t retriesLeft = 0;
    uint8_t length = 0;
    uint16_t dst = 0;
    uint8_t msdu[mac::kMaxMacPayloadLength] = {};
  };
  Error Submit(uint16_t aMacDst, ByteView aMsdu, uint8_t aRetriesLeft);

  mac::Mac* mMac = nullptr;
  nwk::MlmeObserver* mNlme = nullptr;
  nwk::NwkDataService* mData = nullptr;
  AdapterPolicy* mPolicy = nullptr;
  RxMetadata mCurrentRx;
  AdapterCounters mCounters;
  uint8_t mScanDuration = kDefaultScanDuration;
  uint8_t mBeaconOrder = mac::kNonBeaconOrder;
  uint8_t mSuperframeOrder = mac::kNonBeaconOrder;
  bool mTrackBeacons = false;
  // Beacon-enabled coordinators heard in scans (pan, short address), for
  // SetTrackBeacons: the last kBeaconPans.
  struct BeaconPan {
    uint16_t panId = 0xffff;
    uint16_t shortAddress = 0xffff;
  };
  static constexpr size_t kBeaconPans = 4;
  BeaconPan mBeaconPans[kBeaconPans];
  size_t mNextBeaconPan = 0;
  bool SendsBeacons(uint16_t aPanId, uint16_t aShortAddress) const;
  // Devices whose association response was delivered since their last
  // association request: a second response queued for a retry of the same
  // request expires later and must not free the child the first one made
  // (a beacon-enabled PAN's slow CAP makes such retries common).
  static constexpr size_t kAssociated = 8;
  uint64_t mAssociated[kAssociated] = {};
  size_t mNextAssociated = 0;
  bool WasAssociated(uint64_t aDevice) const;
  void SetAssociated(uint64_t aDevice, bool aAssociated);
  void RememberBeaconPan(uint16_t aPanId, uint16_t aShortAddress);
  uint8_t mNextHandle = 0;
  uint16_t mHandleDst[kHandleSlots] = {};
  RetrySlot mRetry[kChannelAccessRetrySlots];
};

}  // namespace bsn::coordinator
