#include "bsn/mac/beacon/bsn_stream_coordinator.hpp"

#include <cstring>

#include "bsn/crypto/constant_time.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/mac/security/frame_counter.hpp"
#include "bsn/phy/phy_constants.hpp"

namespace bsn::mac {
namespace {

constexpr TimeUs kSfdAfterShrStartUs = phy::kShrLength * phy::kByteUs;  // preamble + SFD
// A frame whose SHR starts this close before its slot still counts as in it
// (the sender's timer and clock may be a little early).
constexpr TimeUs kSlotToleranceUs = 32;

uint8_t SequenceDistance(uint8_t aFrom, uint8_t aTo) { return static_cast<uint8_t>(aTo - aFrom); }

}  // namespace

BsnStreamCoordinator::BsnStreamCoordinator(Scheduler& aScheduler, PanId aPanId, const BsnScheduleConfig& aConfig,
                                           BsnStreamObserver& aObserver)
    : mScheduler(aScheduler), mPanId(aPanId), mObserver(aObserver), mPlan(aConfig) {}

BsnAdmission BsnStreamCoordinator::Admit(ShortAddress aAddress, const BsnStreamRequest& aRequest) {
  const BsnAdmission result = mPlan.Admit(aAddress, aRequest);
  if (result.status == BsnAdmissionStatus::kAdmitted) mStreams[result.stream] = StreamState{};
  return result;
}

Error BsnStreamCoordinator::Release(ShortAddress aAddress) {
  const uint8_t stream = mPlan.StreamOf(aAddress);
  BSN_RETURN_IF_ERROR(mPlan.Release(aAddress));
  for (Held& held : mHeld) {
    if (held.used && held.stream == stream) held.used = false;
  }
  mStreams[stream] = StreamState{};
  return Error::kNone;
}

void BsnStreamCoordinator::EnableSecurity(crypto::AesEngine& aAes, const uint8_t aKey[crypto::kAesKeySize]) {
  mAes = &aAes;
  std::memcpy(mKey, aKey, sizeof(mKey));
}

void BsnStreamCoordinator::ChangeKey(const uint8_t aKey[crypto::kAesKeySize], TimeUs aPreviousGraceUs) {
  if (HasKey(aKey)) return;
  std::memcpy(mPreviousKey, mKey, sizeof(mPreviousKey));
  std::memcpy(mKey, aKey, sizeof(mKey));
  mPreviousKeyUntil = mScheduler.Now() + aPreviousGraceUs;
  for (StreamState& state : mStreams) state.onCurrentKey = false;
  ++mCounters.keyChanges;
}

// Past the grace the previous key is of no use to anyone but the removed
// node that also holds it: it does not stay in RAM.
void BsnStreamCoordinator::ForgetExpiredPreviousKey() {
  if (mPreviousKeyUntil == kTimeNever || mScheduler.Now() < mPreviousKeyUntil) return;
  crypto::SecureZero(mPreviousKey, sizeof(mPreviousKey));
  mPreviousKeyUntil = kTimeNever;
}

bool BsnStreamCoordinator::HasKey(const uint8_t aKey[crypto::kAesKeySize]) const {
  return std::memcmp(mKey, aKey, sizeof(mKey)) == 0;
}

Error BsnStreamCoordinator::SetStreamExtendedAddress(ShortAddress aAddress, ExtendedAddress aExtended) {
  const uint8_t stream = mPlan.StreamOf(aAddress);
  if (stream == kBsnNoOwner) return Error::kNotFound;
  mStreams[stream].haveExtended = true;
  mStreams[stream].extended = aExtended;
  return Error::kNone;
}

bool BsnStreamCoordinator::Unsecure(uint8_t aStream, MutableByteView aPsdu, Frame& aFrame) {
  StreamState& state = mStreams[aStream];
  ForgetExpiredPreviousKey();
  // Only what the schedule announces: ENC-MIC-32 under the implicit key.
  if (!aFrame.securityEnabled || aFrame.security.level != SecurityLevel::kEncMic32 ||
      aFrame.security.keyIdMode != KeyIdMode::kImplicit || mAes == nullptr || !state.haveExtended) {
    ++mCounters.securityFailures;
    return false;
  }
  // 7.5.8.2.3: a frame counter of 0xffffffff, or one below the next the
  // device descriptor expects, is a COUNTER_ERROR (checked before the MIC;
  // the descriptor moves on only after the MIC passed).
  const uint32_t counter = aFrame.security.frameCounter;
  if (counter == OutgoingFrameCounter::kExhausted || (state.counterSeen && counter <= state.lastCounter)) {
    ++mCounters.replayed;
    return false;
  }
  if (UnsecureFrame(*mAes, mKey, state.extended, aPsdu, aFrame) == Error::kNone) {
    state.onCurrentKey = true;  // From now on only the current key, for this stream.
  } else {
    // A rotation's grace: a node that has not switched yet (UnsecureFrame
    // left aPsdu as received). Never once the node used the new key, so a
    // holder of the old key (the removed node) cannot speak for it.
    const bool grace = !state.onCurrentKey && mPreviousKeyUntil != kTimeNever && mScheduler.Now() < mPreviousKeyUntil;
    if (!grace || UnsecureFrame(*mAes, mPreviousKey, state.extended, aPsdu, aFrame) != Error::kNone) {
      ++mCounters.securityFailures;
      return false;
    }
    ++mCounters.previousKeyAccepted;
  }
  state.counterSeen = true;
  state.lastCounter = counter;
  return true;
}

uint8_t BsnStreamCoordinator::SlotAt(TimeUs aShrStart) const {
  if (mCurrentBeaconShr == kTimeNever || mCurrent.slotLengthUnits == 0) return kBsnNoOwner;
  const TimeUs offset = aShrStart - mCurrentBeaconShr - mCurrent.SlotOffsetUs(0) + kSlotToleranceUs;
  if (offset < 0) return kBsnNoOwner;
  const TimeUs slot = offset / mCurrent.SlotLengthUs();
  return slot < mCurrent.SlotCount() ? static_cast<uint8_t>(slot) : kBsnNoOwner;
}

bool BsnStreamCoordinator::HandleRxFrame(const phy::RxFrame& aFrame) {
  // A copy: a secured frame is decrypted in place.
  uint8_t psdu[phy::kMaxPsduLength];
  const uint8_t length = aFrame.length < sizeof(psdu) ? aFrame.length : static_cast<uint8_t>(sizeof(psdu));
  std::memcpy(psdu, aFrame.psdu, length);
  Frame frame;
  const Error error = ParseFrame(ByteView(psdu, length), frame);
  if (!frame.IsData() || !frame.dst.IsNone() || !frame.src.IsShort()) return false;
  if (error == Error::kBadFcs) {
    ++mCounters.badFcs;
    return true;
  }
  if (error != Error::kNone || frame.EffectiveSrcPanId() != mPanId) return false;
  const uint8_t stream = mPlan.StreamOf(frame.src.shortAddress);
  if (stream == kBsnNoOwner) {
    ++mCounters.unknownSource;
    return true;
  }
  // Verified before anything counts: a forged or replayed frame neither
  // marks its slot received (so no group ACK) nor enters the reorder pool.
  const bool secured = mPlan.Config().secured;
  if (secured ? !Unsecure(stream, MutableByteView(psdu, length), frame) : frame.securityEnabled) {
    if (!secured) ++mCounters.securityFailures;
    return true;
  }
  ++mCounters.frames;
  const uint8_t slot = SlotAt(aFrame.sfdTime - kSfdAfterShrStartUs);
  if (slot == kBsnNoOwner || mCurrent.OwnerOf(slot) != stream) {
    ++mCounters.outOfSlot;
  } else {
    mReceived[slot / 8] = static_cast<uint8_t>(mReceived[slot / 8] | 1u << (slot % 8));
    if (slot >= mCurrent.retxSlots) mStreams[stream].dataSeen = true;
  }
  mStreams[stream].pending = frame.framePending;
  Accept(stream, frame.sequence, frame.payload);
  return true;
}

BsnStreamCoordinator::Held* BsnStreamCoordinator::FindHeld(uint8_t aStream, uint8_t aSequence) {
  for (Held& held : mHeld) {
    if (held.used && held.stream == aStream && held.sequence == aSequence) return &held;
  }
  return nullptr;
}

void BsnStreamCoordinator::DeliverHeld(uint8_t aStream) {
  StreamState& state = mStreams[aStream];
  for (Held* held = FindHeld(aStream, state.nextSequence); held != nullptr;
       held = FindHeld(aStream, state.nextSequence)) {
    held->used = false;
    ++state.nextSequence;
    ++mCounters.delivered;
    mObserver.HandleBatch(aStream, mPlan.AddressOf(aStream), held->sequence, ByteView(held->msdu, held->length));
  }
}

void BsnStreamCoordinator::SkipTo(uint8_t aStream, uint8_t aSequence) {
  StreamState& state = mStreams[aStream];
  // Held batches delivered on the way may carry nextSequence past aSequence.
  while (state.nextSequence != aSequence && SequenceDistance(state.nextSequence, aSequence) < 128) {
    if (FindHeld(aStream, state.nextSequence) != nullptr) {
      DeliverHeld(aStream);
      continue;
    }
    // Report the run of missing batches in one call.
    const uint8_t first = state.nextSequence;
    uint8_t count = 0;
    while (state.nextSequence != aSequence && FindHeld(aStream, state.nextSequence) == nullptr) {
      ++state.nextSequence;
      ++count;
    }
    mCounters.lost += count;
    mObserver.HandleBatchesLost(aStream, first, count);
  }
}

void BsnStreamCoordinator::Accept(uint8_t aStream, uint8_t aSequence, ByteView aMsdu) {
  StreamState& state = mStreams[aStream];
  if (!state.started) {
    state.started = true;
    state.nextSequence = aSequence;
  }
  const uint8_t ahead = SequenceDistance(state.nextSequence, aSequence);
  if (ahead >= 128 || FindHeld(aStream, aSequence) != nullptr) {
    ++mCounters.duplicates;  // already delivered (behind) or already held
    return;
  }
  // The node keeps kBsnRingDepth batches: anything that far behind this one
  // is gone for good.
  if (ahead >= kBsnRingDepth) SkipTo(aStream, static_cast<uint8_t>(aSequence - (kBsnRingDepth - 1)));
  if (state.nextSequence == aSequence) {
    ++state.nextSequence;
    ++mCounters.delivered;
    mObserver.HandleBatch(aStream, mPlan.AddressOf(aStream), aSequence, aMsdu);
    DeliverHeld(aStream);
    return;
  }
  Held* slot = nullptr;
  for (Held& held : mHeld) {
    if (!held.used) {
      slot = &held;
      break;
    }
  }
  if (slot == nullptr || aMsdu.size > kBsnMaxMsdu) {
    // No room to wait for the gap: give up on it.
    SkipTo(aStream, aSequence);
    ++state.nextSequence;
    ++mCounters.delivered;
    mObserver.HandleBatch(aStream, mPlan.AddressOf(aStream), aSequence, aMsdu);
    DeliverHeld(aStream);
    return;
  }
  slot->used = true;
  slot->stream = aStream;
  slot->sequence = aSequence;
  slot->length = static_cast<uint8_t>(aMsdu.size);
  slot->received = mScheduler.Now();
  std::memcpy(slot->msdu, aMsdu.data, aMsdu.size);
  ++mCounters.reordered;
}

void BsnStreamCoordinator::FlushStale(TimeUs aNow) {
  // A gap the node would have filled by now (it retries from a ring of
  // kBsnRingDepth batches, one new batch per interval) is given up.
  const TimeUs limit = static_cast<TimeUs>(kBsnRingDepth + 1) * mPlan.Timing().BeaconIntervalUs();
  for (Held& held : mHeld) {
    if (!held.used || aNow - held.received <= limit) continue;
    const uint8_t stream = held.stream;
    SkipTo(stream, held.sequence);
    DeliverHeld(stream);
  }
}

void BsnStreamCoordinator::AssignRetransmissions(BsnSchedule& aNext) {
  for (uint8_t i = 0; i < aNext.retxSlots; ++i) aNext.retxOwner[i] = kBsnNoOwner;
  // Candidates in three passes round robin from the cursor: first nodes
  // whose data slot came up empty (a lost batch: its oldest samples are
  // already a BI old, so a later slot breaks the latency bound), then
  // nodes that flagged more pending and had their data slot (a backlog or
  // unacknowledged copies: their newest samples, or a next data slot, carry
  // them in time), then second slots for those that flagged pending.
  uint8_t candidates[2 * kBsnMaxStreams];
  uint8_t count = 0;
  for (int pass = 0; pass < 3; ++pass) {
    for (uint8_t k = 0; k < kBsnMaxStreams; ++k) {
      const uint8_t stream = static_cast<uint8_t>((mRetxCursor + k) % kBsnMaxStreams);
      if (!mPlan.IsAdmitted(stream) || !mStreams[stream].started) continue;
      const StreamState& state = mStreams[stream];
      const bool candidate = pass == 0   ? !state.dataSeen
                             : pass == 1 ? state.dataSeen && state.pending
                                         : state.pending;
      if (candidate) candidates[count++] = stream;
    }
  }
  // With only aTurnaroundTime between slots a node must not own two
  // adjacent slots (its own frames need an IFS, 7.5.1.3): a candidate that
  // would follow itself, or precede its own data slot, waits for a later slot.
  const bool tight = !mPlan.Config().standardIfs;
  bool taken[2 * kBsnMaxStreams] = {};
  for (uint8_t slot = 0; slot < aNext.retxSlots; ++slot) {
    for (uint8_t c = 0; c < count; ++c) {
      if (taken[c]) continue;
      const uint8_t stream = candidates[c];
      const uint8_t after = aNext.OwnerOf(static_cast<uint8_t>(slot + 1));
      if (tight && ((slot > 0 && aNext.retxOwner[slot - 1] == stream) ||
                    (slot + 1 == aNext.retxSlots && after == stream))) {
        continue;
      }
      aNext.retxOwner[slot] = stream;
      taken[c] = true;
      ++mCounters.retxGranted;
      break;
    }
  }
  mRetxCursor = static_cast<uint8_t>((mRetxCursor + 1) % kBsnMaxStreams);
}

void BsnStreamCoordinator::UpdateBeacon(BeaconFields& aFields) {
  aFields.superframe.finalCapSlot = mPlan.Config().finalCapSlot;
}

Error BsnStreamCoordinator::WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) {
  // Called while this beacon is built, one aTurnaroundTime before its SHR.
  const TimeUs now = mScheduler.Now();
  FlushStale(now);
  BsnSchedule next;
  mPlan.FillLayout(next);
  next.ackBits = mCurrent.SlotCount();
  std::memcpy(next.ack, mReceived, sizeof(next.ack));
  AssignRetransmissions(next);
  BSN_RETURN_IF_ERROR(WriteBsnSchedule(next, aOut, aLength));
  mCurrent = next;
  mCurrentBeaconShr = now + phy::kTurnaroundUs;
  std::memset(mReceived, 0, sizeof(mReceived));
  for (StreamState& state : mStreams) state.dataSeen = false;
  return Error::kNone;
}

}  // namespace bsn::mac
