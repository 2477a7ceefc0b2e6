// The NLME over a fake MAC in virtual time (tests/nwk/fake_mac.hpp): the
// coordinator forms on the quietest channel; 8 devices join; a device out of
// the coordinator's range joins through a router and delivers acknowledged
// data through it; the coordinator restarts and every device is back within
// a stated bound, keeping its address; a commanded leave removes a router
// and its children; a broadcast reaches every device exactly once. The same
// NLME runs over the real MAC once mac802154's MLME is wired to MlmeSap.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "fake_mac.hpp"

namespace bsn::nwk {
namespace {

using test::FakeAir;
using test::FakeMac;

constexpr uint32_t kChannels11To14 = (1u << 11) | (1u << 12) | (1u << 13) | (1u << 14);
const TreeParameters kTree{12, 4, 3};  // Cskip(0) = 61: routers 0x0001, 0x003e, ...; end devices from 0x00f5

// One device: fake MAC that survives reboots, and the NWK/APS layers above it.
struct Node final : NlmeObserver, ApsObserver {
  struct Layers {
    Layers(Node& aNode, VirtualScheduler& aScheduler)
        : rng(aScheduler.CreateRng(aNode.mac.ExtendedAddress() * 31 + aNode.boots)),
          data(aScheduler, aNode.mac, rng),
          aps(aScheduler, data, aNode),
          nlme(aScheduler, aNode.mac, data, rng, aNode) {
      data.SetDataObserver(&aps);
      aNode.mac.Bind(nlme, data);
    }
    Rng rng;
    NwkDataService data;
    ApsDataService aps;
    Nlme nlme;
  };

  Node(FakeAir& aAir, uint64_t aExtended) : scheduler(aAir.Scheduler()), mac(aAir, aExtended) { Reboot(); }
  void Reboot() {
    ++boots;
    layers.reset();
    layers = std::make_unique<Layers>(*this, scheduler);
  }
  Nlme& nlme() { return layers->nlme; }
  NwkDataService& data() { return layers->data; }
  ApsDataService& aps() { return layers->aps; }

  void HandleNetworkFormed(Error aStatus) override { formed.push_back(aStatus); }
  void HandleJoined(Error aStatus, uint16_t aShort, bool aRejoin) override {
    joins.push_back({aStatus, aShort, aRejoin, scheduler.Now()});
  }
  void HandleLeft(bool) override { ++left; }
  void HandleChildJoined(uint16_t, uint64_t) override {}
  void HandleChildLeft(uint16_t aShort) override { childrenLeft.push_back(aShort); }
  void HandleApsDataConfirm(uint8_t, Error aStatus) override { confirms.push_back(aStatus); }
  void HandleApsDataIndication(const ApsDataIndication& aIndication) override {
    received.push_back({aIndication.srcAddress, scheduler.Now()});
  }

  struct Joined {
    Error status;
    uint16_t shortAddress;
    bool rejoin;
    TimeUs time;
  };
  struct Received {
    uint16_t src;
    TimeUs time;
  };
  VirtualScheduler& scheduler;
  FakeMac mac;
  int boots = 0;
  std::unique_ptr<Layers> layers;
  std::vector<Error> formed;
  std::vector<Joined> joins;
  int left = 0;
  std::vector<uint16_t> childrenLeft;
  std::vector<Error> confirms;
  std::vector<Received> received;
};

NlmeConfig Config(DeviceType aRole) {
  NlmeConfig c;
  c.role = aRole;
  c.tree = kTree;
  c.channelMask = kChannels11To14;
  c.rxOnWhenIdle = true;
  return c;
}

ApsDataRequest ToCoordinator(const uint8_t* aData, size_t aSize, bool aAck) {
  ApsDataRequest r;
  r.dstAddress = kCoordinatorAddress;
  r.dstEndpoint = 1;
  r.srcEndpoint = 1;
  r.cluster = 0x0100;
  r.profile = 0xc0b5;
  r.asdu = ByteView(aData, aSize);
  r.ackRequest = aAck;
  return r;
}

class Network : public ::testing::Test {
 protected:
  VirtualScheduler scheduler{42};
  FakeAir air{scheduler};
  std::vector<std::unique_ptr<Node>> nodes;  // nodes[0] is the coordinator

  Node& Add(uint64_t aExtended) {
    nodes.push_back(std::make_unique<Node>(air, aExtended));
    return *nodes.back();
  }
  Node& coordinator() { return *nodes[0]; }

