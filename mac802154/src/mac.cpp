// Mac: construction, PIB access, MLME-RESET/START, receiver policy, and the
// radio events that the feature files share.
#include "bsn/mac/mac.hpp"

#include <cstring>

namespace bsn::mac {

namespace {
// Slotted CSMA-CA draws from its own stream, seeded from a copy of the
// Mac's generator, so the nonbeacon draws (and every existing run) stay
// as they were.
Rng ForkRng(Rng aRng) {
  const uint64_t high = aRng.NextUint32();
  const uint64_t seed = high << 32 | aRng.NextUint32();
  return Rng(seed, 0x5851f42d4c957f2dULL);
}
}  // namespace

Mac::Mac(Scheduler& aScheduler, phy::Radio& aRadio, Rng aRng, ExtendedAddress aExtendedAddress, MacUpper& aUpper)
    : mScheduler(aScheduler),
      mRadio(aRadio),
      mRng(aRng),
      mExtendedAddress(aExtendedAddress),
      mUpper(aUpper),
      mCurrent(),
      mBackoffTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleBackoffTimer>, this),
      mAckTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleAckTimer>, this),
      mIndirectTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleIndirectTimer>, this),
      mResponseTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleResponseTimer>, this),
      mScanTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleScanTimer>, this),
      mBeaconTx(aScheduler, aRadio, 0),
      mTracker(aScheduler, *this),
      mSlotted(aScheduler, aRadio, ForkRng(aRng), *this),
      mBeaconWindowTimer(aScheduler, &Timer::Member<Mac, &Mac::HandleBeaconWindowTimer>, this),
      mGtsManager(SuperframeTiming()),
      mGts(aScheduler, aRadio, *this) {
  mRadio.SetObserver(this);
  mGtsManager.SetExpiryObserver(this);
  MlmeResetRequest(true);
}

Mac::~Mac() { mRadio.SetObserver(nullptr); }

void Mac::MlmeResetRequest(bool aSetDefaultPib) {
  mBackoffTimer.Stop();
  mAckTimer.Stop();
  mIndirectTimer.Stop();
  mResponseTimer.Stop();
  mScanTimer.Stop();
  mBeaconTx.Stop();
  mTracker.Stop();
  mSlotted.Cancel();
  mBeaconWindowTimer.Stop();
  IgnoreError(mRadio.Sleep());
  ResetState();
  if (aSetDefaultPib) {
    mPib = MacPib{};
    // macDSN and macBSN start at a random value (Table 86).
    mPib.dsn = static_cast<uint8_t>(mRng.Uniform(256));
    mPib.bsn = static_cast<uint8_t>(mRng.Uniform(256));
  }
  UpdateReceiver();
}

void Mac::ResetState() {
  mQueueHead = 0;
  mQueueCount = 0;
  mTxState = TxState::kIdle;
  mRadioOp = RadioOp::kNone;
  mCcaDeferred = false;
  mRetries = 0;
  mIfsUntil = 0;
  mDuplicates.Clear();
  while (mIndirect.Size() > 0) {
    for (int i = 0; i < kIndirectQueueCapacity; ++i) mIndirect.Remove(i);
  }
  mPollState = PollState::kIdle;
  mAssocState = AssocState::kIdle;
  mScanning = false;
  mWaitingForBeacon = false;
  mSlottedFailure = Status::kSuccess;
  mInBeaconWindow = false;
  mGts.Reset();
  mGtsCoordinator = false;
  mGtsRequestInFlight = false;
}

Status Mac::MlmeSet(PibAttribute aAttribute, uint32_t aValue) {
  const Status status = mPib.Set(aAttribute, aValue);
  if (status == Status::kSuccess && aAttribute == PibAttribute::kRxOnWhenIdle) UpdateReceiver();
  return status;
}

Status Mac::SetBeaconPayload(ByteView aPayload) {
  if (aPayload.size > kMaxBeaconPayloadLength) return Status::kInvalidParameter;
  if (aPayload.size != 0) std::memcpy(mPib.beaconPayload, aPayload.data, aPayload.size);
  mPib.beaconPayloadLength = static_cast<uint8_t>(aPayload.size);
  // Beacons on schedule carry it from the next one; kInvalidArgs when it
  // does not fit beside the network timestamp.
  if (mBeaconTx.SetBeaconPayload(aPayload) != Error::kNone) return Status::kInvalidParameter;
  return Status::kSuccess;
}

Status Mac::SetChannel(uint8_t aChannel) {
  if (!phy::IsValidChannel(aChannel)) return Status::kInvalidParameter;
  if (mTxState != TxState::kIdle || mScanning) return Status::kTxActive;
  if (mRadio.SetChannel(aChannel) != Error::kNone) return Status::kInvalidParameter;
  UpdateReceiver();
  return Status::kSuccess;
}

