// Coordinator side of the BSN streaming schedule: admits streams
// (BsnSchedulePlan), writes the schedule and the group ACK of the last
// superframe into each beacon (as the transmitter's BeaconContent), grants
// retransmission slots to nodes that missed their slot or said they hold
// more (frame pending bit), and hands batches up once each and in order
// per node, whatever order retransmissions bring them in.
#pragma once

#include <cstdint>

#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/bsn_admission.hpp"
#include "bsn/mac/beacon/bsn_schedule_payload.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

class BsnStreamObserver {
 protected:
  ~BsnStreamObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  // One batch, exactly once per (stream, sequence) and in sequence order.
  virtual void HandleBatch(uint8_t aStream, ShortAddress aAddress, uint8_t aSequence, ByteView aMsdu) = 0;
  // aCount batches from aFirstSequence will never arrive (the node no longer
  // holds them); later batches follow.
  virtual void HandleBatchesLost(uint8_t aStream, uint8_t aFirstSequence, uint8_t aCount) = 0;
};

struct BsnCoordinatorCounters {
  uint32_t frames = 0;         // schedule frames from admitted streams (FCS good)
  uint32_t outOfSlot = 0;      // ...that started outside a slot of their sender
  uint32_t duplicates = 0;     // batches received again (dropped)
  uint32_t delivered = 0;
  uint32_t reordered = 0;      // held until an earlier batch arrived
  uint32_t lost = 0;           // batches given up on
  uint32_t badFcs = 0;         // data frames with a bad FCS (dropped)
  uint32_t unknownSource = 0;  // data frames from a node not admitted (dropped)
  uint32_t retxGranted = 0;    // retransmission slots given to a node
  // Secured schedule: frames dropped before the reorder pool (never acked).
  uint32_t securityFailures = 0;  // unsecured / wrong level or key id mode / MIC mismatch / no key or address
  uint32_t replayed = 0;          // frame counter not above the last one accepted from that node (7.5.8.2.3)
  uint32_t previousKeyAccepted = 0;  // frames verified under the previous key during a rotation's grace period
  uint32_t keyChanges = 0;           // ChangeKey calls that installed a new key
};

constexpr uint8_t kBsnReorderPool = 64;  // out-of-order batches held, all streams together

class BsnStreamCoordinator : public BeaconContent {
 public:
  // aConfig must pass BsnSchedulePlan::Validate.
  BsnStreamCoordinator(Scheduler& aScheduler, PanId aPanId, const BsnScheduleConfig& aConfig,
                       BsnStreamObserver& aObserver);

  BsnAdmission Admit(ShortAddress aAddress, const BsnStreamRequest& aRequest);
  [[nodiscard]] Error Release(ShortAddress aAddress);
  const BsnSchedulePlan& Plan() const { return mPlan; }

  // A secured schedule (BsnScheduleConfig::secured) verifies every slot
  // frame with CCM* (ENC-MIC-32, key id mode 0: aKey, the network key)
  // and the node's frame counter before the batch is accepted; aAes must
  // outlive the coordinator. The nonce needs the node's extended address:
  // SetStreamExtendedAddress after Admit (kNotFound: not admitted).
  void EnableSecurity(crypto::AesEngine& aAes, const uint8_t aKey[crypto::kAesKeySize]);
  // The network key was rotated (docs/security.md "Key rotation"): slot
  // frames verify under aKey from now on. The previous key is still
  // accepted from a stream until that stream's first frame under aKey, and
  // from none aPreviousGraceUs after this call (the nodes switch when they
  // hear the Switch-Key, a sleepy one up to its self-switch delay later);
  // a stream admitted after the change is held to aKey. A key equal to the
  // current one changes nothing.
  void ChangeKey(const uint8_t aKey[crypto::kAesKeySize], TimeUs aPreviousGraceUs);
  // The current key equals aKey (no rotation to follow).
  bool HasKey(const uint8_t aKey[crypto::kAesKeySize]) const;
  // A rotation's previous key is still held (its grace has not passed, or no
  // slot frame has been verified since: it is wiped at the first one after).
  bool HoldsPreviousKey() const { return mPreviousKeyUntil != kTimeNever; }
  [[nodiscard]] Error SetStreamExtendedAddress(ShortAddress aAddress, ExtendedAddress aExtended);

  // Forwarded by the radio's owner; true when aFrame was a data frame for
  // the schedule (consumed, even when dropped as a duplicate).
  bool HandleRxFrame(const phy::RxFrame& aFrame);

  // BeaconContent: the final CAP slot and the schedule after the timestamp.
  void UpdateBeacon(BeaconFields& aFields) override;
  Error WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) override;

  // The schedule announced in the last beacon.
  const BsnSchedule& CurrentSchedule() const { return mCurrent; }
  const BsnCoordinatorCounters& Counters() const { return mCounters; }

 private:
  struct StreamState {
    bool started = false;   // first batch seen: nextSequence is valid
    bool pending = false;   // last frame had the frame pending bit
    bool dataSeen = false;  // its data slot was received this superframe
    uint8_t nextSequence = 0;
    bool haveExtended = false;
    bool counterSeen = false;  // lastCounter is valid
    bool onCurrentKey = true;  // a frame verified under mKey since the last ChangeKey (or admitted after it)
    ExtendedAddress extended = 0;
    uint32_t lastCounter = 0;  // highest frame counter accepted
  };
  struct Held {
    bool used = false;
    uint8_t stream = 0;
    uint8_t sequence = 0;
    uint8_t length = 0;
    TimeUs received = 0;
    uint8_t msdu[kBsnMaxMsdu] = {};
  };

  void Accept(uint8_t aStream, uint8_t aSequence, ByteView aMsdu);
  // Verifies and decrypts aFrame (parsed from aPsdu) for aStream; false:
  // counted and to be dropped.
  bool Unsecure(uint8_t aStream, MutableByteView aPsdu, Frame& aFrame);
  void DeliverHeld(uint8_t aStream);
  // Gives up on everything before aSequence (reports it lost) and delivers
  // what is held up to there.
  void SkipTo(uint8_t aStream, uint8_t aSequence);
  Held* FindHeld(uint8_t aStream, uint8_t aSequence);
  void FlushStale(TimeUs aNow);
  void AssignRetransmissions(BsnSchedule& aNext);
  uint8_t SlotAt(TimeUs aShrStart) const;
  void ForgetExpiredPreviousKey();

  Scheduler& mScheduler;
  PanId mPanId;
  BsnStreamObserver& mObserver;
  crypto::AesEngine* mAes = nullptr;
  uint8_t mKey[crypto::kAesKeySize] = {};
  // The key before the last ChangeKey, accepted until mPreviousKeyUntil
  // from streams that are not onCurrentKey yet.
  uint8_t mPreviousKey[crypto::kAesKeySize] = {};
  TimeUs mPreviousKeyUntil = kTimeNever;  // kTimeNever: no previous key
  BsnSchedulePlan mPlan;
  BsnSchedule mCurrent;
  TimeUs mCurrentBeaconShr = kTimeNever;
  uint8_t mReceived[(kBsnMaxSlots + 7) / 8] = {};
  StreamState mStreams[kBsnMaxStreams];
  Held mHeld[kBsnReorderPool];
  uint8_t mRetxCursor = 0;
  BsnCoordinatorCounters mCounters;
};

}  // namespace bsn::mac
