// The BSN streaming schedule through bsn::mac::Mac: the coordinator's Mac
// sends the beacons with BsnStreamCoordinator's schedule and hands it the
// slot frames (MacScheduleClient); each device's Mac tracks the beacon
// (MLME-SYNC) and lets its BsnStreamDevice use the radio in its slots,
// while acknowledged MCPS-DATA keeps flowing in the CAP with slotted
// CSMA-CA. Admission is the coordinator's API call here (the over-the-air
// request is not part of the Mac).
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "../mac/mac_sim_util.hpp"
#include "bsn/mac/beacon/bsn_stream_coordinator.hpp"
#include "bsn/mac/beacon/bsn_stream_device.hpp"

namespace bsn::mac::test {
namespace {

constexpr TimeUs kFirstBeacon = 10000;

struct SameClock : NetworkTimeSource {
  TimeUs LocalTimeAt(TimeUs aSchedulerTime) const override { return aSchedulerTime; }
};

// Coordinator glue: slot frames go to the schedule, batches are recorded.
struct ScheduleSink : MacScheduleClient, BsnStreamObserver {
  ScheduleSink(Scheduler& aScheduler, const BsnScheduleConfig& aConfig) : schedule(aScheduler, kPan, aConfig, *this) {}
  bool HandleScheduleRxFrame(const phy::RxFrame& aFrame) override { return schedule.HandleRxFrame(aFrame); }
  void HandleBatch(uint8_t aStream, ShortAddress, uint8_t aSequence, ByteView aMsdu) override {
    uint32_t first = 0;
    std::memcpy(&first, aMsdu.data, 4);
    batches[aStream].push_back({aSequence, first, aMsdu.data[4]});
  }
  void HandleBatchesLost(uint8_t, uint8_t, uint8_t aCount) override { lost += aCount; }

