// The coordinator's beacon schedule (802.15.4-2006 7.5.1.1, 7.5.2.4
// MLME-START with BO/SO): a beacon every beacon interval, its SHR starting
// exactly on the schedule, superframe specification from the orders, the
// final CAP slot and the battery-life-extension flag, a settable beacon
// payload, and optionally the network time of the beacon's own SFD in the
// first octets of the payload (the time base nodes discipline to).
#pragma once

#include <cstdint>

#include "bsn/mac/beacon.hpp"
#include "bsn/mac/beacon/slotted_csma_ca.hpp"
#include "bsn/mac/beacon/superframe_timing.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/mac_constants.hpp"
#include "bsn/phy/radio.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::mac {

// Network time in a beacon payload: 6 octets little-endian, microseconds of
// the coordinator's clock at the end of this beacon's SFD.
constexpr uint8_t kBeaconTimestampLength = 6;

// The coordinator's local clock (network time), read at a scheduler time.
class NetworkTimeSource {
 protected:
  ~NetworkTimeSource() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual TimeUs LocalTimeAt(TimeUs aSchedulerTime) const = 0;
};

// Called while each beacon is built: may set the final CAP slot, the GTS
// permit and descriptors (GtsManager does).
class BeaconContent {
 protected:
  ~BeaconContent() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void UpdateBeacon(BeaconFields& aFields) = 0;
  // Octets that follow the timestamp in this beacon's payload (the BSN
  // schedule does); the static payload of SetBeaconPayload comes after them.
  virtual Error WriteBeaconPayload(MutableByteView aOut, uint8_t& aLength) {
    (void)aOut;
    aLength = 0;
    return Error::kNone;
  }
};

struct BeaconStartParams {
  PanId panId = 0xffff;
  ShortAddress shortAddress = 0x0000;
  uint8_t beaconOrder = 6;
  uint8_t superframeOrder = 6;
  uint8_t finalCapSlot = 15;       // CFP empty; GTSs move it down
  bool battLifeExt = false;
  bool associationPermit = false;
  TimeUs firstBeaconTime = 0;      // SHR start of the first beacon (scheduler time)
};

struct BeaconTransmitterCounters {
  uint32_t sent = 0;
  uint32_t skipped = 0;  // Radio busy at the beacon time
};

class BeaconTransmitter {
 public:
  BeaconTransmitter(Scheduler& aScheduler, phy::Radio& aRadio, uint8_t aInitialBsn);

  // MLME-START with BO < 15. kInvalidArgs: orders outside 0 <= SO <= BO <= 14,
  // finalCapSlot over 15, or a CAP shorter than aMinCAPLength.
  [[nodiscard]] Error Start(const BeaconStartParams& aParams);
  void Stop();
  bool IsRunning() const { return mTimer.IsRunning() || mInFlight; }
  // A beacon is on the air now (the radio is not free for anyone else).
  bool IsTransmitting() const { return mInFlight; }
  // macBSN of the next beacon (the owner's MLME-START passes macBSN on).
  void SetNextBsn(uint8_t aBsn) { mBsn = aBsn; }

  // macBeaconPayload. kInvalidArgs: longer than aMaxBeaconPayloadLength
  // (minus the timestamp when one is carried). Takes effect at the next beacon.
  [[nodiscard]] Error SetBeaconPayload(ByteView aPayload);
  // Carry the network time of each beacon's SFD ahead of the payload.
  void SetTimeSource(const NetworkTimeSource* aSource) { mTimeSource = aSource; }
  void SetBeaconContent(BeaconContent* aContent) { mContent = aContent; }
  // Final CAP slot (the CFP starts after it), e.g. after a GTS change.
  [[nodiscard]] Error SetFinalCapSlot(uint8_t aSlot);

  const SuperframeTiming& Timing() const { return mTiming; }
  TimeUs NextBeaconTime() const { return mNextBeacon; }
  uint8_t LastBsn() const { return static_cast<uint8_t>(mBsn - 1); }
  // The coordinator's own place in its schedule, for its CAP transmissions
  // (slotted CSMA-CA on the coordinator side): valid once a beacon went out;
  // skipped beacons keep the schedule, so later superframes extrapolate.
  SuperframeSync CurrentSync() const;
  const BeaconTransmitterCounters& Counters() const { return mCounters; }

  // Forwarded by the radio's owner; true when it was the beacon's.
  bool HandleTxDone(Error aStatus, TimeUs aSfdTime);

 private:
  void HandleTimer();
  Error BuildBeacon(TimeUs aSfdTime, uint8_t* aPsdu, uint8_t& aLength);

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  Timer mTimer;
  BeaconStartParams mParams;
  SuperframeTiming mTiming;
  const NetworkTimeSource* mTimeSource = nullptr;
  BeaconContent* mContent = nullptr;
  uint8_t mPayload[kMaxBeaconPayloadLength] = {};
  uint8_t mPayloadLength = 0;
  uint8_t mBsn;
  TimeUs mNextBeacon = 0;
  TimeUs mLastBeaconShr = 0;
  uint8_t mLastBeaconLength = 0;  // 0: no beacon sent since Start
  uint8_t mLastFinalCapSlot = 15;
  uint8_t mBuiltFinalCapSlot = 15;
  bool mInFlight = false;
  BeaconTransmitterCounters mCounters;
};

}  // namespace bsn::mac
