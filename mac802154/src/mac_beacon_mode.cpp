// Beacon-enabled PAN inside the Mac (802.15.4-2006 7.5.1, 7.5.2.4, 7.5.4):
// the PAN coordinator's beacons on schedule (BeaconTransmitter), a device's
// MLME-SYNC beacon tracking and MLME-SYNC-LOSS (BeaconTracker), and the
// CAP access of every frame with slotted CSMA-CA (SlottedCsmaTransmitter)
// followed by the Mac's usual ACK wait and retries (mac_tx.cpp).
#include "bsn/mac/mac.hpp"

namespace bsn::mac {

namespace {
// How long after the expected SHR a device keeps its receiver on for a
// beacon that has not come (the tracker counts it missed by then): the
// longest frame's airtime plus one backoff period of guard.
constexpr TimeUs kBeaconWindowAfterUs = phy::FrameAirtimeUs(phy::kMaxPsduLength) + kUnitBackoffUs;
}  // namespace

Status Mac::MlmeStartRequest(const MlmeStartParams& aParams) {
  const bool beaconEnabled = aParams.beaconOrder != kNonBeaconOrder;
  if (beaconEnabled) {
    if (!aParams.panCoordinator) return Status::kInvalidParameter;  // only the PAN coordinator's schedule
    if (SuperframeTiming::Validate(aParams.beaconOrder, aParams.superframeOrder) != Error::kNone) {
      return Status::kInvalidParameter;
    }
    if (SuperframeTiming(aParams.beaconOrder, aParams.superframeOrder).CapEndUs(15) < kMinCapUs) {
      return Status::kInvalidParameter;
    }
    // The GTS manager and a content hook both lay out the CFP (mac.hpp).
    if (aParams.gtsPermit && mBeaconContent != nullptr) return Status::kInvalidParameter;
  } else if (aParams.superframeOrder != kNonBeaconOrder) {
    return Status::kInvalidParameter;  // BO = 15 means SO = 15 (7.5.1.1)
  }
  if (mTracker.IsTracking()) return Status::kInvalidParameter;  // a device that follows another's beacon
  const Status status = MlmeStartRequest(aParams.panId, aParams.channel, aParams.panCoordinator);
  if (status != Status::kSuccess) return status;
  mBeaconTx.Stop();
  mGtsCoordinator = false;
  mPib.beaconOrder = aParams.beaconOrder;
  mPib.superframeOrder = aParams.superframeOrder;
  mPib.battLifeExt = aParams.battLifeExt;
  if (!beaconEnabled) return Status::kSuccess;

  BeaconStartParams start;
  start.panId = aParams.panId;
  start.shortAddress = mPib.shortAddress;
  start.beaconOrder = aParams.beaconOrder;
  start.superframeOrder = aParams.superframeOrder;
  start.battLifeExt = aParams.battLifeExt;
  start.associationPermit = mPib.associationPermit;
  start.firstBeaconTime = aParams.startTime;
  mBeaconTx.SetNextBsn(mPib.bsn);
  mBeaconTx.SetBeaconContent(this);
  if (mBeaconTx.SetBeaconPayload(ByteView(mPib.beaconPayload, mPib.beaconPayloadLength)) != Error::kNone ||
      mBeaconTx.Start(start) != Error::kNone) {
    mPib.beaconOrder = kNonBeaconOrder;
    mPib.superframeOrder = kNonBeaconOrder;
    return Status::kInvalidParameter;
  }
  StartGts(aParams);
  return Status::kSuccess;
}

void Mac::SetBeaconTimeSource(const NetworkTimeSource* aSource) {
  mBeaconTx.SetTimeSource(aSource);
  // The room for macBeaconPayload shrinks by the timestamp; keep what fits.
  if (mBeaconTx.SetBeaconPayload(ByteView(mPib.beaconPayload, mPib.beaconPayloadLength)) != Error::kNone) {
    mPib.beaconPayloadLength = 0;
    IgnoreError(mBeaconTx.SetBeaconPayload(ByteView()));
  }
}

Status Mac::MlmeSyncRequest(uint8_t aChannel) {
  if (!phy::IsValidChannel(aChannel) || mPib.panId == kBroadcastPanId ||
      mPib.coordShortAddress >= kShortAddressUseExtended) {
    return Status::kInvalidParameter;
  }
  if (mBeaconTx.IsRunning()) return Status::kInvalidParameter;
  if (mScanning) return Status::kScanInProgress;
  if (aChannel != mRadio.GetChannel()) {
    const Status status = SetChannel(aChannel);
    if (status != Status::kSuccess) return status;
  }
  mInBeaconWindow = false;
  mBeaconWindowTimer.Stop();
  mTracker.Start(mPib.panId, mPib.coordShortAddress, mPib.beaconOrder);
  UpdateReceiver();  // on while searching
  return Status::kSuccess;
}

// A beacon-enabled PAN from this Mac's point of view: it sends the beacons,
// or it follows (or searches for) a coordinator's. Scans use unslotted
// access on whatever channel they visit.
// A device whose macBeaconOrder says beacon-enabled (set from the tracked
// beacon) but which lost the beacon sends nothing until MLME-SYNC again.
bool Mac::BeaconEnabled() const {
  return !mScanning && (mBeaconTx.IsRunning() || mTracker.IsTracking() ||
                        (!mPib.panCoordinator && mPib.beaconOrder != kNonBeaconOrder));
}

SuperframeSync Mac::CurrentSync() const {
  if (mBeaconTx.IsRunning()) return mBeaconTx.CurrentSync();
  if (mTracker.IsSynchronised()) return mTracker.Sync();
  return SuperframeSync{};
}

// Slotted CSMA-CA for mCurrent (first attempt or a retry after a missing
// ACK). Without a beacon yet, the frame waits for one.
void Mac::StartSlotted() {
  mTxState = TxState::kBackoff;
  const SuperframeSync sync = CurrentSync();
  if (!sync.valid) {
    if (mTracker.IsTracking() || mBeaconTx.IsRunning()) {
      mWaitingForBeacon = true;
    } else {
      FailSlottedLater(Status::kChannelAccessFailure);  // no CAP to send in (sync lost)
    }
    return;
  }
  mWaitingForBeacon = false;
  mSlotted.SetParameters(mPib.minBe, mPib.maxBe, mPib.maxCsmaBackoffs);
  if (mTrace != nullptr) mTrace->HandleTxStart(mCurrent.sequence, mRetries, mScheduler.Now());
  const Error error = mSlotted.Send(sync, mCurrent.psdu, mCurrent.length, mCurrent.ackRequest);
  if (error == Error::kInvalidArgs) {
    // The transaction is longer than the whole CAP: it can never go (7.5.1.4).
    FailSlottedLater(Status::kFrameTooLong);
  } else if (error != Error::kNone) {
    FailSlottedLater(Status::kChannelAccessFailure);
  }
}

// The confirm of a frame that cannot contend goes out from the backoff
// timer, so a request that returned SUCCESS never confirms inside itself.
void Mac::FailSlottedLater(Status aStatus) {
  mSlottedFailure = aStatus;
  mBackoffTimer.StartIn(0);
}

void Mac::HandleSlottedTxDone(Status aStatus, TimeUs aSfdTime) {
  if (mTxState != TxState::kBackoff) return;
  if (aStatus != Status::kSuccess) {
    FinishCurrent(Status::kChannelAccessFailure, false);
    return;
  }
  ++mCounters.txFrames;
  mLastSfdTime = aSfdTime;
  if (mCurrent.ackRequest) {
    // The same macAckWaitDuration and macMaxFrameRetries as in a nonbeacon
    // PAN (7.5.6.4.2); a retry contends again in the CAP.
    mTxState = TxState::kWaitAck;
    mAckTimer.StartIn(kAckWaitUs);
  } else {
    FinishCurrent(Status::kSuccess, false);
  }
}

void Mac::HandleBeaconTxDone() {
  ++mCounters.txBeacons;
  mPib.bsn = static_cast<uint8_t>(mBeaconTx.LastBsn() + 1);
  const SuperframeSync sync = mBeaconTx.CurrentSync();
  mSlotted.UpdateSync(sync);
  ServeReceiveGts();
  if (mWaitingForBeacon && mTxState == TxState::kBackoff) StartSlotted();
}

void Mac::UpdateBeacon(BeaconFields& aFields) {
  // PIB values as they are now, not as they were at MLME-START.
  aFields.superframe.associationPermit = mPib.associationPermit;
  aFields.superframe.batteryLifeExtension = mPib.battLifeExt;
  // Either the Mac's GTSs or a content hook (never both: mac.hpp).
  if (mGtsCoordinator) mGtsManager.UpdateBeacon(aFields);
  if (mBeaconContent != nullptr) mBeaconContent->UpdateBeacon(aFields);
}

Error Mac::WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) {
  if (mBeaconContent != nullptr) return mBeaconContent->WriteBeaconPayload(aOut, aLength);
  aLength = 0;
  return Error::kNone;
}

