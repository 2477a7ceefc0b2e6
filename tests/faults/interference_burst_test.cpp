// Fault: a 30 s interference burst (a Wi-Fi transmitter next to the body,
// on the network's channel, always on) while 3 nodes stream. Nothing may
// crash; the host must count the loss exactly (every missing sample index
// marked lost, no sample invented), the loss must lie inside the burst, and
// every node must stream again after it.
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "bsn/phy/wifi_interferer.hpp"
#include "fault_network.hpp"

namespace bsn::faults {
namespace {

TEST(InterferenceBurstTest, ThirtySecondBurstLossCountedExactlyAndRecovers) {
  FaultNetworkConfig config;
  config.nodes = 3;
  config.rateHz = 20;
  FaultNetwork network(config);
  ASSERT_TRUE(network.Start()) << network.JoinReport();
  network.RunFor(2000000);

  // Channel 15 is 2425 MHz (802.15.4-2006 6.1.2.1: 2405 + 5 (k - 11)).
  phy::WifiInterfererConfig jammer;
  jammer.centreMhz = 2425.0;
  jammer.bandwidthMhz = 20.0;
  jammer.dutyCycle = 1.0;
  jammer.burstUs = 100000;
  jammer.powerDbm = 20.0;
  jammer.position = phy::Position{0.5, 0.0, 0.0};
  phy::WifiInterferer interferer(network.Medium(), jammer, 99);
  const TimeUs burstStart = network.Now();
  interferer.Start();
  network.RunFor(30000000);
  interferer.Stop();
  const TimeUs burstEnd = network.Now();
  const TimeUs back = network.RunUntil(
      [&] {
        for (size_t i = 0; i < network.NodeCount(); ++i) {
          const auto& s = network.Samples(i);
          if (!network.Node(i)->IsJoined() || s.empty() || s.back().networkTimeUs < burstEnd) return false;
        }
        return true;
      },
      10000000);
  ASSERT_GE(back, 0) << "a node did not stream again within 10 s of the burst";
  network.RunFor(2000000);
  std::printf("interference burst: %llu bursts on air, nodes streaming again %.0f ms after it\n",
              static_cast<unsigned long long>(interferer.Bursts()), back / 1000.0);

  for (size_t i = 0; i < network.NodeCount(); ++i) {
    std::set<uint64_t> received, lost;
    uint64_t lostOutside = 0;
    for (const HostSample& s : network.Samples(i)) {
      if (!s.lost) {
        EXPECT_TRUE(received.insert(s.index).second) << "node " << i << " sample " << s.index << " twice";
        continue;
      }
      lost.insert(s.index);
      // A lost slot's time is the slot's own: inside the burst (plus the
      // batch in flight when it began).
      if (s.networkTimeUs < burstStart - 500000 || s.networkTimeUs > burstEnd + 500000) ++lostOutside;
    }
    ASSERT_FALSE(received.empty());
    const uint64_t first = *received.begin(), last = *received.rbegin();
    uint64_t missing = 0;
    for (uint64_t k = first; k <= last; ++k) {
      if (received.count(k)) {
        EXPECT_EQ(lost.count(k), 0u) << "node " << i << " sample " << k << " both received and lost";
      } else {
        ++missing;
        EXPECT_EQ(lost.count(k), 1u) << "node " << i << " sample " << k << " missing but not marked lost";
      }
    }
    EXPECT_EQ(lost.size(), missing) << "node " << i;
    EXPECT_EQ(lostOutside, 0u) << "node " << i << " lost samples outside the burst";
    // Every sample the node took up to its last delivered one is accounted for.
    EXPECT_EQ(received.size() + lost.size(), last - first + 1);
    EXPECT_LE(last + 1, network.Node(i)->App().GetNextSampleIndex());
    std::printf("node %zu: %zu received, %zu lost (all inside the burst), %u samples taken\n", i + 1,
                received.size(), lost.size(), network.Node(i)->App().GetNextSampleIndex());
  }
  EXPECT_EQ(network.UnattributedSamples(), 0u);
}

}  // namespace
}  // namespace bsn::faults
