// Fault: a router is lost mid-stream (powered off for good). Its children,
// which joined through it (the coordinator admitted them by install code
// and tunneled their network key through the router), must rejoin
// elsewhere (here the coordinator, the only other parent in range) within
// kRejoinBoundUs, the host must mark exactly their missing samples and
// attribute nothing wrongly, and the coordinator's own children must keep
// streaming through it all.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <set>
#include <vector>

#include "fault_network.hpp"

namespace bsn::faults {
namespace {

constexpr TimeUs kRejoinBoundUs = 3000000;
constexpr size_t kNodes = 4;
constexpr size_t kRouterChildren = 2;
constexpr uint16_t kRateHz = 50;
constexpr int64_t kSamplePeriodUs = 1000000 / kRateHz;

FaultNetworkConfig RouterConfig(bool aSecure) {
  FaultNetworkConfig config;
  config.nodes = kNodes;
  config.routerChildren = kRouterChildren;
  config.rateHz = kRateHz;
  config.secure = aSecure;
  return config;
}

// Every child of the router joined through it and streams.
void ExpectChildrenBehindTheRouter(FaultNetwork& aNetwork) {
  ASSERT_NE(aNetwork.Router(), nullptr);
  const uint16_t router = aNetwork.Router()->ShortAddress();
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
    const uint16_t parent = aNetwork.Node(i)->Nlme().ParentAddress();
    EXPECT_EQ(parent, aNetwork.IsRouterChild(i) ? router : uint16_t{0x0000}) << "node " << i + 1;
    EXPECT_GT(aNetwork.ReceivedCount(i), 0u) << "node " << i + 1 << " not streaming";
  }
}

struct Loss {
  TimeUs offAt = 0;
  TimeUs backUs = -1;  // every child rejoined (parent: the coordinator) and delivering again
  std::vector<TimeUs> rejoinedUs;  // per router child, after the power-off
  uint64_t directDuring = 0;      // samples of the coordinator's own children meanwhile
};

Loss LoseTheRouter(FaultNetwork& aNetwork) {
  Loss out;
  aNetwork.RunFor(2000000);
  std::vector<uint64_t> before;
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) before.push_back(aNetwork.ReceivedCount(i));
  out.offAt = aNetwork.Now();
  aNetwork.RouterOff();
  out.rejoinedUs.assign(aNetwork.NodeCount(), -1);
  out.backUs = aNetwork.RunUntil(
      [&] {
        bool all = true;
        for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
          if (!aNetwork.IsRouterChild(i)) continue;
          const sim::NodeDevice* node = aNetwork.Node(i);
          const bool back = node->IsJoined() && node->Nlme().ParentAddress() == 0x0000 &&
                            aNetwork.ReceivedCount(i) > before[i];
          if (back && out.rejoinedUs[i] < 0) out.rejoinedUs[i] = aNetwork.Now() - out.offAt;
          all = all && back;
        }
        return all;
      },
      kRejoinBoundUs);
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
    if (!aNetwork.IsRouterChild(i)) out.directDuring += aNetwork.ReceivedCount(i) - before[i];
  }
  return out;
}

// Exact host accounting of one node over its whole run: every index from
// its first to its last received sample is received or marked lost, once;
// consecutive received samples are kSamplePeriodUs apart per index (none
// carries another node's or another time's data).
struct Accounting {
  size_t received = 0, lost = 0;
  uint64_t late = 0, unmarked = 0, misplaced = 0;
  uint64_t lostFrom = 0, lostTo = 0;
};

Accounting Account(const std::vector<HostSample>& aSamples) {
  Accounting a;
  std::set<uint64_t> lost;
  std::map<uint64_t, int64_t> received;  // index -> network time
  for (const HostSample& s : aSamples) {
    if (s.lost) {
      EXPECT_TRUE(lost.insert(s.index).second) << "slot " << s.index << " marked lost twice";
    } else {
      EXPECT_TRUE(received.emplace(s.index, s.networkTimeUs).second) << "sample " << s.index << " twice";
    }
  }
  if (received.empty()) return a;
  a.received = received.size();
  a.lost = lost.size();
  if (!lost.empty()) {
    a.lostFrom = *lost.begin();
    a.lostTo = *lost.rbegin();
  }
  const uint64_t first = received.begin()->first, last = received.rbegin()->first;
  for (uint64_t k = first; k <= last; ++k) {
    const size_t seen = received.count(k) + lost.count(k);
    a.late += seen == 2 ? 1 : 0;
    a.unmarked += seen == 0 ? 1 : 0;
  }
  for (auto it = received.begin(), next = std::next(it); next != received.end(); it = next++) {
    const int64_t expected = static_cast<int64_t>(next->first - it->first) * kSamplePeriodUs;
    const int64_t actual = next->second - it->second;
    a.misplaced += (actual < expected - 2000 || actual > expected + 2000) ? 1 : 0;
  }
  return a;
}

