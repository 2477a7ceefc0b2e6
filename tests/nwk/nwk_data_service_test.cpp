// The NWK data path with the APS on top, in virtual time, over a fake MAC
// "air" with a fixed range graph: a device out of the coordinator's range
// delivers acknowledged data through a router (2 hops, radius decremented),
// a broadcast reaches every device exactly once, and malformed frames are
// counted and dropped.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <vector>

#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::nwk {
namespace {

const TreeParameters kTree{5, 3, 3};

class Air;

// One device: MAC stand-in, NWK data service, APS data service, application recorder.
struct Device final : McpsDataSink, ApsObserver {
  Device(Air& aAir, VirtualScheduler& aScheduler, const NodePosition& aPosition);
  Error SendMacData(uint16_t aMacDst, ByteView aMsdu) override;
  void HandleApsDataConfirm(uint8_t, Error aStatus) override { confirms.push_back(aStatus); }
  void HandleApsDataIndication(const ApsDataIndication& aIndication) override {
    indications.push_back(aIndication);
    asdus.emplace_back(aIndication.asdu.begin(), aIndication.asdu.end());
  }

  Air& air;
  Rng rng;
  NwkDataService nwk;
  ApsDataService aps;
  std::vector<Error> confirms;
  std::vector<ApsDataIndication> indications;
  std::vector<std::vector<uint8_t>> asdus;
  std::vector<uint8_t> lastRadiusSeen;
};

// Delivers each MAC frame 1 ms later to the addressed neighbour (unicast,
// if in range) or to every neighbour in range (broadcast). Records every
// MAC transmission with its sender.
class Air {
 public:
  explicit Air(VirtualScheduler& aScheduler) : mScheduler(aScheduler) {}
  void Add(Device& aDevice) { mDevices[aDevice.nwk.Position().address] = &aDevice; }
  void Link(uint16_t aA, uint16_t aB) {
    mRange[aA].insert(aB);
    mRange[aB].insert(aA);
  }
  Error Transmit(uint16_t aFrom, uint16_t aTo, ByteView aMsdu) {
    if (aTo != 0xffff && mRange[aFrom].count(aTo) == 0) return Error::kNoAck;  // MAC retries exhausted
    log.push_back({aFrom, aTo, std::vector<uint8_t>(aMsdu.begin(), aMsdu.end())});
    mQueue.push_back(log.size() - 1);
    mTimer.StartIn(Milliseconds(1));
    return Error::kNone;
  }
  struct Transmission {
    uint16_t from;
    uint16_t to;
    std::vector<uint8_t> msdu;
  };
  std::vector<Transmission> log;

