// Device side of the BSN streaming schedule: at its data slot in every beacon
// interval the node closes a batch (the samples acquired since the last one,
// from its BsnBatchSource), keeps it in a ring of kBsnRingDepth until a
// beacon's group ACK covers it, and sends it with its SHR on the slot start
// (no CSMA, no per-frame ACK). Unacknowledged batches go out, oldest first,
// in the retransmission slots the coordinator grants. Without the
// superframe's beacon it still closes the batch at the predicted slot time
// (one interval after the last) and sends it there while fewer than
// aMaxLostBeacons beacons are missed (silent after that); what the lost
// beacon would have acknowledged stays in the ring and is sent again, and
// the coordinator drops any copy it already has.
#pragma once

#include <cstdint>

#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/beacon/beacon_tracker.hpp"
#include "bsn/mac/beacon/bsn_admission.hpp"
#include "bsn/mac/beacon/bsn_schedule_payload.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/security/frame_counter.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

class BsnBatchSource {
 protected:
  ~BsnBatchSource() = default;  // never deleted through the interface: no heap in the core

 public:
  // Writes the batch of what was acquired up to aCloseTime (scheduler time)
  // into aOut; aLength = 0 when there is nothing to send. aOut.size is the
  // room of the slot (admission sized it for the typical batch): samples
  // that do not fit stay in the source for the next batch (overflow rule,
  // docs/streaming.md), never dropped.
  virtual void WriteBatch(TimeUs aCloseTime, MutableByteView aOut, uint8_t& aLength) = 0;
  // True while samples left over by an overflowing batch wait: the device
  // then asks for a retransmission slot and closes a batch in it.
  virtual bool HasBacklog() const { return false; }
};

struct BsnDeviceConfig {
  PanId panId = 0xffff;
  ShortAddress shortAddress = 0xffff;
  uint8_t stream = kBsnNoOwner;  // from the admission
  // As in the coordinator's BsnScheduleConfig: what the slot length holds
  // besides the frame (gives the batch's room in the slot).
  TimeUs guardUs = 32;
  bool standardIfs = false;
};

// What a node needs to secure its slot frames when the schedule says
// frames are secured: CCM* at ENC-MIC-32, key id mode 0 (implicit: the
// network key), the nonce from its extended address and a frame counter.
// The counter must be the node's macFrameCounter that its MAC uses under
// the same key: one counter per (key, source), or nonces repeat.
struct BsnDeviceSecurity {
  crypto::AesEngine* aes = nullptr;  // nullptr: no security material (a secured schedule's slots stay silent)
  uint8_t key[crypto::kAesKeySize] = {};
  ExtendedAddress extendedAddress = 0;
  OutgoingFrameCounter* frameCounter = nullptr;
};

struct BsnDeviceCounters {
  uint32_t batches = 0;        // closed
  uint32_t sent = 0;           // frames put on air in data slots
  uint32_t retransmitted = 0;  // frames put on air in retransmission slots
  uint32_t acked = 0;          // batches released by a group ACK
  uint32_t overflow = 0;       // oldest batch dropped from a full ring
  uint32_t predictedSlots = 0; // sent in the data slot predicted from the last beacon (this one missed)
  uint32_t silentSlots = 0;    // batches closed without sending (too many beacons missed)
  uint32_t malformedSchedules = 0;
  uint32_t ifsSkipped = 0;     // retransmission slots left unused: the node's next slot follows closer than its IFS
  uint32_t spareBatches = 0;   // batches of overflow remainder closed in a retransmission slot
  uint32_t securityErrors = 0; // slot frames not sent: secured schedule without keys, counter exhausted, CCM* failed
};

class BsnStreamDevice {
 public:
  BsnStreamDevice(Scheduler& aScheduler, phy::Radio& aRadio, BsnBatchSource& aSource);

  void Configure(const BsnDeviceConfig& aConfig);
  // Keys for a secured schedule (copied; aes and frameCounter must outlive the device).
  void SetSecurity(const BsnDeviceSecurity& aSecurity) { mSecurity = aSecurity; }
  // Forwarded from the tracker's HandleBeaconNotify.
  void HandleBeacon(const TrackedBeacon& aBeacon);
  // Forwarded by the radio's owner; true when it was this stream's frame.
  bool HandleTxDone(Error aStatus, TimeUs aSfdTime);
  // Stops sending and predicting; the ring is kept.
  void Stop();

  uint8_t Unacknowledged() const { return mRingCount; }
  uint8_t NextSequence() const { return mNextSequence; }
  const BsnDeviceCounters& Counters() const { return mCounters; }

 private:
  enum class Action : uint8_t { kRetransmit, kData, kPredicted };
  struct Planned {
    TimeUs shr;
    Action action;
    uint8_t slot;
  };
  struct Batch {
    uint8_t sequence = 0;
    uint8_t length = 0;
    bool sentThisSuperframe = false;
    uint8_t msdu[kBsnMaxMsdu] = {};
  };
  struct SentRecord {
    uint8_t slot;
    uint8_t sequence;
  };
  static constexpr uint8_t kMaxPlanned = 1 + kBsnMaxRetxSlots;

  void HandleTimer();
  void ArmNext();
  bool CloseBatch(TimeUs aSlotTime);
  bool TooCloseToNext(const Batch& aBatch, const Planned& aPlanned) const;
  void ReleaseAcked(const BsnSchedule& aSchedule);
  void RemoveFromRing(uint8_t aIndex);
  bool Transmit(const Batch& aBatch, uint8_t aSlot, bool aRetransmission);

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  BsnBatchSource& mSource;
  BsnDeviceConfig mConfig;
  BsnDeviceSecurity mSecurity;
  Timer mTimer;
  Planned mPlanned[kMaxPlanned] = {};
  uint8_t mPlannedCount = 0;
  uint8_t mPlannedNext = 0;
  bool mSecured = false;
  uint8_t mSlotRoom = 0;  // MSDU room of a slot (0 before the first schedule)
  TimeUs mBeaconIntervalUs = 0;
  bool mHaveBsn = false;
  uint8_t mLastBsn = 0;       // of the current superframe (predicted after a missed beacon)
  uint8_t mPredicted = 0;     // superframes in a row without their beacon
  SentRecord mSent[kMaxPlanned] = {};
  uint8_t mSentCount = 0;
  Batch mRing[kBsnRingDepth];  // oldest first
  uint8_t mRingCount = 0;
  uint8_t mNextSequence = 0;
  bool mInFlight = false;
  BsnDeviceCounters mCounters;
};

}  // namespace bsn::mac