void ExpectRouterLossHandled(FaultNetwork& aNetwork, const char* aLabel) {
  ExpectChildrenBehindTheRouter(aNetwork);
  const Loss loss = LoseTheRouter(aNetwork);
  ASSERT_GE(loss.backUs, 0) << aLabel << ": not every child of the router rejoined and streamed within "
                            << kRejoinBoundUs / 1000 << " ms: " << aNetwork.JoinReport();
  aNetwork.RunFor(1000000);
  std::printf("router loss (%s): all children back %.0f ms after the power-off", aLabel, loss.backUs / 1000.0);
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
    if (aNetwork.IsRouterChild(i)) std::printf(", node %zu %.0f ms", i + 1, loss.rejoinedUs[i] / 1000.0);
  }
  std::printf("\n");
  // The coordinator's own children streamed on (>= 90 % of their slots).
  const double outageS = static_cast<double>(loss.backUs) * 1e-6;
  const size_t direct = aNetwork.NodeCount() - kRouterChildren;
  EXPECT_GE(static_cast<double>(loss.directDuring), 0.9 * static_cast<double>(direct) * kRateHz * outageS - 20);
  for (size_t i = 0; i < aNetwork.NodeCount(); ++i) {
    const Accounting a = Account(aNetwork.Samples(i));
    std::printf("  node %zu (%s): %zu received, %zu marked lost (indices %llu-%llu), %llu late, %llu unmarked, "
                "%llu misplaced\n",
                i + 1, aNetwork.IsRouterChild(i) ? "router child" : "coordinator child", a.received, a.lost,
                static_cast<unsigned long long>(a.lostFrom), static_cast<unsigned long long>(a.lostTo),
                static_cast<unsigned long long>(a.late), static_cast<unsigned long long>(a.unmarked),
                static_cast<unsigned long long>(a.misplaced));
    EXPECT_EQ(a.late, 0u) << "node " << i + 1 << ": samples marked lost that it delivered";
    EXPECT_EQ(a.unmarked, 0u) << "node " << i + 1 << ": samples neither received nor marked lost";
    EXPECT_EQ(a.misplaced, 0u) << "node " << i + 1 << ": a sample at the wrong time for its index";
    if (!aNetwork.IsRouterChild(i)) continue;
    // The gap is marked, and only around the loss: what the node took
    // between the power-off and its rejoin (a batch in flight before it).
    ASSERT_GT(a.lost, 0u) << "node " << i + 1 << ": the router's loss left no marked gap";
    const double lostMax = (static_cast<double>(loss.rejoinedUs[i]) * 1e-6 + 0.3) * kRateHz;
    EXPECT_LE(static_cast<double>(a.lost), lostMax) << "node " << i + 1;
    EXPECT_GE(aNetwork.Node(i)->App().GetCounters().samplesTaken, a.lostTo) << "node " << i + 1;
  }
  EXPECT_EQ(aNetwork.UnattributedSamples(), 0u);
  EXPECT_EQ(aNetwork.Decoder().Counters().damagedFrames, 0u);
}

// Secured (the default): the children were admitted through the router by
// the coordinator, rejoin it under the network key and go on streaming.
TEST(RouterLossTest, ChildrenRejoinTheCoordinatorAndTheHostMarksExactlyTheMissingSamples) {
  FaultNetwork network(RouterConfig(true));
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(1000000);
  ExpectRouterLossHandled(network, "secured");
  // They rejoined under the network key they already held (NWK rejoin
  // request, no link-key phase, no second key transport).
  EXPECT_EQ(network.Coordinator()->Security()->Counters().securedRejoins, kRouterChildren);
  for (size_t i = 0; i < network.NodeCount(); ++i) {
    EXPECT_EQ(network.Node(i)->Security().Counters().keysInstalled, 1u) << "node " << i + 1;
  }
}

// The same in clear, to tell a NWK fault from a security one.
TEST(RouterLossTest, InClearTheChildrenRejoinTheCoordinatorToo) {
  FaultNetwork network(RouterConfig(false));
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(1000000);
  ExpectRouterLossHandled(network, "in clear");
}

// Same seed, same run: the router, its children's joins through it and
// their rejoins after its loss come out identical, sample for sample.
TEST(RouterLossTest, SameSeedSameRun) {
  std::vector<std::vector<HostSample>> runs[2];
  TimeUs back[2] = {-1, -1};
  for (int run = 0; run < 2; ++run) {
    FaultNetwork network(RouterConfig(true));
    ASSERT_TRUE(network.Start()) << network.JoinReport();
    back[run] = LoseTheRouter(network).backUs;
    network.RunFor(500000);
    for (size_t i = 0; i < network.NodeCount(); ++i) runs[run].push_back(network.Samples(i));
  }
  EXPECT_EQ(back[0], back[1]);
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (size_t i = 0; i < runs[0].size(); ++i) {
    ASSERT_EQ(runs[0][i].size(), runs[1][i].size()) << "node " << i + 1;
    for (size_t k = 0; k < runs[0][i].size(); ++k) {
      const HostSample& a = runs[0][i][k];
      const HostSample& b = runs[1][i][k];
      ASSERT_TRUE(a.index == b.index && a.networkTimeUs == b.networkTimeUs && a.lost == b.lost)
          << "node " << i + 1 << " sample " << k;
    }
  }
}

}  // namespace
}  // namespace bsn::faults
