// The fault-suite harness: see fault_network.hpp.
#include "fault_network.hpp"

#include <algorithm>
#include <cstdio>
#include <iterator>
#include <variant>

namespace bsn::faults {
namespace {

constexpr uint64_t kCoordinatorIeee = 0x00124b0000c00001ULL;
constexpr uint64_t kNodeIeeeBase = 0x00124b0000a00000ULL;
constexpr uint64_t kRouterIeee = 0x00124b0000b00001ULL;
constexpr TimeUs kTickUs = 10000;         // host link delivered every 10 ms
constexpr TimeUs kJoinStaggerUs = 29000;  // as the body network switches nodes on
constexpr TimeUs kFormUs = 500000;

// Node positions around the waist, metres from the coordinator.
phy::Position NodePosition(size_t aIndex) {
  const double x = 0.15 + 0.05 * static_cast<double>(aIndex % 4);
  const double y = (aIndex % 2 == 0 ? 0.1 : -0.1) * static_cast<double>(1 + aIndex / 4);
  return phy::Position{x, y, -0.3};
}

// The router at the chest, its children around it, all about 0.5 m from
// the coordinator at the waist.
constexpr phy::Position kRouterPosition{0.1, 0.0, 0.2};
phy::Position RouterChildPosition(size_t aChild) {
  return phy::Position{kRouterPosition.x + 0.1 + 0.05 * static_cast<double>(aChild), (aChild % 2 == 0 ? 0.1 : -0.1),
                       kRouterPosition.z + 0.1};
}

}  // namespace

size_t FaultNetwork::ByteSink::Write(ByteView aBytes) {
  pending.insert(pending.end(), aBytes.data, aBytes.data + aBytes.size);
  return aBytes.size;
}

FaultNetwork::FaultNetwork(const FaultNetworkConfig& aConfig)
    : mConfig(aConfig),
      mScheduler(aConfig.seed),
      mMedium(mScheduler, aConfig.seed),
      mTick(mScheduler, &Timer::Member<FaultNetwork, &FaultNetwork::HandleTick>, this) {
  mNodes.resize(aConfig.nodes);
  mNodeBoots.assign(aConfig.nodes, 0);
  mLastShort.assign(aConfig.nodes, 0xffff);
  mNodeFlash.resize(aConfig.nodes);  // never resized again: the devices hold pointers
  mSamples.resize(aConfig.nodes);
  mReceived.assign(aConfig.nodes, 0);
  mLost.assign(aConfig.nodes, 0);
  for (size_t i = 0; i < aConfig.nodes; ++i) {
    const size_t direct = aConfig.nodes - std::min(aConfig.routerChildren, aConfig.nodes);
    mPositions.push_back(i < direct ? NodePosition(i) : RouterChildPosition(i - direct));
  }
  Rng keyRng = mScheduler.CreateRng(7);  // the key the coordinator was given at manufacture
  for (uint8_t& b : mNetworkKey) b = static_cast<uint8_t>(keyRng.NextUint32());
  mDecoder = std::make_unique<host::HostLinkDecoder>([this](const host::Event& aEvent) { HandleEvent(aEvent); });
}

FaultNetwork::~FaultNetwork() {
  mTick.Stop();
  mNodes.clear();
  mRouter.reset();
  mCoordinator.reset();
  mCoordinatorRadio.reset();
}

uint64_t FaultNetwork::NodeIeee(size_t aIndex) const { return kNodeIeeeBase + aIndex + 1; }
uint64_t FaultNetwork::RouterIeee() const { return kRouterIeee; }

bool FaultNetwork::JoinNodes(size_t aFirst, size_t aEnd, TimeUs aTimeoutUs) {
  for (size_t i = aFirst; i < aEnd; ++i) {
    NodeOn(i);
    mScheduler.RunFor(kJoinStaggerUs);
  }
  return RunUntil(
             [&] {
               for (size_t i = aFirst; i < aEnd; ++i) {
                 if (!mNodes[i]->IsJoined()) return false;
               }
               return true;
             },
             aTimeoutUs) >= 0;
}

bool FaultNetwork::Start(TimeUs aTimeoutUs) {
  CoordinatorOn();
  mTick.StartIn(kTickUs);
  mScheduler.RunFor(kFormUs);
  const size_t direct = mNodes.size() - std::min(mConfig.routerChildren, mNodes.size());
  if (mConfig.routerChildren == 0) return JoinNodes(0, mNodes.size(), aTimeoutUs);
  RouterOn();
  if (RunUntil([this] { return mRouter->IsReady(); }, aTimeoutUs) < 0 || !JoinNodes(0, direct, aTimeoutUs)) {
    return false;
  }
  IgnoreError(mCoordinator->Nlme().PermitJoining(0));
  return JoinNodes(direct, mNodes.size(), aTimeoutUs);
}

void FaultNetwork::RouterOff() { mRouter.reset(); }

void FaultNetwork::RouterOn() {
  sim::RouterDeviceConfig config;
  config.ieeeAddress = kRouterIeee;
  config.streamId = 900 + 1000 * mRouterBoots++;
  config.channelMask = 1u << mConfig.channel;
  if (!mConfig.secure) config.security = sim::NodeSecurityMode::kNone;
  config.frameCounterStore = &mRouterFlash;
  mRouter = std::make_unique<sim::RouterDevice>(mScheduler, mMedium, kRouterPosition, config);
  IgnoreError(mRouter->Join());
}

void FaultNetwork::NodeOff(size_t aIndex) { mNodes[aIndex].reset(); }

void FaultNetwork::NodeOn(size_t aIndex) {
  sim::NodeDeviceConfig config;
  config.ieeeAddress = NodeIeee(aIndex);
  // A fresh random stream per boot: a rebooted node does not replay its
  // first life's backoffs.
  config.streamId = static_cast<uint32_t>(100 + 10 * aIndex + 1000 * mNodeBoots[aIndex]++);
  config.channelMask = 1u << mConfig.channel;
  config.app.rateHz = mConfig.rateHz;
  if (!mConfig.secure) config.security = sim::NodeSecurityMode::kNone;
  config.frameCounterStore = &mNodeFlash[aIndex];
  mNodes[aIndex] = std::make_unique<sim::NodeDevice>(mScheduler, mMedium, mPositions[aIndex], mTruth, config);
  IgnoreError(mNodes[aIndex]->Join());
}

void FaultNetwork::CoordinatorOff() {
  // Its NV: the network it formed (a restart restores it, no new formation).
  if (mCoordinator != nullptr && mCoordinator->App().IsFormed()) mSavedNetwork = mCoordinator->App().Network();
  mCoordinator.reset();
  mCoordinatorRadio.reset();
}

void FaultNetwork::CoordinatorOn() {
  mCoordinatorRadio = std::make_unique<phy::SimRadio>(mMedium, phy::Position{0.0, 0.0, 0.0});
  // The same random streams at every boot: the PAN ID it picks and the
  // rest of its network parameters come out as in its first life, as if
  // kept in flash (a coordinator that came back on another PAN would lose
  // its nodes until they scan for it).
  coordinator::CoordinatorDeviceSecurity security;
  security.hasNetworkKey = true;
  std::copy(std::begin(mNetworkKey), std::end(mNetworkKey), security.networkKey);
  security.frameCounterStore = &mFlash;
  security.enabled = mConfig.secure;
  mCoordinator = std::make_unique<coordinator::CoordinatorDevice>(
      mScheduler, *mCoordinatorRadio, mScheduler.CreateRng(1), mScheduler.CreateRng(2),
      kCoordinatorIeee, mSink, security);
  for (size_t i = 0; mConfig.secure && i < mNodes.size(); ++i) {
    uint8_t code[coordinator::kInstallCodeLength];
    sim::MakeSimulatedInstallCode(NodeIeee(i), code);
    IgnoreError(mCoordinator->App().CommissionNode(NodeIeee(i), ByteView(code, sizeof(code))));
  }
  if (mConfig.secure && mConfig.routerChildren > 0) {
    uint8_t code[coordinator::kInstallCodeLength];
    sim::MakeSimulatedInstallCode(kRouterIeee, code);
    IgnoreError(mCoordinator->App().CommissionNode(kRouterIeee, ByteView(code, sizeof(code))));
  }
  coordinator::CoordinatorConfig config;
  config.nlme.channelMask = 1u << mConfig.channel;
  if (mSavedNetwork.panId != 0xffff) {
    IgnoreError(mCoordinator->App().Restore(config, mSavedNetwork));
  } else {
    IgnoreError(mCoordinator->App().Start(config));
  }
}

bool FaultNetwork::AllJoined() const {
  for (const auto& node : mNodes) {
    if (node == nullptr || !node->IsJoined()) return false;
  }
  return true;
}

uint32_t FaultNetwork::CoordinatorFramesFrom(size_t aIndex) {
  uint32_t frames = 0;
  if (mCoordinator == nullptr) return 0;
  for (const coordinator::NodeRecord& record : mCoordinator->App().Nodes()) {
    if (record.inUse && record.ieeeAddress == NodeIeee(aIndex)) frames += record.framesReceived;
  }
  return frames;
}

std::string FaultNetwork::JoinReport() const {
  std::string out;
  char text[96];
  for (size_t i = 0; i < mNodes.size(); ++i) {
    const sim::NodeDevice* node = mNodes[i].get();
    if (node == nullptr) {
      std::snprintf(text, sizeof(text), "node %zu: off", i + 1);
    } else if (node->IsJoined()) {
      std::snprintf(text, sizeof(text), "node %zu: joined 0x%04x", i + 1, node->ShortAddress());
    } else {
      std::snprintf(text, sizeof(text), "node %zu: not joined (%u failed attempts)", i + 1, node->JoinFailures());
    }
    out += (out.empty() ? "" : ", ") + std::string(text);
  }
  if (mConfig.routerChildren > 0) {
    if (mRouter == nullptr) {
      std::snprintf(text, sizeof(text), "router: off");
    } else {
      std::snprintf(text, sizeof(text), "router: %s 0x%04x (%u failed attempts)",
                    mRouter->IsReady() ? "ready" : mRouter->IsJoined() ? "joined, no key" : "not joined",
                    mRouter->ShortAddress(), mRouter->JoinFailures());
    }
    out += ", " + std::string(text);
  }
  return out;
}

void FaultNetwork::HandleTick() {
  for (size_t i = 0; i < mNodes.size(); ++i) {
    if (mNodes[i] != nullptr && mNodes[i]->IsJoined()) mLastShort[i] = mNodes[i]->ShortAddress();
  }
  if (!mSink.pending.empty()) {
    mDecoder->Feed(mScheduler.Now(), ByteView(mSink.pending.data(), mSink.pending.size()));
    mSink.pending.clear();
  }
  mTick.StartIn(kTickUs);
}

int FaultNetwork::NodeIndexOf(uint16_t aShortAddress, uint64_t aIeee) const {
  for (size_t i = 0; i < mNodes.size(); ++i) {
    if (aIeee != 0 ? aIeee == NodeIeee(i) : mLastShort[i] == aShortAddress) return static_cast<int>(i);
  }
  return -1;
}

void FaultNetwork::HandleEvent(const host::Event& aEvent) {
  const auto* sample = std::get_if<host::OrientationSample>(&aEvent);
  if (sample == nullptr) return;
  const int index = NodeIndexOf(sample->header.shortAddress, sample->header.ieeeAddress);
  if (index < 0) {
    ++mUnattributed;
    return;
  }
  const bool lost = (sample->header.flags & host::kSampleLost) != 0;
  ++(lost ? mLost : mReceived)[static_cast<size_t>(index)];
  if (mConfig.keepSamples) {
    mSamples[static_cast<size_t>(index)].push_back(
        {sample->header.sampleIndex, sample->header.networkTimeUs, sample->header.hostTimeUs, lost});
  }
}

}  // namespace bsn::faults