void Mac::HandleBeaconNotify(const TrackedBeacon& aBeacon) {
  ++mCounters.rxTrackedBeacons;
  // The PAN's orders as the beacon states them (7.5.4.1).
  mPib.beaconOrder = aBeacon.superframe.beaconOrder;
  mPib.superframeOrder = aBeacon.superframe.superframeOrder;
  mSlotted.UpdateSync(mTracker.Sync());
  mGts.HandleBeacon(aBeacon, mTracker.Sync());  // descriptors, GTS windows (mac_gts.cpp)
  if (mScheduleClient != nullptr) mScheduleClient->HandleTrackedBeacon(aBeacon);
  mInBeaconWindow = false;
  ArmBeaconWindow();
  if (mWaitingForBeacon && mTxState == TxState::kBackoff) StartSlotted();
  UpdateReceiver();
}

void Mac::HandleSyncLoss(Status aReason) {
  ++mCounters.syncLosses;
  mBeaconWindowTimer.Stop();
  mInBeaconWindow = false;
  // A frame that contends in (or waits for) a CAP nobody announces any more
  // cannot go; later frames fail the same way until MLME-SYNC again.
  if (mTxState == TxState::kBackoff || mTxState == TxState::kWaitAck) {
    mSlotted.Cancel();
    mWaitingForBeacon = false;
    FinishCurrent(Status::kChannelAccessFailure, false);
  }
  // A device that lost its coordinator's beacon loses its GTSs (7.5.7.6);
  // frames waiting for one fail like those waiting for the CAP.
  if (mGts.IsRequestPending()) mUpper.HandleMlmeGtsConfirm(mGtsRequest, Status::kNoData);
  mGts.Clear(Status::kChannelAccessFailure);
  mUpper.HandleMlmeSyncLossIndication(aReason);
  UpdateReceiver();
}

// With macRxOnWhenIdle false the receiver is on from one backoff period
// before the expected beacon until it came or counts as missed.
void Mac::ArmBeaconWindow() {
  if (mPib.rxOnWhenIdle || !mTracker.IsSynchronised()) return;
  const TimeUs start = mTracker.NextBeaconWindowStart();
  if (start == kTimeNever) return;
  mBeaconWindowTimer.StartAt(start > mScheduler.Now() ? start : mScheduler.Now());
}

void Mac::HandleBeaconWindowTimer() {
  if (!mTracker.IsTracking()) return;
  if (!mInBeaconWindow) {
    mInBeaconWindow = true;
    mBeaconWindowTimer.StartAt(mTracker.NextBeaconWindowStart() + kUnitBackoffUs + kBeaconWindowAfterUs);
  } else {
    // Missed: the tracker has moved its expectation on by one interval.
    mInBeaconWindow = false;
    ArmBeaconWindow();
  }
  UpdateReceiver();
}

}  // namespace bsn::mac