  struct Batch {
    uint8_t sequence;
    uint32_t first;
    uint8_t count;
  };
  BsnStreamCoordinator schedule;
  std::vector<Batch> batches[kBsnMaxStreams];
  uint32_t lost = 0;
};

// Device glue: the stream device sees each tracked beacon and its own
// transmissions; the source writes (first sample index, count, filler).
struct StreamClient : MacScheduleClient, BsnBatchSource {
  StreamClient(Scheduler& aScheduler, phy::Radio& aRadio, uint32_t aRateHz)
      : device(aScheduler, aRadio, *this), period(kUsPerSecond / aRateHz) {}
  void HandleTrackedBeacon(const TrackedBeacon& aBeacon) override { device.HandleBeacon(aBeacon); }
  bool HandleScheduleTxDone(Error aStatus, TimeUs aSfdTime) override { return device.HandleTxDone(aStatus, aSfdTime); }
  void WriteBatch(TimeUs aCloseTime, MutableByteView aOut, uint8_t& aLength) override {
    aLength = 0;
    const uint32_t upTo = static_cast<uint32_t>(aCloseTime / period + 1);
    if (upTo <= next || aOut.size < 14) return;
    uint32_t count = upTo - next;
    const uint32_t fits = static_cast<uint32_t>((aOut.size - 14) / 4 + 1);
    if (count > fits) count = fits;
    const size_t length = 14 + 4 * (count - 1);
    std::memset(aOut.data, 0, length);
    std::memcpy(aOut.data, &next, 4);
    aOut.data[4] = static_cast<uint8_t>(count);
    aLength = static_cast<uint8_t>(length);
    next += count;
  }
  BsnStreamDevice device;
  TimeUs period;
  uint32_t next = 0;
};

TEST(MacBsnSchedule, StreamsInSlotsAndAckedDataInTheCapThroughTheMac) {
  constexpr size_t kNodes = 6;
  constexpr uint32_t kRate = 100;
  Star star(kNodes, 21);
  BsnScheduleConfig config;  // BO 2, SO 0, CAP of 8 slots, slot area after it
  ScheduleSink sink(star.scheduler, config);
  SameClock clock;
  Mac& coordinator = star.coordinator->mac;
  coordinator.SetBeaconTimeSource(&clock);
  coordinator.SetBeaconContent(&sink.schedule);
  coordinator.SetScheduleClient(&sink);
  MlmeStartParams start;
  start.panId = kPan;
  start.channel = kChannel;
  start.beaconOrder = config.beaconOrder;
  start.superframeOrder = config.superframeOrder;
  start.startTime = kFirstBeacon;
  ASSERT_EQ(coordinator.MlmeStartRequest(start), Status::kSuccess);

  BsnStreamRequest request;
  request.rateHz = kRate;
  request.headerOctets = 6;
  request.firstSampleOctets = 8;
  request.sampleOctets = 4;
  std::vector<std::unique_ptr<StreamClient>> clients;
  for (size_t i = 0; i < kNodes; ++i) {
    star.Join(i);
    Node& node = *star.devices[i];
    const BsnAdmission admission = sink.schedule.Admit(static_cast<ShortAddress>(0x0001 + i), request);
    ASSERT_EQ(admission.status, BsnAdmissionStatus::kAdmitted);
    clients.push_back(std::make_unique<StreamClient>(star.scheduler, node.radio, kRate));
    BsnDeviceConfig device;
    device.panId = kPan;
    device.shortAddress = static_cast<ShortAddress>(0x0001 + i);
    device.stream = admission.stream;
    clients.back()->device.Configure(device);
    node.mac.SetScheduleClient(clients.back().get());
    ASSERT_EQ(node.mac.MlmeSyncRequest(kChannel), Status::kSuccess);
  }

  // Two seconds of streaming; every 500 ms each node also sends an
  // acknowledged MCPS-DATA frame, which must go in the CAP (a CAP of
  // 7.68 ms per 61.44 ms interval has room for about two such
  // transactions).
  const TimeUs end = kFirstBeacon + 2 * kUsPerSecond;
  uint8_t msdu[24] = {};
  uint8_t handle = 0;
  for (TimeUs t = kFirstBeacon + 50000; t < end - 300000; t += 500000) {
    star.scheduler.RunUntil(t);
    ++handle;
    for (size_t i = 0; i < kNodes; ++i) {
      msdu[0] = handle;
      ASSERT_EQ(star.devices[i]->mac.McpsDataRequest(DataTo(0x0000, ByteView(msdu, sizeof(msdu)), handle)),
                Status::kSuccess);
    }
  }
  star.scheduler.RunUntil(end);

  const TimeUs interval = SuperframeTiming(config.beaconOrder, config.superframeOrder).BeaconIntervalUs();
  const TimeUs capEnd = SuperframeTiming(config.beaconOrder, config.superframeOrder).CapEndUs(config.finalCapSlot);
  for (size_t i = 0; i < kNodes; ++i) {
    const StreamClient& client = *clients[i];
    const std::vector<ScheduleSink::Batch>& got = sink.batches[i];
    ASSERT_FALSE(got.empty()) << "node " << i;
    // Every sample up to the last batch, once and in order.
    uint32_t expected = 0;
    for (const ScheduleSink::Batch& batch : got) {
      EXPECT_EQ(batch.first, expected) << "node " << i;
      expected = batch.first + batch.count;
    }
    EXPECT_GE(expected + 2 * kRate * interval / kUsPerSecond + 2, client.next) << "node " << i;
    EXPECT_GE(expected, 190u) << "node " << i;  // ~2 s at 100 Hz
    EXPECT_EQ(client.device.Counters().silentSlots, 0u);
    // The CAP traffic: all confirmed SUCCESS, none of it stream frames.
    for (const McpsDataConfirm& confirm : star.devices[i]->upper.dataConfirms) {
      EXPECT_EQ(confirm.status, Status::kSuccess) << "node " << i;
    }
    EXPECT_EQ(star.devices[i]->upper.dataConfirms.size(), handle) << "node " << i;
  }
  EXPECT_EQ(sink.lost, 0u);
  EXPECT_EQ(sink.schedule.Counters().outOfSlot, 0u);
  EXPECT_EQ(star.coordinator->upper.received.size(), kNodes * handle);  // only the MCPS-DATA frames

  // On the air: stream frames (no ACK request) in the slot area, everything
  // sent with CSMA-CA (and its ACK) inside the CAP.
  std::vector<TimeUs> beacons;
  for (const AirLog::Tx& tx : star.air.OfType(FrameType::kBeacon)) beacons.push_back(tx.start);
  ASSERT_GE(beacons.size(), 30u);
  int inCapData = 0, acks = 0, inSlots = 0;
  for (const AirLog::Tx& tx : star.air.frames) {
    const uint8_t type = tx.psdu[0] & 7;
    if (type == static_cast<uint8_t>(FrameType::kBeacon)) continue;
    TimeUs beacon = -1;
    for (TimeUs b : beacons) {
      if (b <= tx.start) beacon = b;
    }
    ASSERT_GE(beacon, 0);
    const bool ackRequested = (tx.psdu[0] & 0x20) != 0;
    if (type == static_cast<uint8_t>(FrameType::kAck) || ackRequested) {
      EXPECT_LE(tx.end - beacon, capEnd) << "CAP frame past the CAP at " << tx.start;
      ++(ackRequested ? inCapData : acks);
    } else {
      EXPECT_GE(tx.start - beacon, capEnd) << "slot frame inside the CAP at " << tx.start;
      EXPECT_LT(tx.end - beacon, interval);
      ++inSlots;
    }
  }
  // Each request once, plus the retries after a lost ACK (two nodes that
  // chose the same boundary collide: slotted CSMA-CA does not prevent it).
  uint32_t retries = 0;
  for (size_t i = 0; i < kNodes; ++i) retries += star.devices[i]->mac.Counters().txRetries;
  EXPECT_EQ(inCapData, static_cast<int>(kNodes * handle + retries));
  EXPECT_LE(retries, kNodes * handle / 4);
  EXPECT_GE(acks, static_cast<int>(kNodes * handle));
  EXPECT_GT(inSlots, static_cast<int>(kNodes * 30));
}

}  // namespace
}  // namespace bsn::mac::test
