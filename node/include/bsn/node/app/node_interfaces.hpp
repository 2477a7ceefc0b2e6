// The seams between the node application and the device it runs on: the
// uplink to the coordinator, the network clock, the radio's polling, the
// board (LED, reboot, battery) and the MAC/NWK link state. The device
// wiring implements each over the real layers (ApsUplink over the APS data
// service, LocalNetworkClock over the Scheduler) and tests implement fakes.
#pragma once

#include <cstdint>

#include "bsn/app/profile_ids.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/error.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::node {

// Sends one encoded bsn_profile.proto message to the coordinator.
class Uplink {
 protected:
  ~Uplink() = default;

 public:
  // aPayload is the encoded message of cluster aCluster; the uplink copies it
  // before returning. Errors are the lower layers' (kNoBufs when a queue is
  // full: the application counts the message as dropped and goes on).
  virtual Error Send(app::ClusterId aCluster, ByteView aPayload) = 0;
};

// Converts local scheduler time into network time (the coordinator's
// clock, microseconds). Issue 9 disciplines it to beacons / TimeSync.
class NetworkClock {
 protected:
  ~NetworkClock() = default;

 public:
  virtual uint64_t ToNetworkTime(TimeUs aLocalTime) const = 0;
  // The first local time at which network time reaches aNetworkTime, for a
  // clock the application samples on (a BSN schedule's beacons: the
  // coordinator rebuilds each sample's time from its index, so samples must
  // fall on a fixed period in network time). false: this clock has no
  // network time to follow yet; the application samples on its own clock.
  virtual bool LocalTimeAt(uint64_t aNetworkTime, TimeUs& aLocalTime) const {
    (void)aNetworkTime;
    (void)aLocalTime;
    return false;
  }
};

// Where orientation samples go when the node streams in BSN schedule slots
// (docs/streaming.md, "Wiring into the body network") instead of in the
// application's own APS batches: one call per fused sample.
class OrientationSampleSink {
 protected:
  ~OrientationSampleSink() = default;

 public:
  // aIndex as first_sample_index counts it (every sample period since the
  // start, read or not), aNetworkTimeUs the sample's network time, aFlags
  // bsn.OrientationFlag bits of this sample.
  virtual void HandleOrientationSample(uint32_t aIndex, uint64_t aNetworkTimeUs, float aW, float aX, float aY,
                                       float aZ, uint32_t aFlags) = 0;
};

// The coordinator's StreamResponse (the ASDU of a stream_response frame).
class StreamResponseObserver {
 protected:
  ~StreamResponseObserver() = default;

 public:
  virtual void HandleStreamResponse(ByteView aPayload) = 0;
};

// The radio side of an rx-off-when-idle end device: the wiring forwards
// RequestPoll to MLME-POLL.request towards the parent (802.15.4-2006
// 7.1.16.1), whose answer brings any pending command frame.
class PollHook {
 protected:
  ~PollHook() = default;

 public:
  // kBusy when a poll is already running (the application does not retry:
  // the next batch or poll timer polls again).
  virtual Error RequestPoll() = 0;
  // Receiver on or off between transmissions (macRxOnWhenIdle, Table 86).
  virtual void SetRxOnWhenIdle(bool aRxOn) = 0;
};

// MAC counters as NodeStatus reports them (bsn.MacCounters).
struct LinkCounters {
  uint32_t framesSent = 0;
  uint32_t retries = 0;
  uint32_t ccaFailures = 0;
  uint32_t noAckDrops = 0;
  uint32_t queueDrops = 0;
};

// What the MAC and NWK know about the link to the parent.
class LinkStatus {
 protected:
  ~LinkStatus() = default;

 public:
  virtual LinkCounters GetCounters() const = 0;
  virtual uint16_t GetParentAddress() const = 0;  // NWK short address, 0x0000 = coordinator
  virtual uint8_t GetParentLqi() const = 0;       // LQI of the last frame from the parent
};

// The board around the sensors and the radio.
class NodeBoard {
 protected:
  ~NodeBoard() = default;

 public:
  // The identify / calibration LED (the seed's LED tells the user that
  // calibration is complete).
  virtual void SetLed(bool aOn) = 0;
  // Restarts the device; does not return on hardware. The application
  // calls it after its CommandResponse went out.
  virtual void Reboot() = 0;
  // Battery voltage now, millivolts.
  virtual uint16_t GetBatteryMv() const = 0;
};

}  // namespace bsn::node
