// The coordinator's side of the BSN streaming schedule (docs/streaming.md,
// "Wiring into the body network"): the schedule (BsnStreamCoordinator) as
// the beacon content of the coordinator's beacon-enabled PAN, the slot
// frames taken from the Mac (MacScheduleClient), each stream's
// BsnSlotBatchRestorer rebuilding the standard OrientationDeltaBatch, and
// the coordinator's network time stamped into every beacon. Batches go to
// the Coordinator, which forwards them to the host as NodeFrames of the
// orientation_delta_batch cluster, exactly like batches that came by APS.
// Portable core: fixed buffers, no heap.
#pragma once

#include <cstdint>
#include <optional>

#include "bsn/app/messages.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/bsn_slot_batch.hpp"
#include "bsn/mac/beacon/bsn_stream_coordinator.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::coordinator {

class Coordinator;

// The schedule of a beacon-enabled body network: BO 2 (61.44 ms), SO 0,
// 2 retransmission slots (BsnScheduleConfig's defaults).
struct CoordinatorBsnConfig {
  mac::BsnScheduleConfig schedule;
};

// A stream as the node asks for it: rate, batch size model and the network
// time of its sample index 0 (the restorer's sampling phase).
struct BsnStreamAsk {
  mac::BsnStreamRequest request;
  uint32_t sample0TimeUs = 0;  // network time mod 2^32
  mac::ExtendedAddress extendedAddress = 0;  // the node's, for the nonces of a secured schedule
};

// The app profile's StreamStatus for an admission result.
bsn_StreamStatus ToStreamStatus(mac::BsnAdmissionStatus aStatus);

struct CoordinatorBsnCounters {
  uint32_t batchesForwarded = 0;  // restored and handed to the Coordinator
  uint32_t restoreFailures = 0;   // slot batches the restorer refused (malformed, or not synced after a loss)
  uint32_t batchesLost = 0;       // reported lost by the schedule
  uint32_t admitted = 0;
  uint32_t refused = 0;
};

class CoordinatorBsnStreams final : public mac::MacScheduleClient,
                                    public mac::BsnStreamObserver,
                                    public mac::BeaconContent,
                                    public mac::NetworkTimeSource {
 public:
  // Hooks itself into aMac (beacon content, time source, schedule client);
  // the schedule starts with Start, once the PAN ID is known.
  CoordinatorBsnStreams(Scheduler& aScheduler, mac::Mac& aMac, Coordinator& aApp, const CoordinatorBsnConfig& aConfig);
  CoordinatorBsnStreams(const CoordinatorBsnStreams&) = delete;
  CoordinatorBsnStreams& operator=(const CoordinatorBsnStreams&) = delete;

  // A secured schedule (CoordinatorBsnConfig::schedule.secured) verifies
  // the slot frames with the network key aSecurity holds (CCM* ENC-MIC-32,
  // key id mode 0; docs/streaming.md, "Security of slot frames"), and
  // follows a rotation of it: before each slot frame the schedule takes
  // the MAC's current key, the previous one for a short grace
  // (FollowNetworkKey). Set before Start.
  void SetSecurity(crypto::AesEngine& aAes, mac::MacSecurity& aSecurity) {
    mAes = &aAes;
    mMacSecurity = &aSecurity;
  }
  // The network formed (or was restored) as aPanId: an empty schedule
  // from the next beacon on.
  void Start(mac::PanId aPanId);
  bool IsStarted() const { return mSchedule.has_value(); }
  const CoordinatorBsnConfig& Config() const { return mConfig; }

  // Admission (the node's request; refusal statuses in BsnAdmission). A
  // node that asks again while admitted (its answer was lost) gets the
  // same stream.
  mac::BsnAdmission Admit(mac::ShortAddress aAddress, const BsnStreamAsk& aAsk);
  void Release(mac::ShortAddress aAddress);

  const mac::BsnStreamCoordinator* Schedule() const { return mSchedule ? &*mSchedule : nullptr; }
  const CoordinatorBsnCounters& Counters() const { return mCounters; }

  // mac::MacScheduleClient.
  bool HandleScheduleRxFrame(const phy::RxFrame& aFrame) override;
  // mac::BsnStreamObserver.
  void HandleBatch(uint8_t aStream, mac::ShortAddress aAddress, uint8_t aSequence, ByteView aMsdu) override;
  void HandleBatchesLost(uint8_t aStream, uint8_t aFirstSequence, uint8_t aCount) override;
  // mac::BeaconContent: the schedule's (nothing before Start).
  void UpdateBeacon(mac::BeaconFields& aFields) override;
  Error WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) override;
  // mac::NetworkTimeSource: the coordinator's network time.
  TimeUs LocalTimeAt(TimeUs aSchedulerTime) const override;

 private:
  // The network key as the MAC holds it (key id mode 1 lookup of the
  // network's key source and index); nullptr: unsecured schedule or no key.
  const mac::KeyDescriptor* NetworkKey() const;
  // The schedule verifies under the MAC's current network key (a rotation
  // switched it: the old key for a grace, BsnStreamCoordinator::ChangeKey).
  void FollowNetworkKey();

  Scheduler& mScheduler;
  Coordinator& mApp;
  CoordinatorBsnConfig mConfig;
  std::optional<mac::BsnStreamCoordinator> mSchedule;
  mac::BsnSlotBatchRestorer mRestorers[mac::kBsnMaxStreams];
  crypto::AesEngine* mAes = nullptr;
  mac::MacSecurity* mMacSecurity = nullptr;
  // The last slot frame's reception, for the NodeFrame of the batch it brought.
  int8_t mLastRssiDbm = 0;
  uint8_t mLastLqi = 0;
  CoordinatorBsnCounters mCounters;
};

}  // namespace bsn::coordinator
