// A node's BSN schedule link (docs/streaming.md, "Wiring into the body
// network"): the stream device that sends the application's slot batches
// in the node's slots, and the node's network clock disciplined to the
// coordinator's beacon timestamps. It is the Mac's schedule client: every
// tracked beacon gives the clock a sync point (local time at the SFD,
// network time in the payload) and the stream device its schedule; the
// stream device's transmissions end through it. Before admission the
// device has no stream and stays silent, the clock runs all the same.
// Portable core: fixed buffers, no heap.
#pragma once

#include <cstdint>
#include <optional>

#include "bsn/mac/beacon/beacon_transmitter.hpp"
#include "bsn/mac/beacon/bsn_stream_device.hpp"
#include "bsn/mac/beacon/network_clock.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/node/app/node_interfaces.hpp"
#include "bsn/node/app/slot_batch_source.hpp"

namespace bsn::node {

class SlotStreamLink final : public mac::MacScheduleClient, public NetworkClock {
 public:
  // aLocalClock reads the node's own clock (the one the application's
  // timers run on) at a scheduler time.
  SlotStreamLink(Scheduler& aScheduler, phy::Radio& aRadio, const mac::NetworkTimeSource& aLocalClock);
  SlotStreamLink(const SlotStreamLink&) = delete;
  SlotStreamLink& operator=(const SlotStreamLink&) = delete;

  // Admitted: send in the slots of aConfig.stream (aConfig.panId and
  // shortAddress: the node's), from a fresh stream device (batch sequence
  // 0, empty ring) and with the index in the first batch: the coordinator
  // starts the stream anew. Until then, or after Stop, nothing goes out.
  void StartStream(const mac::BsnDeviceConfig& aConfig, uint32_t aSamplePeriodUs);
  // Secured slot frames (a schedule that announces them): CCM* ENC-MIC-32
  // under the network key the node's MAC holds in aSecurity (taken when a
  // stream starts and again at every tracked beacon, so a key rotation
  // reaches the slots from the next superframe on), nonces from
  // aOwnAddress and the MAC's own outgoing frame counter, so CAP frames
  // and slot frames never share a nonce.
  // Without it a secured schedule's slots stay silent.
  void SetMacSecurity(crypto::AesEngine& aAes, mac::MacSecurity& aSecurity, mac::ExtendedAddress aOwnAddress) {
    mAes = &aAes;
    mMacSecurity = &aSecurity;
    mOwnAddress = aOwnAddress;
  }
  void StopStream();
  bool IsStreaming() const { return mStreaming; }
  bool IsClockSynchronised() const { return mDiscipline.IsSynchronised(); }

  SlotBatchSource& Source() { return mSource; }
  const SlotBatchSource& Source() const { return mSource; }
  // The stream device's counters (all zero before the first admission).
  const mac::BsnDeviceCounters& DeviceCounters() const { return mDevice ? mDevice->Counters() : mNoCounters; }

  // mac::MacScheduleClient.
  void HandleTrackedBeacon(const mac::TrackedBeacon& aBeacon) override;
  bool HandleScheduleTxDone(Error aStatus, TimeUs aSfdTime) override;
  // NetworkClock: the disciplined network time (the local time itself
  // before the first beacon).
  uint64_t ToNetworkTime(TimeUs aLocalTime) const override;
  // The inverse, once a beacon has been heard: the application's samples
  // then follow network time.
  bool LocalTimeAt(uint64_t aNetworkTime, TimeUs& aLocalTime) const override;

 private:
  // The stream device secures under the MAC's current network key (a
  // rotation switched it since the last look: the new key from now on).
  void FollowNetworkKey();

  Scheduler& mScheduler;
  phy::Radio& mRadio;
  const mac::NetworkTimeSource& mLocalClock;
  SlotBatchSource mSource;
  std::optional<mac::BsnStreamDevice> mDevice;  // one per admitted stream
  mac::BsnDeviceCounters mNoCounters;
  crypto::AesEngine* mAes = nullptr;
  mac::MacSecurity* mMacSecurity = nullptr;
  mac::ExtendedAddress mOwnAddress = 0;
  bool mKeyTaken = false;  // mKey is the key the stream device holds
  uint8_t mKey[crypto::kAesKeySize] = {};
  mac::ClockDiscipline mDiscipline;
  bool mStreaming = false;
};

}  // namespace bsn::node