Status Mac::MlmeStartRequest(PanId aPanId, uint8_t aChannel, bool aPanCoordinator) {
  if (!phy::IsValidChannel(aChannel) || aPanId == kBroadcastPanId) return Status::kInvalidParameter;
  if (mPib.shortAddress == kBroadcastShortAddress) return Status::kNoShortAddress;  // 7.1.14.2
  if (mScanning) return Status::kScanInProgress;
  const Status status = SetChannel(aChannel);
  if (status != Status::kSuccess) return status;
  mPib.panId = aPanId;
  mPib.panCoordinator = aPanCoordinator;
  mPib.coordinator = true;
  mPib.rxOnWhenIdle = true;  // a nonbeacon coordinator listens all the time
  UpdateReceiver();
  return Status::kSuccess;
}

bool Mac::WantsReceiver() const {
  return mPib.rxOnWhenIdle || mPib.promiscuousMode || mTxState != TxState::kIdle || mQueueCount > 0 || mScanning ||
         mPollState != PollState::kIdle || mAssocState == AssocState::kWaitFrame ||
         mAssocState == AssocState::kPoll || mAssocState == AssocState::kRequest ||
         (mTracker.IsTracking() && (!mTracker.IsSynchronised() || mInBeaconWindow)) || mGts.WantsReceiver();
}

// A device with macRxOnWhenIdle false keeps its receiver off except while it
// transmits, waits for an ACK, polls or scans (7.1.1.1, 7.5.6.3).
void Mac::UpdateReceiver() {
  // Decided again when the operation ends (ours, a beacon, a slotted CCA or frame).
  if (mRadioOp != RadioOp::kNone || RadioOwnedElsewhere()) return;
  if (WantsReceiver()) {
    if (!mRadio.IsReceiving()) IgnoreError(mRadio.Receive());
  } else if (mRadio.IsReceiving()) {
    IgnoreError(mRadio.Sleep());
  }
}

AddressMode Mac::PreferredSourceMode() const {
  return mPib.shortAddress < kShortAddressUseExtended ? AddressMode::kShort : AddressMode::kExtended;
}

MacAddress Mac::OwnAddress(AddressMode aMode) const {
  if (aMode == AddressMode::kShort) return MacAddress::Short(mPib.shortAddress);
  if (aMode == AddressMode::kExtended) return MacAddress::Extended(mExtendedAddress);
  return MacAddress::None();
}

void Mac::HandleCcaDone(bool aClear) {
  if (mRadioOp != RadioOp::kCca) {
    if (mSlotted.IsBusy()) mSlotted.HandleCcaDone(aClear);
    return;
  }
  mRadioOp = RadioOp::kNone;
  if (mTrace != nullptr) mTrace->HandleCca(aClear, mScheduler.Now());
  if (aClear) {
    TransmitCurrent();
    return;
  }
  ++mCounters.ccaBusy;
  if (mCsma.HandleBusy()) {
    FinishCurrent(Status::kChannelAccessFailure, false);
  } else {
    ScheduleBackoff(0);
  }
  AfterRadioOp();
}

void Mac::HandleTxDone(Error aStatus, TimeUs aSfdTime) {
  if (mBeaconTx.HandleTxDone(aStatus, aSfdTime)) {
    HandleBeaconTxDone();
    AfterRadioOp();
    return;
  }
  if (mRadioOp == RadioOp::kNone && mScheduleClient != nullptr &&
      mScheduleClient->HandleScheduleTxDone(aStatus, aSfdTime)) {
    AfterRadioOp();
    return;
  }
  if (mRadioOp == RadioOp::kNone && mGts.OwnsRadio()) {
    ++mCounters.txFrames;  // a frame in a GTS (mac_gts.cpp)
    mGts.HandleTxDone(aStatus, aSfdTime);
    AfterRadioOp();
    return;
  }
  if (mRadioOp == RadioOp::kNone && mSlotted.IsBusy()) {
    // The slotted transmitter's frame: it reports through HandleSlottedTxDone.
    mSlotted.HandleTxDone(aStatus, aSfdTime);
    AfterRadioOp();
    return;
  }
  const RadioOp op = mRadioOp;
  mRadioOp = RadioOp::kNone;
  if (op == RadioOp::kTx) {
    mLastSfdTime = aSfdTime;
    // SIFS or LIFS after our frame before the next CCA (7.5.1.3).
    const TimeUs ifs = (mCurrent.length <= kMaxSifsFrameSize ? kMinSifsSymbols : kMinLifsSymbols) * kSymbolUs;
    mIfsUntil = mScheduler.Now() + ifs;
    if (aStatus != Error::kNone) {
      // Interrupted (channel change, sleep): count as a failed attempt.
      FinishCurrent(Status::kChannelAccessFailure, false);
    } else if (mCurrent.ackRequest) {
      mTxState = TxState::kWaitAck;
      mAckTimer.StartIn(kAckWaitUs);
    } else {
      FinishCurrent(Status::kSuccess, false);
    }
  }
  AfterRadioOp();
}

}  // namespace bsn::mac
