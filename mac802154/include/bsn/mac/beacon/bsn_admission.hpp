// Admission control and slot layout of the BSN streaming schedule
// (docs/streaming.md, "Admission"): every admitted stream gets one data slot
// per beacon interval, long enough for the batch of samples it acquires in
// one interval; R retransmission slots of the same length come first. A
// request is refused, with the reason and the shortfall, when the slots would
// not end before the next beacon or the schedule would not fit in the beacon
// payload. Pure arithmetic; no radio, no timers.
#pragma once

#include <cstdint>

#include "bsn/mac/beacon/bsn_schedule_payload.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::mac {

// Octets of a schedule data frame besides its MSDU: PHY SHR + PHR (6), frame
// control 2 + sequence 1 + source PAN 2 + source short address 2 (no
// destination: frames to the PAN coordinator, 7.2.1.1.6), FCS 2.
constexpr uint8_t kBsnPhyOverhead = 6;
constexpr uint8_t kBsnMacOverhead = 9;
// MAC security of a secured schedule's frames: ENC-MIC-32 (level 5) with
// key identifier mode 0 (implicit key, 7.6.2.2.2: the network key the
// coordinator and its nodes share), so the auxiliary header is security
// control 1 + frame counter 4 (7.6.2, Figure 95), plus the 4-octet MIC.
constexpr uint8_t kBsnSecurityOverhead = 9;
constexpr uint8_t kBsnMaxMsdu = 127 - kBsnMacOverhead;  // unsecured
constexpr uint8_t kBsnRingDepth = 8;  // batches a node keeps until acknowledged

struct BsnScheduleConfig {
  uint8_t beaconOrder = 2;       // BI 61.44 ms
  uint8_t superframeOrder = 0;   // active portion 15.36 ms
  uint8_t finalCapSlot = 7;      // CAP 7.68 ms >= aMinCAPLength; the slot area starts after it
  uint8_t retxSlots = 2;         // reserved per superframe for retransmissions
  bool secured = false;          // every frame carries kBsnSecurityOverhead more octets
  TimeUs guardUs = 32;           // between slots, for timer and clock error (sync is within 2 us)
  // Gap after each slot frame: only aTurnaroundTime (the default: adjacent
  // slots belong to different nodes, and a receiver that empties its frame
  // buffer within 192 us needs no more), or the standard IFS (LIFS above 18
  // octets, 7.5.1.3: what a receiver is given between two frames of one
  // device). A node never uses two adjacent slots closer than its own IFS
  // (BsnStreamDevice skips the earlier retransmission slot).
  bool standardIfs = false;
};

// A stream's needs: rate and the size model of its batch MSDU,
// headerOctets + firstSampleOctets + (n - 1) * sampleOctets for n samples.
struct BsnStreamRequest {
  uint16_t rateHz = 0;
  uint8_t headerOctets = 0;
  uint8_t firstSampleOctets = 0;
  uint8_t sampleOctets = 0;
};

enum class BsnAdmissionStatus : uint8_t {
  kAdmitted,
  kInvalidRequest,     // rate 0 or a zero-sized sample
  kAlreadyAdmitted,
  kFrameTooLong,       // one interval's batch does not fit in a 127-octet frame
  kSuperframeFull,     // the slots would not end before the next beacon (see shortfallUs)
  kBeaconPayloadFull,  // the schedule would not fit in the beacon payload
  kTableFull,          // kBsnMaxStreams streams already
};

const char* BsnAdmissionStatusToString(BsnAdmissionStatus aStatus);

struct BsnAdmission {
  BsnAdmissionStatus status = BsnAdmissionStatus::kInvalidRequest;
  uint8_t stream = kBsnNoOwner;   // stream index (its data slot order) when admitted
  uint8_t samplesPerBatch = 0;    // most samples acquired in one beacon interval
  uint8_t msduOctets = 0;         // the largest batch MSDU
  TimeUs slotUs = 0;              // slot length the schedule would need
  TimeUs neededUs = 0;            // end of the last slot after the beacon SHR
  TimeUs availableUs = 0;         // latest allowed end (next beacon - aTurnaroundTime)
  TimeUs shortfallUs = 0;         // neededUs - availableUs when kSuperframeFull
  uint8_t payloadOctets = 0;      // beacon payload with this stream (timestamp included)
};

// Airtime of a schedule frame with aMsdu octets plus its IFS (LIFS above
// aMaxSIFSFrameSize, 7.5.1.3; aTurnaroundTime without aStandardIfs) and the guard.
TimeUs BsnFrameSlotUs(uint8_t aMsdu, bool aSecured, TimeUs aGuardUs, bool aStandardIfs = false);
// The longest MSDU whose BsnFrameSlotUs fits in aSlotUs (0: none), capped at
// what a 127-octet frame holds: the room a node's batch has in its slot.
uint8_t BsnSlotMsduCapacity(TimeUs aSlotUs, bool aSecured, TimeUs aGuardUs, bool aStandardIfs);
// IFS a device leaves after its own frame of aMpdu octets (7.5.1.3).
TimeUs BsnOwnIfsUs(uint32_t aMpdu);

class BsnSchedulePlan {
 public:
  // kInvalidArgs from Validate: bad orders, a CAP under aMinCAPLength, too
  // many retransmission slots.
  [[nodiscard]] static Error Validate(const BsnScheduleConfig& aConfig);
  // Call only with a config that passed Validate.
  explicit BsnSchedulePlan(const BsnScheduleConfig& aConfig);

  // Would aRequest fit? Fills everything but `stream`.
  BsnAdmission Evaluate(const BsnStreamRequest& aRequest) const;
  // Evaluate and, when it fits, add the stream.
  BsnAdmission Admit(ShortAddress aAddress, const BsnStreamRequest& aRequest);
  // The stream's data slot becomes free (kNotFound: not admitted).
  [[nodiscard]] Error Release(ShortAddress aAddress);

  uint8_t StreamOf(ShortAddress aAddress) const;  // kBsnNoOwner when not admitted
  ShortAddress AddressOf(uint8_t aStream) const { return mStreams[aStream].address; }
  bool IsAdmitted(uint8_t aStream) const { return aStream < kBsnMaxStreams && mStreams[aStream].used; }
  uint8_t StreamCount() const { return mCount; }
  const BsnScheduleConfig& Config() const { return mConfig; }
  const SuperframeTiming& Timing() const { return mTiming; }
  TimeUs SlotAreaStartUs() const { return mTiming.CapEndUs(mConfig.finalCapSlot); }
  TimeUs SlotUs() const { return mSlotUnits * kBsnTimeUnitUs; }
  // The layout part of the beacon's schedule (no retransmission owners, no ACKs).
  void FillLayout(BsnSchedule& aSchedule) const;

 private:
  struct Stream {
    bool used = false;
    ShortAddress address = 0;
    uint8_t slotUnits = 0;
  };
  uint8_t DataSlotsNeeded() const;

  BsnScheduleConfig mConfig;
  SuperframeTiming mTiming;
  Stream mStreams[kBsnMaxStreams];
  uint8_t mCount = 0;
  uint8_t mSlotUnits = 0;
};

}  // namespace bsn::mac