 private:
  void Deliver() {
    std::vector<size_t> due;
    due.swap(mQueue);
    for (size_t index : due) {
      const Transmission t = log[index];  // a copy: delivering may append to log and reallocate it
      for (uint16_t listener : mRange[t.from]) {
        if (t.to != 0xffff && t.to != listener) continue;
        Device* d = mDevices[listener];
        d->lastRadiusSeen.push_back(t.msdu.size() > 6 ? t.msdu[6] : 0);
        d->nwk.HandleMacData(t.from, ByteView(t.msdu.data(), t.msdu.size()), 200);
      }
    }
  }
  VirtualScheduler& mScheduler;
  std::map<uint16_t, Device*> mDevices;
  std::map<uint16_t, std::set<uint16_t>> mRange;
  std::vector<size_t> mQueue;
  Timer mTimer{mScheduler, &Timer::Member<Air, &Air::Deliver>, this};
};

Device::Device(Air& aAir, VirtualScheduler& aScheduler, const NodePosition& aPosition)
    : air(aAir), rng(aScheduler.CreateRng(aPosition.address)), nwk(aScheduler, *this, rng), aps(aScheduler, nwk, *this) {
  nwk.SetPosition(aPosition);
  nwk.SetDataObserver(&aps);
  air.Add(*this);
}

Error Device::SendMacData(uint16_t aMacDst, ByteView aMsdu) { return air.Transmit(nwk.Position().address, aMacDst, aMsdu); }

NodePosition Position(uint16_t aAddress, uint8_t aDepth, uint16_t aParent, DeviceType aRole) {
  NodePosition p;
  p.address = aAddress;
  p.depth = aDepth;
  p.parent = aParent;
  p.role = aRole;
  p.tree = kTree;
  return p;
}

TEST(NwkDataService, EndDeviceBeyondRangeReachesCoordinatorThroughRouter) {
  VirtualScheduler scheduler(3);
  Air air(scheduler);
  // Cm 5 Rm 3 Lm 3: router 0x0001 under the coordinator; its first end device is 1 + 6 * 3 + 1 = 0x0014.
  Device coordinator(air, scheduler, Position(0x0000, 0, kNoShortAddress, DeviceType::kCoordinator));
  Device router(air, scheduler, Position(0x0001, 1, 0x0000, DeviceType::kRouter));
  Device sensor(air, scheduler, Position(0x0014, 2, 0x0001, DeviceType::kEndDevice));
  air.Link(0x0000, 0x0001);
  air.Link(0x0001, 0x0014);  // the sensor cannot hear the coordinator

  const uint8_t sample[] = {0x10, 0x20, 0x30};
  ApsDataRequest request;
  request.dstAddress = 0x0000;
  request.dstEndpoint = 1;
  request.srcEndpoint = 1;
  request.cluster = 0x0100;
  request.profile = 0xc0b5;
  request.asdu = ByteView(sample, sizeof(sample));
  request.ackRequest = true;
  uint8_t handle = 0;
  ASSERT_EQ(sensor.aps.Send(request, handle), Error::kNone);
  scheduler.RunFor(Seconds(5));

  ASSERT_EQ(coordinator.indications.size(), 1u);
  EXPECT_EQ(coordinator.indications[0].srcAddress, 0x0014);
  EXPECT_EQ(coordinator.asdus[0], std::vector<uint8_t>(sample, sample + 3));
  ASSERT_EQ(sensor.confirms.size(), 1u);
  EXPECT_EQ(sensor.confirms[0], Error::kNone);  // the APS ack came back down through the router
  EXPECT_EQ(router.nwk.Counters().txForwarded, 2u);  // data up, ack down
  EXPECT_EQ(sensor.aps.Counters().txRetries, 0u);
  // On the air: sensor -> router -> coordinator, radius 6 then 5 (2 * nwkMaxDepth, minus one hop).
  ASSERT_GE(air.log.size(), 2u);
  EXPECT_EQ(air.log[0].from, 0x0014);
  EXPECT_EQ(air.log[0].to, 0x0001);
  EXPECT_EQ(air.log[1].from, 0x0001);
  EXPECT_EQ(air.log[1].to, 0x0000);
  EXPECT_EQ(air.log[0].msdu[6], 6);
  EXPECT_EQ(air.log[1].msdu[6], 5);
  NwkFrame relayed;
  ASSERT_EQ(ParseNwkFrame(ByteView(air.log[1].msdu.data(), air.log[1].msdu.size()), relayed), Error::kNone);
  EXPECT_EQ(relayed.header.src, 0x0014);  // NWK source unchanged by the relay
  EXPECT_TRUE(relayed.header.endDeviceInitiator);
}

TEST(NwkDataService, BroadcastReachesEveryDeviceExactlyOnce) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    VirtualScheduler scheduler(seed);
    Air air(scheduler);
    std::vector<std::unique_ptr<Device>> devices;
    // Coordinator, routers 0x0001 0x0016 0x002b, their end devices, and a
    // second-level router 0x0002 with an end device of its own.
    devices.push_back(std::make_unique<Device>(air, scheduler, Position(0x0000, 0, kNoShortAddress, DeviceType::kCoordinator)));
    const uint16_t routers[] = {0x0001, 0x0016, 0x002b};
    for (uint16_t r : routers) devices.push_back(std::make_unique<Device>(air, scheduler, Position(r, 1, 0x0000, DeviceType::kRouter)));
    devices.push_back(std::make_unique<Device>(air, scheduler, Position(0x0002, 2, 0x0001, DeviceType::kRouter)));
    devices.push_back(std::make_unique<Device>(air, scheduler, Position(0x0040, 1, 0x0000, DeviceType::kEndDevice)));
    devices.push_back(std::make_unique<Device>(air, scheduler, Position(0x0014, 2, 0x0001, DeviceType::kEndDevice)));
    devices.push_back(std::make_unique<Device>(air, scheduler, Position(0x0006, 3, 0x0002, DeviceType::kEndDevice)));
    // Everyone at depth <= 1 hears each other (duplicates galore); the rest hear their parent only.
    const uint16_t near[] = {0x0000, 0x0001, 0x0016, 0x002b, 0x0040};
    for (uint16_t a : near) {
      for (uint16_t b : near) {
        if (a < b) air.Link(a, b);
      }
    }
    air.Link(0x0001, 0x0002);
    air.Link(0x0001, 0x0014);
    air.Link(0x0002, 0x0006);  // 0x0006: first end device of 0x0002 (2 + Cskip(2) * 3 + 1)

