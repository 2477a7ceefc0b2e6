// CoordinatorBsnStreams: the BSN schedule inside the coordinator device.
#include "bsn/coordinator/coordinator_bsn_streams.hpp"

#include "bsn/app/frame_budget.hpp"
#include "bsn/coordinator/coordinator.hpp"
#include "bsn/coordinator/joiner_security.hpp"
#include "bsn/mac/security/network_security.hpp"

namespace bsn::coordinator {

bsn_StreamStatus ToStreamStatus(mac::BsnAdmissionStatus aStatus) {
  switch (aStatus) {
    case mac::BsnAdmissionStatus::kAdmitted: return bsn_StreamStatus_STREAM_STATUS_ADMITTED;
    case mac::BsnAdmissionStatus::kFrameTooLong: return bsn_StreamStatus_STREAM_STATUS_FRAME_TOO_LONG;
    case mac::BsnAdmissionStatus::kSuperframeFull: return bsn_StreamStatus_STREAM_STATUS_SUPERFRAME_FULL;
    case mac::BsnAdmissionStatus::kBeaconPayloadFull: return bsn_StreamStatus_STREAM_STATUS_BEACON_PAYLOAD_FULL;
    case mac::BsnAdmissionStatus::kTableFull: return bsn_StreamStatus_STREAM_STATUS_TABLE_FULL;
    case mac::BsnAdmissionStatus::kInvalidRequest:
    case mac::BsnAdmissionStatus::kAlreadyAdmitted:  // cannot happen: Admit releases a re-asking node first
      break;
  }
  return bsn_StreamStatus_STREAM_STATUS_INVALID_REQUEST;
}

CoordinatorBsnStreams::CoordinatorBsnStreams(Scheduler& aScheduler, mac::Mac& aMac, Coordinator& aApp,
                                             const CoordinatorBsnConfig& aConfig)
    : mScheduler(aScheduler), mApp(aApp), mConfig(aConfig) {
  aMac.SetBeaconContent(this);
  aMac.SetBeaconTimeSource(this);
  aMac.SetScheduleClient(this);
}

void CoordinatorBsnStreams::Start(mac::PanId aPanId) {
  mSchedule.reset();
  mSchedule.emplace(mScheduler, aPanId, mConfig.schedule, *this);
  if (const mac::KeyDescriptor* key = NetworkKey()) {
    mSchedule->EnableSecurity(*mAes, key->key);  // Else every slot frame is refused.
  }
  for (mac::BsnSlotBatchRestorer& restorer : mRestorers) restorer = mac::BsnSlotBatchRestorer{};
}

mac::BsnAdmission CoordinatorBsnStreams::Admit(mac::ShortAddress aAddress, const BsnStreamAsk& aAsk) {
  mac::BsnAdmission result;
  if (!mSchedule) return result;  // kInvalidRequest: no schedule yet
  const uint8_t existing = mSchedule->Plan().StreamOf(aAddress);
  if (existing != mac::kBsnNoOwner) {
    // Asked again (the answer was lost): the same stream. A node that left
    // or rejoined was released before (Coordinator), so it starts anew.
    result.status = mac::BsnAdmissionStatus::kAdmitted;
    result.stream = existing;
    result.slotUs = mSchedule->Plan().SlotUs();
    return result;
  }
  result = mSchedule->Admit(aAddress, aAsk.request);
  if (result.status != mac::BsnAdmissionStatus::kAdmitted) {
    ++mCounters.refused;
    return result;
  }
  ++mCounters.admitted;
  IgnoreError(mSchedule->SetStreamExtendedAddress(aAddress, aAsk.extendedAddress));
  mRestorers[result.stream] = mac::BsnSlotBatchRestorer{};
  const uint32_t period = (1000000u + aAsk.request.rateHz / 2u) / aAsk.request.rateHz;
  mRestorers[result.stream].Configure(period, aAsk.sample0TimeUs);
  return result;
}

void CoordinatorBsnStreams::Release(mac::ShortAddress aAddress) {
  if (mSchedule) IgnoreError(mSchedule->Release(aAddress));
}

const mac::KeyDescriptor* CoordinatorBsnStreams::NetworkKey() const {
  if (!mConfig.schedule.secured || mMacSecurity == nullptr) return nullptr;
  return mMacSecurity->Tables().LookupKey(
      mac::MakeIndexLookup(mac::KeyIdMode::kIndex, mMacSecurity->GetDefaultKeySource(), mac::kNetworkKeyIndex));
}

void CoordinatorBsnStreams::FollowNetworkKey() {
  const mac::KeyDescriptor* key = NetworkKey();
  if (key == nullptr || mSchedule->HasKey(key->key)) return;
  // A rotation switched the MAC's key (CoordinatorSecurity::SwitchKey):
  // the old key verifies a node's slot frames only until that node's first
  // frame under the new one, and at most for as long as a node may take to
  // switch. A node that misses the Switch-Key switches by itself
  // kNextKeySelfSwitchDelayUs after its Transport-Key arrived, and that
  // may still sit in our MAC queue at the switch (a 15 ms CAP per beacon
  // interval drains it; the switch waits up to 0.5 s for room in the queue,
  // Coordinator::HandleRotationTimer, but may then go without the queue
  // drained): twice the delay, plus two beacon intervals to the node's next
  // slot (one beacon may be missed).
  const TimeUs grace =
      2 * static_cast<TimeUs>(kNextKeySelfSwitchDelayUs) + 2 * mSchedule->Plan().Timing().BeaconIntervalUs();
  mSchedule->ChangeKey(key->key, grace);
}

bool CoordinatorBsnStreams::HandleScheduleRxFrame(const phy::RxFrame& aFrame) {
  if (!mSchedule) return false;
  // Checked per frame, not per beacon: no slot frame is verified under a
  // key the MAC no longer holds.
  if (mAes != nullptr) FollowNetworkKey();
  mLastRssiDbm = aFrame.rssiDbm;
  mLastLqi = aFrame.lqi;
  return mSchedule->HandleRxFrame(aFrame);
}

void CoordinatorBsnStreams::HandleBatch(uint8_t aStream, mac::ShortAddress aAddress, uint8_t aSequence,
                                        ByteView aMsdu) {
  uint8_t full[app::kMaxAppPayload];
  uint16_t length = 0;
  mac::BsnSlotBatchHeader header;
  if (mRestorers[aStream].Restore(aMsdu, MutableByteView(full, sizeof(full)), length, header) != Error::kNone) {
    ++mCounters.restoreFailures;  // The host sees the gap in the sample indices.
    return;
  }
  ++mCounters.batchesForwarded;
  mApp.ForwardSlotBatch(aAddress, aSequence, ByteView(full, length), mLastRssiDbm, mLastLqi);
}

void CoordinatorBsnStreams::HandleBatchesLost(uint8_t aStream, uint8_t, uint8_t aCount) {
  mCounters.batchesLost += aCount;
  mRestorers[aStream].MarkLost();  // The node's next batch carries its index again.
}

void CoordinatorBsnStreams::UpdateBeacon(mac::BeaconFields& aFields) {
  if (mSchedule) mSchedule->UpdateBeacon(aFields);
}

Error CoordinatorBsnStreams::WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) {
  aLength = 0;
  return mSchedule ? mSchedule->WriteBeaconPayload(aOut, aLength) : Error::kNone;
}

TimeUs CoordinatorBsnStreams::LocalTimeAt(TimeUs aSchedulerTime) const { return mApp.NetworkTimeAt(aSchedulerTime); }

}  // namespace bsn::coordinator
