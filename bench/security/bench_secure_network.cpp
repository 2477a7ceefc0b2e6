// What security costs a running network: N sim::NodeDevices (50 or 100 Hz
// orientation streaming) around a CoordinatorDevice in virtual time, once
// with frames in clear (security disabled at both ends, the pre-issue-10
// composition) and once secured as shipped (install-code admission, network
// key, ENC-MIC-32). A sniffer radio measures the data frames on air.
// Prints: mean data frame octets, data frames/s delivered to the host,
// sample delivery, channel utilisation. docs/security.md quotes the table.
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/sim/node_device.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace {

using namespace bsn;

constexpr uint8_t kChannel = 15;
constexpr TimeUs kSecond = 1000000;
constexpr TimeUs kOctetUs = 32;       // 250 kb/s O-QPSK (802.15.4-2006 6.5)
constexpr size_t kPhyHeaderOctets = 6;  // preamble 4 + SFD 1 + PHR 1

struct StillTruth final : node::TruthProvider {
  node::TruthState GetTruth(TimeUs) const override { return node::TruthState{}; }
};

struct Sink final : coordinator::HostLinkSink {
  size_t Write(ByteView aBytes) override {
    bytes.insert(bytes.end(), aBytes.data, aBytes.data + aBytes.size);
    return aBytes.size;
  }
  std::vector<uint8_t> bytes;
};

struct Sniffer final : phy::RadioObserver {
  explicit Sniffer(phy::Medium& aMedium) : radio(aMedium, phy::Position{0.1, 0.1, 0}) {
    radio.SetObserver(this);
    IgnoreError(radio.SetChannel(kChannel));
    IgnoreError(radio.Receive());
  }
  void HandleTxDone(Error, TimeUs) override {}
  void HandleRxDone(const phy::RxFrame& aFrame) override {
    airtimeUs += static_cast<TimeUs>(aFrame.length + kPhyHeaderOctets) * kOctetUs;
    mac::Frame frame;
    if (mac::ParseFrame(ByteView(aFrame.psdu, aFrame.length), frame) != Error::kNone || !frame.IsData()) return;
    if (!frame.dst.IsShort() || frame.dst.shortAddress != 0x0000) return;  // Node to coordinator.
    ++dataFrames;
    dataOctets += aFrame.length;
  }
  void HandleCcaDone(bool) override {}
  void HandleEnergyDetectDone(int8_t) override {}
  phy::SimRadio radio;
  uint64_t dataFrames = 0;
  uint64_t dataOctets = 0;
  TimeUs airtimeUs = 0;
};

struct Result {
  double meanOctets = 0;
  double framesPerSecond = 0;
  double deliveryPercent = 0;
  double utilisationPercent = 0;
  bool allJoined = true;
};

Result Run(bool aSecured, size_t aNodes, uint16_t aRateHz, double aSeconds) {
  VirtualScheduler scheduler(3);
  phy::Medium medium(scheduler, 3);
  Sink sink;
  phy::SimRadio coordinatorRadio(medium, phy::Position{0, 0, 0});
  coordinator::CoordinatorDeviceSecurity security;
  security.enabled = aSecured;
  coordinator::CoordinatorDevice coordinator(scheduler, coordinatorRadio, scheduler.CreateRng(1),
                                             scheduler.CreateRng(2), 0x00124b0000c0ffeeULL, sink, security);
  StillTruth truth;
  std::vector<std::unique_ptr<sim::NodeDevice>> nodes;
  for (size_t i = 0; i < aNodes; ++i) {
    sim::NodeDeviceConfig config;
    config.ieeeAddress = 0x00124b0000a10001ULL + i;
    config.streamId = static_cast<uint32_t>(100 + 10 * i);
    config.channelMask = 1u << kChannel;
    config.app.rateHz = aRateHz;
    config.app.label = "n";
    config.security = aSecured ? sim::NodeSecurityMode::kInstallCode : sim::NodeSecurityMode::kNone;
    const double angle = 2.0 * 3.14159265358979 * static_cast<double>(i) / static_cast<double>(aNodes);
    nodes.push_back(std::make_unique<sim::NodeDevice>(
        scheduler, medium, phy::Position{1.0 * std::cos(angle), 1.0 * std::sin(angle), 0}, truth, config));
    if (aSecured) IgnoreError(coordinator.App().CommissionNode(config.ieeeAddress, nodes.back()->InstallCode()));
  }
  coordinator::CoordinatorConfig config;
  config.nlme.channelMask = 1u << kChannel;
  IgnoreError(coordinator.App().Start(config));
  scheduler.RunFor(kSecond / 2);
  for (auto& node : nodes) {
    IgnoreError(node->Join());
    scheduler.RunFor(29000);
  }
  scheduler.RunUntil(8 * kSecond);  // Joined and streaming (joins retried); measure from here.
  Sniffer sniffer(medium);
  std::vector<uint64_t> from;
  for (auto& node : nodes) from.push_back(node->App().GetCounters().samplesTaken);
  const size_t hostFrom = sink.bytes.size();
  const uint32_t framesFrom = coordinator.App().Counters().framesReceived;
  const TimeUs measure = static_cast<TimeUs>(aSeconds * 1e6);
  scheduler.RunFor(measure);
  std::vector<uint64_t> to;
  for (auto& node : nodes) to.push_back(node->App().GetCounters().samplesTaken);
  const uint32_t frames = coordinator.App().Counters().framesReceived - framesFrom;
  scheduler.RunFor(kSecond / 2);  // Batches in flight.

  std::vector<uint64_t> got(aNodes, 0);
  host::HostLinkDecoder decoder([&](const host::Event& aEvent) {
    const auto* sample = std::get_if<host::OrientationSample>(&aEvent);
    if (sample == nullptr || (sample->header.flags & host::kSampleLost) != 0) return;
    for (size_t i = 0; i < aNodes; ++i) {
      if (nodes[i]->ShortAddress() == sample->header.shortAddress && sample->header.sampleIndex >= from[i] &&
          sample->header.sampleIndex < to[i]) {
        ++got[i];
      }
    }
  });
  decoder.Feed(0, ByteView(sink.bytes.data(), sink.bytes.size()));
  (void)hostFrom;
  Result result;
  uint64_t taken = 0, delivered = 0;
  for (size_t i = 0; i < aNodes; ++i) {
    taken += to[i] - from[i];
    delivered += got[i];
    result.allJoined = result.allJoined && nodes[i]->IsJoined();
  }
  result.meanOctets = sniffer.dataFrames == 0 ? 0 : static_cast<double>(sniffer.dataOctets) / sniffer.dataFrames;
  result.framesPerSecond = static_cast<double>(frames) / aSeconds;
  result.deliveryPercent = taken == 0 ? 0 : 100.0 * static_cast<double>(delivered) / static_cast<double>(taken);
  result.utilisationPercent = 100.0 * static_cast<double>(sniffer.airtimeUs) / static_cast<double>(measure);
  return result;
}

}  // namespace

int main() {
  std::printf("Secured network vs frames in clear (virtual time, 20 s measured after joining, seed 3)\n");
  std::printf("| nodes | rate Hz | security | data frame octets | frames/s at coordinator | samples delivered | channel use |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  struct Case {
    size_t nodes;
    uint16_t rate;
  };
  for (const Case c : {Case{7, 50}, Case{16, 50}, Case{24, 50}, Case{24, 100}}) {
    for (bool secured : {false, true}) {
      const Result r = Run(secured, c.nodes, c.rate, 20.0);
      std::printf("| %zu | %u | %s | %.1f | %.1f | %.2f %% | %.1f %% |%s\n", c.nodes, c.rate,
                  secured ? "ENC-MIC-32" : "none", r.meanOctets, r.framesPerSecond, r.deliveryPercent,
                  r.utilisationPercent, r.allJoined ? "" : " (not all joined)");
    }
  }
  return 0;
}
