// A whole body-sensor network in virtual time: one CoordinatorDevice at the
// waist, one NodeDevice per body segment fed by the walking body model,
// on-body CM3 path loss between the moving node positions, and the
// coordinator's host-link bytes decoded in-process by host_sdk's
// HostLinkDecoder. BodyNetwork is steppable (RunUntil), so a real-time
// runner can pace it to the wall clock, serve its host link and feed host
// commands back in; RunBodyNetwork() runs it to the end in one call. Host
// only.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bsn/sim/body_network_config.hpp"
#include "bsn/sim/scenario.hpp"
#include "bsn/stack/bytes.hpp"
#include "bsn/stack/time.hpp"

namespace bsn::coordinator {
class CoordinatorDevice;
}  // namespace bsn::coordinator

namespace bsn::sim {

// lower-body-7: pelvis, both thighs, shanks and feet (sensor 5 cm in front
// of each segment, mid-thigh and mid-shank).
BodyNetworkConfig LowerBody7Preset();

// What a body run adds to a plain config: faults and interference from the
// scenario's [[fault]] / [[interference]] tables, an air capture, progress.
struct BodyRunOptions {
  std::vector<FaultConfig> faults;  // FaultConfig::node: 1-based index into BodyNetworkConfig::nodes
  std::vector<InterferenceConfig> interference;
  std::string pcapPath;  // every frame on the air (LINKTYPE 195); empty: none
  // Called every simulated 0.1 s with the fraction done (RunBodyNetwork only).
  std::function<void(double)> progress;
};

struct BodyNodeResult {
  std::string label;
  uint16_t shortAddress = 0xffff;
  bool joined = false;
  uint64_t samplesExpected = 0;  // samples the node took (every boot summed)
  uint64_t samplesReceived = 0;  // decoded by the host SDK
  uint64_t samplesLost = 0;      // lost slots the decoder reported
  double deliveredPercent = 0.0;
  uint64_t framesSent = 0;       // MAC data frames the node sent (retries not counted)
  uint64_t macRetries = 0;
  uint32_t reboots = 0;          // node_reboot faults applied
  // mac_mode bsn: the coordinator's answer to the node's StreamRequest
  // (node::StreamStatusToString: "admitted", "superframe_full",
  // "frame_too_long", ...; "none" before one came); empty in a nonbeacon network. bsnStream: the admitted stream index (its data slot).
  std::string stream;
  int bsnStream = -1;
  uint64_t slotFrames = 0;       // frames sent in its data slots
  uint64_t slotRetransmissions = 0;  // frames sent in retransmission slots
  double crystalPpm = 0.0;       // the node's clock error as configured
  // Largest |decoded sample stamp - true time the sample was taken|: what
  // the crystal error did to the times the host sees (no TimeSync in a
  // nonbeacon network, issue 9; in mac_mode bsn the discipline's error).
  double maxClockErrorMs = 0.0;
  // The same in microseconds, and (mac_mode bsn, where every stamp is the
  // coordinator's t(0) + index x period in network time) its p50 / p99
  // over the node's decoded samples; 0 in a nonbeacon network.
  double clockErrorMaxUs = 0.0;
  double clockErrorP50Us = 0.0;
  double clockErrorP99Us = 0.0;
  double latencyP50Ms = 0.0;     // sample time to host receive time
  double latencyP99Ms = 0.0;
  // The node's last frame as the coordinator's node table holds it
  // (hasLink false if no frame arrived).
  bool hasLink = false;
  int rssiDbm = 0;
  uint32_t lqi = 0;
  double rmsRollDeg = 0.0;
  double rmsPitchDeg = 0.0;
  double rmsYawDeg = 0.0;
};

struct BodyNetworkResult {
  std::string macMode = "nonbeacon";  // or "bsn"
  // mac_mode bsn, the coordinator's schedule: slot frames secured (CCM*
  // ENC-MIC-32), slot frames from admitted streams, and those refused
  // before use (MIC, level, unsecured: securityFailures; old counter: replayed).
  bool bsnSecured = false;
  uint64_t bsnSlotFrames = 0;
  uint64_t bsnSecurityFailures = 0;
  uint64_t bsnReplayed = 0;
  std::vector<BodyNodeResult> nodes;
  uint64_t samplesExpected = 0;
  uint64_t samplesReceived = 0;
  double deliveryRatio = 0.0;  // samplesReceived / samplesExpected
  uint64_t framesSent = 0;       // MAC data frames sent by every node
  uint64_t framesDelivered = 0;  // node frames the coordinator forwarded to the host
  double latencyMeanMs = 0.0;
  double latencyP99Ms = 0.0;
  double channelUtilisation = 0.0;  // airtime of every frame on the coordinator's channel / sim time
  uint64_t airFrames = 0;
  // The coordinator formed a network (false: every channel of its mask
  // was above the ED limit, or it was off at the end) and on which channel.
  bool formed = false;
  uint8_t channel = 0;
  double kneeRmsErrorLeftDeg = 0.0;
  double kneeRmsErrorRightDeg = 0.0;
  size_t kneePairsLeft = 0;
  size_t kneePairsRight = 0;
  double simSeconds = 0.0;
  double wallSeconds = 0.0;
  std::vector<uint8_t> hostLinkBytes;  // everything the coordinator sent to the host
};

class BodyNetwork {
 public:
  // Host-link bytes as the coordinator's UART would hand them over, with
  // the virtual time they left (every 10 ms of virtual time, batched).
  using HostLinkHandler = std::function<void(TimeUs aTime, ByteView aBytes)>;

  // Builds and powers the network (the coordinator forms at 0, nodes join
  // from 0.5 s, 29 ms apart). Throws std::invalid_argument on a bad
  // configuration or option, host::RecordingError / std::runtime_error if
  // the recording or pcap cannot be written.
  explicit BodyNetwork(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions = {});
  ~BodyNetwork();
  BodyNetwork(const BodyNetwork&) = delete;
  BodyNetwork& operator=(const BodyNetwork&) = delete;

  // Also called for bytes after Finish() flushed them. Set before running.
  void SetHostLinkHandler(HostLinkHandler aHandler);
  // Bytes from the host (commands) reach the coordinator's UART now.
  void InjectHostBytes(ByteView aBytes);

  // Runs virtual time up to aTime (no further than the end, config.seconds).
  void RunUntil(TimeUs aTime);
  TimeUs Now() const;
  TimeUs End() const;
  bool Done() const { return Now() >= End(); }

  // Flushes the host link, closes the recording and the pcap and
  // summarises (call once, after the last RunUntil).
  BodyNetworkResult Finish();

  // For tests and tools.
  size_t NodeCount() const;
  class NodeDevice& Node(size_t aIndex);
  // The coordinator now (std::logic_error while a restart fault has it off).
  coordinator::CoordinatorDevice& Coordinator();

 private:
  struct Impl;
  std::unique_ptr<Impl> mImpl;
};

// Runs the network to the end; throws as BodyNetwork's constructor does.
BodyNetworkResult RunBodyNetwork(const BodyNetworkConfig& aConfig, const BodyRunOptions& aOptions = {});

std::string FormatBodyNetworkText(const BodyNetworkResult& aResult);
std::string FormatBodyNetworkJson(const BodyNetworkResult& aResult);

}  // namespace bsn::sim