    const uint8_t announcement[] = {0xaa, 0xbb};
    ApsDataRequest request;
    request.deliveryMode = ApsDeliveryMode::kBroadcast;
    request.dstAddress = kBroadcastAll;
    request.dstEndpoint = 0xff;
    request.srcEndpoint = 1;
    request.cluster = 0x0200;
    request.profile = 0xc0b5;
    request.asdu = ByteView(announcement, sizeof(announcement));
    uint8_t handle = 0;
    ASSERT_EQ(devices[0]->aps.Send(request, handle), Error::kNone);
    scheduler.RunFor(Seconds(2));
    size_t duplicatesSuppressed = 0;
    for (size_t i = 1; i < devices.size(); ++i) {
      EXPECT_EQ(devices[i]->indications.size(), 1u)
          << "device 0x" << std::hex << devices[i]->nwk.Position().address << " seed " << seed;
      duplicatesSuppressed +=
          devices[i]->nwk.Counters().rxDropped[static_cast<size_t>(DropReason::kDuplicateBroadcast)];
    }
    EXPECT_TRUE(devices[0]->indications.empty());  // the originator does not deliver its own broadcast
    EXPECT_GT(duplicatesSuppressed, 0u);             // the topology did produce duplicates
    for (const auto& d : devices) {
      if (d->nwk.Position().role == DeviceType::kEndDevice) {
        EXPECT_EQ(d->nwk.Counters().txRebroadcast, 0u);
      }
    }
  }
}

TEST(NwkDataService, MalformedAndSecuredFramesAreCountedAndDropped) {
  VirtualScheduler scheduler(1);
  Air air(scheduler);
  Device coordinator(air, scheduler, Position(0x0000, 0, kNoShortAddress, DeviceType::kCoordinator));
  const uint8_t truncated[] = {0x08, 0x00, 0x00};
  const uint8_t secured[] = {0x08, 0x02, 0x00, 0x00, 0x01, 0x00, 0x05, 0x01, 0x28, 0x00};
  const uint8_t badCommand[] = {0x09, 0x00, 0x00, 0x00, 0x01, 0x00, 0x05, 0x02, 0x04};
  coordinator.nwk.HandleMacData(0x0001, ByteView(truncated, sizeof(truncated)), 100);
  coordinator.nwk.HandleMacData(0x0001, ByteView(secured, sizeof(secured)), 100);
  coordinator.nwk.HandleMacData(0x0001, ByteView(badCommand, sizeof(badCommand)), 100);
  EXPECT_EQ(coordinator.nwk.Counters().rxMalformed, 2u);
  EXPECT_EQ(coordinator.nwk.Counters().rxSecured, 1u);
  EXPECT_TRUE(coordinator.indications.empty());
}

TEST(NwkDataService, RefusesUnroutableDestinations) {
  VirtualScheduler scheduler(1);
  Air air(scheduler);
  Device coordinator(air, scheduler, Position(0x0000, 0, kNoShortAddress, DeviceType::kCoordinator));
  const uint8_t payload[] = {1};
  EXPECT_EQ(coordinator.nwk.SendNwkData(0x0000, ByteView(payload, 1), 0), Error::kInvalidArgs);
  EXPECT_EQ(coordinator.nwk.SendNwkData(0x7000, ByteView(payload, 1), 0), Error::kNotFound);  // unallocated
}

}  // namespace
}  // namespace bsn::nwk