  void FormOnQuietChannel() {
    // Interferers on 11, 12 and 14; channel 13 is quiet.
    air.SetNoise(11, 200);
    air.SetNoise(12, 180);
    air.SetNoise(13, 20);
    air.SetNoise(14, 190);
    Add(0x00124b0000000000);
    ASSERT_EQ(coordinator().nlme().FormNetwork(Config(DeviceType::kCoordinator)), Error::kNone);
    scheduler.RunFor(Seconds(1));
    ASSERT_EQ(coordinator().formed.size(), 1u);
    ASSERT_EQ(coordinator().formed[0], Error::kNone);
    ASSERT_EQ(coordinator().nlme().PermitJoining(kTimeNever), Error::kNone);
  }

  // Joins aCount end devices in range of the coordinator one after another;
  // returns the virtual time from the first request to the last join.
  TimeUs JoinEndDevices(size_t aCount) {
    const TimeUs start = scheduler.Now();
    for (size_t i = 0; i < aCount; ++i) {
      Node& n = Add(0x00124b0000001000 + i);
      air.Link(coordinator().mac.ExtendedAddress(), n.mac.ExtendedAddress(), 200 + static_cast<uint8_t>(i));
      EXPECT_EQ(n.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
    }
    scheduler.RunFor(Seconds(2));
    TimeUs last = start;
    for (size_t i = nodes.size() - aCount; i < nodes.size(); ++i) {
      if (!nodes[i]->joins.empty()) last = std::max(last, nodes[i]->joins.back().time);
    }
    return last - start;
  }
};

TEST_F(Network, CoordinatorFormsOnTheQuietestChannel) {
  FormOnQuietChannel();
  EXPECT_EQ(coordinator().mac.Channel(), 13);
  EXPECT_LE(coordinator().mac.PanId(), kMaxPanId);
  EXPECT_EQ(coordinator().nlme().ShortAddress(), kCoordinatorAddress);
  EXPECT_EQ(coordinator().nlme().Parameters().extendedPanId, 0x00124b0000000000u);  // its own IEEE address
}

TEST_F(Network, EightDevicesJoinWithDistinctAddresses) {
  FormOnQuietChannel();
  const TimeUs joinTime = JoinEndDevices(8);
  std::set<uint16_t> addresses;
  for (size_t i = 1; i < nodes.size(); ++i) {
    ASSERT_EQ(nodes[i]->joins.size(), 1u) << "node " << i;
    EXPECT_EQ(nodes[i]->joins[0].status, Error::kNone);
    EXPECT_TRUE(nodes[i]->nlme().IsJoined());
    EXPECT_EQ(nodes[i]->nlme().ParentAddress(), kCoordinatorAddress);
    EXPECT_EQ(nodes[i]->mac.Channel(), 13);
    EXPECT_TRUE(addresses.insert(nodes[i]->nlme().ShortAddress()).second);
    EXPECT_GE(nodes[i]->nlme().ShortAddress(), 0x00f5);  // end device slots: 4 * 61 + n
  }
  EXPECT_EQ(coordinator().nlme().Children().ChildCount(), 8);
  std::printf("[ join time ] 8 end devices, fake MAC: %.3f s virtual\n", static_cast<double>(joinTime) / 1e6);
  EXPECT_LT(joinTime, Milliseconds(300));  // one active scan (200 ms) + association
}

TEST_F(Network, DeviceBeyondRangeJoinsThroughRouterAndDeliversTwoHops) {
  FormOnQuietChannel();
  Node& router = Add(0x00124b0000000100);
  air.Link(coordinator().mac.ExtendedAddress(), router.mac.ExtendedAddress(), 230);
  ASSERT_EQ(router.nlme().Join(Config(DeviceType::kRouter)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  ASSERT_TRUE(router.nlme().IsJoined());
  EXPECT_EQ(router.nlme().ShortAddress(), 0x0001);  // first router slot

  Node& far = Add(0x00124b0000000200);
  air.Link(router.mac.ExtendedAddress(), far.mac.ExtendedAddress(), 210);  // not in the coordinator's range
  ASSERT_EQ(far.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  ASSERT_TRUE(far.nlme().IsJoined());
  EXPECT_EQ(far.nlme().ParentAddress(), 0x0001);
  EXPECT_EQ(far.nlme().Depth(), 2);
  // Router 0x0001 at depth 1: Cskip(1) = 13, its first end device is 1 + 13 * 4 + 1 = 0x0036.
  EXPECT_EQ(far.nlme().ShortAddress(), 0x0036);

  const uint8_t sample[] = {1, 2, 3, 4};
  uint8_t handle = 0;
  ASSERT_EQ(far.aps().Send(ToCoordinator(sample, sizeof(sample), true), handle), Error::kNone);
  scheduler.RunFor(Seconds(2));
  ASSERT_EQ(coordinator().received.size(), 1u);
  EXPECT_EQ(coordinator().received[0].src, 0x0036);
  ASSERT_EQ(far.confirms.size(), 1u);
  EXPECT_EQ(far.confirms[0], Error::kNone);
  EXPECT_EQ(router.data().Counters().txForwarded, 2u);  // the data up and the APS ack down
}

TEST_F(Network, EveryDeviceIsBackAfterTheCoordinatorRestarts) {
  FormOnQuietChannel();
  Node& router = Add(0x00124b0000000100);
  air.Link(coordinator().mac.ExtendedAddress(), router.mac.ExtendedAddress(), 230);
  ASSERT_EQ(router.nlme().Join(Config(DeviceType::kRouter)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  JoinEndDevices(4);
  Node& far = Add(0x00124b0000000200);
  air.Link(router.mac.ExtendedAddress(), far.mac.ExtendedAddress(), 210);
  ASSERT_EQ(far.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  std::map<Node*, uint16_t> before;
  for (size_t i = 1; i < nodes.size(); ++i) {
    ASSERT_TRUE(nodes[i]->nlme().IsJoined());
    before[nodes[i].get()] = nodes[i]->nlme().ShortAddress();
  }
  const NetworkParameters saved = coordinator().nlme().Parameters();

  // Every device streams a sample every 200 ms from now on.
  const uint8_t sample[] = {9};
  std::function<void()> stream;
  Timer streamTimer(scheduler, [](void* aContext) { (*static_cast<std::function<void()>*>(aContext))(); }, &stream);
  stream = [&] {
    for (size_t i = 1; i < nodes.size(); ++i) {
      uint8_t handle = 0;
      if (nodes[i]->nlme().IsJoined()) IgnoreError(nodes[i]->aps().Send(ToCoordinator(sample, 1, false), handle));
    }
    streamTimer.StartIn(Milliseconds(200));
  };
  stream();

  // The coordinator loses power for 3 s, then restarts from its saved network parameters.
  coordinator().mac.powered = false;
  scheduler.RunFor(Seconds(3));
  coordinator().Reboot();
  coordinator().mac.Reset();
  coordinator().mac.powered = true;
  ASSERT_EQ(coordinator().nlme().RestoreNetwork(Config(DeviceType::kCoordinator), saved), Error::kNone);
  const TimeUs restart = scheduler.Now();
  // Stated bound: detection (3 failed frames, 0.6 s) + a rejoin backoff (1 s)
  // + a scan (0.2 s) + the response: every device is back within 3 s.
  constexpr TimeUs kBound = Seconds(3);
  scheduler.RunFor(kBound);
  streamTimer.Stop();

  for (size_t i = 1; i < nodes.size(); ++i) {
    Node& n = *nodes[i];
    EXPECT_TRUE(n.nlme().IsJoined()) << "node " << i;
    EXPECT_EQ(n.nlme().ShortAddress(), before[&n]) << "node " << i << " kept its address";
    bool heard = false;
    for (const Node::Received& r : coordinator().received) heard |= r.src == before[&n] && r.time > restart;
    EXPECT_TRUE(heard) << "coordinator hears node " << i << " again";
  }
  // Its direct children rejoined it: the router and the 4 end devices.
  EXPECT_EQ(coordinator().nlme().Children().ChildCount(), 5);
  size_t rejoins = 0;
  for (size_t i = 1; i < nodes.size(); ++i) {
    for (const Node::Joined& j : nodes[i]->joins) rejoins += j.rejoin ? 1 : 0;
  }
  EXPECT_EQ(rejoins, 5u);  // the far device never lost its parent (the router stayed up)
  TimeUs lastBack = restart;
  for (size_t i = 1; i < nodes.size(); ++i) {
    for (const Node::Joined& j : nodes[i]->joins) lastBack = j.rejoin ? std::max(lastBack, j.time) : lastBack;
  }
  std::printf("[ restart   ] every device back %.3f s after the coordinator restarted (bound %.1f s)\n",
              static_cast<double>(lastBack - restart) / 1e6, static_cast<double>(kBound) / 1e6);
}

// A coordinator that restarted refuses a rejoin from an address it lost and
// answers with a leave with rejoin (05-3474 3.6.1.10): a device still rejoining
// must obey it (and then join afresh), or it retries the refused rejoin
// for ever.
TEST_F(Network, RejoiningDeviceObeysItsParentsLeaveRequest) {
  FormOnQuietChannel();
  JoinEndDevices(1);
  Node& device = *nodes[1];
  ASSERT_TRUE(device.nlme().IsJoined());
  const uint16_t address = device.nlme().ShortAddress();
  coordinator().mac.powered = false;
  const uint8_t sample[] = {9};
  for (int i = 0; i < 3; ++i) {
    uint8_t handle = 0;
    IgnoreError(device.aps().Send(ToCoordinator(sample, 1, false), handle));
    scheduler.RunFor(Milliseconds(200));
  }
  scheduler.RunFor(Milliseconds(300));
  ASSERT_FALSE(device.nlme().IsJoined());  // lost its parent: rejoining
  ASSERT_NE(device.nlme().GetState(), Nlme::State::kIdle);
  coordinator().mac.powered = true;
  NwkCommand leave;
  leave.id = NwkCommandId::kLeave;
  leave.leave.request = true;
  leave.leave.rejoin = true;
  ASSERT_EQ(coordinator().data().SendNwkCommand(address, leave, 1, 0, 0, address), Error::kNone);
  scheduler.RunFor(Milliseconds(500));
  EXPECT_EQ(device.left, 1);
  EXPECT_EQ(device.nlme().GetState(), Nlme::State::kIdle);
}

TEST_F(Network, CommandedLeaveRemovesTheRouterAndItsChildren) {
  FormOnQuietChannel();
  Node& router = Add(0x00124b0000000100);
  air.Link(coordinator().mac.ExtendedAddress(), router.mac.ExtendedAddress(), 230);
  ASSERT_EQ(router.nlme().Join(Config(DeviceType::kRouter)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  Node& far = Add(0x00124b0000000200);
  air.Link(router.mac.ExtendedAddress(), far.mac.ExtendedAddress(), 210);
  ASSERT_EQ(far.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  ASSERT_TRUE(far.nlme().IsJoined());
  ASSERT_EQ(router.nlme().Children().ChildCount(), 1);

  ASSERT_EQ(coordinator().nlme().RequestLeave(router.nlme().ShortAddress(), true), Error::kNone);
  scheduler.RunFor(Seconds(1));
  EXPECT_FALSE(router.nlme().IsJoined());
  EXPECT_FALSE(far.nlme().IsJoined());
  EXPECT_EQ(router.left, 1);
  EXPECT_EQ(far.left, 1);
  EXPECT_EQ(coordinator().nlme().Children().ChildCount(), 0);
  EXPECT_EQ(router.mac.ShortAddress(), 0xffff);  // MAC reset
  EXPECT_EQ(coordinator().nlme().RequestLeave(0x0001, true), Error::kNotFound);
}

TEST_F(Network, BroadcastReachesEveryDeviceExactlyOnce) {
  FormOnQuietChannel();
  Node& router = Add(0x00124b0000000100);
  air.Link(coordinator().mac.ExtendedAddress(), router.mac.ExtendedAddress(), 230);
  ASSERT_EQ(router.nlme().Join(Config(DeviceType::kRouter)), Error::kNone);
  scheduler.RunFor(Seconds(1));
  JoinEndDevices(4);
  for (size_t i = 0; i < 3; ++i) {
    Node& far = Add(0x00124b0000000200 + i);
    air.Link(router.mac.ExtendedAddress(), far.mac.ExtendedAddress(), 210);
    if (i == 0) air.Link(nodes[2]->mac.ExtendedAddress(), far.mac.ExtendedAddress(), 150);  // overhears an end device too
    ASSERT_EQ(far.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
  }
  scheduler.RunFor(Seconds(1));
  const uint8_t announce[] = {0x55};
  ApsDataRequest r;
  r.deliveryMode = ApsDeliveryMode::kBroadcast;
  r.dstAddress = kBroadcastAll;
  r.dstEndpoint = 0xff;
  r.srcEndpoint = 1;
  r.cluster = 0x0300;
  r.profile = 0xc0b5;
  r.asdu = ByteView(announce, 1);
  uint8_t handle = 0;
  ASSERT_EQ(coordinator().aps().Send(r, handle), Error::kNone);
  scheduler.RunFor(Seconds(1));
  for (size_t i = 1; i < nodes.size(); ++i) {
    ASSERT_TRUE(nodes[i]->nlme().IsJoined());
    EXPECT_EQ(nodes[i]->received.size(), 1u) << "node " << i;
  }
}

TEST_F(Network, JoinFailsCleanlyWithoutAnOpenNetwork) {
  FormOnQuietChannel();
  ASSERT_EQ(coordinator().nlme().PermitJoining(0), Error::kNone);
  Node& n = Add(0x00124b0000003000);
  air.Link(coordinator().mac.ExtendedAddress(), n.mac.ExtendedAddress(), 220);
  ASSERT_EQ(n.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);
  scheduler.RunFor(Seconds(2));
  ASSERT_EQ(n.joins.size(), 1u);
  EXPECT_EQ(n.joins[0].status, Error::kNotFound);
  EXPECT_FALSE(n.nlme().IsJoined());
  EXPECT_EQ(n.nlme().Join(Config(DeviceType::kEndDevice)), Error::kNone);  // can try again
}

}  // namespace
}  // namespace bsn::nwk
