// The node application on the whole stack: a MARG node (SimRadio, MAC,
// NWK, APS, NLME, ApsUplink, MacPollHook, MacLinkStatus, NodeApp) joins a
// CoordinatorDevice over the simulated medium, starts on the join and
// streams; the coordinator's host link is decoded with app_profile's
// deframer. With the receiver off when idle, a command from the host
// reaches the node through the parent's indirect queue on a poll.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "bsn/coordinator/coordinator_device.hpp"
#include "bsn/node/app/aps_uplink.hpp"
#include "bsn/node/app/mac_link_status.hpp"
#include "bsn/node/app/mac_poll_hook.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/phy/medium.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "node_app_fixture.hpp"

namespace bsn::node::test {
namespace {

constexpr uint8_t kChannel = 15;
constexpr uint32_t kChannelMask = 1u << kChannel;

struct CaptureSink final : coordinator::HostLinkSink {
  std::vector<uint8_t> bytes;
  size_t Write(ByteView aBytes) override {
    bytes.insert(bytes.end(), aBytes.data, aBytes.data + aBytes.size);
    return aBytes.size;
  }
};

// One sensor node as the firmware would assemble it.
class NodeDevice final : public nwk::NlmeObserver {
 public:
  NodeDevice(VirtualScheduler& aScheduler, phy::Medium& aMedium, const TruthProvider& aTruth, bool aRxOnWhenIdle)
      : mRadio(aMedium, phy::Position{1.5, 0.5, 0}),
        mMac(aScheduler, mRadio, aScheduler.CreateRng(100), 0x00124b0000a00001ULL, mAdapter),
        mNwkRng(aScheduler.CreateRng(101)),
        mNwk(aScheduler, mAdapter, mNwkRng),
        mAps(aScheduler, mNwk, mUplink),
        mNlme(aScheduler, mAdapter, mNwk, mNwkRng, *this),
        mSensors(aTruth, 102),
        mBoard(aScheduler),
        mPoll(mMac),
        mLink(mMac.Counters()),
        mApp(aScheduler, mSensors, mUplink, mClock, mBoard, &mLink, &mPoll),
        mRxOnWhenIdle(aRxOnWhenIdle) {
    mNwk.SetDataObserver(&mAps);
    mAdapter.Bind(mMac, mNlme, mNwk, nullptr);
    mUplink.Attach(mAps);
    mUplink.SetApplication(mApp);
    mPoll.SetRxOnWhenIdle(aRxOnWhenIdle);
    NodeAppSettings settings;
    settings.rxOffWhenIdle = !aRxOnWhenIdle;
    settings.label = "shank_l";
    settings.ieeeAddress = 0x00124b0000a00001ULL;
    EXPECT_EQ(mApp.SetSettings(settings), Error::kNone);
  }

  Error Join() {
    nwk::NlmeConfig config;
    config.role = nwk::DeviceType::kEndDevice;
    config.channelMask = kChannelMask;
    config.rxOnWhenIdle = mRxOnWhenIdle;
    return mNlme.Join(config);
  }

  // nwk::NlmeObserver: the application runs while joined.
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error aStatus, uint16_t aShortAddress, bool) override {
    if (aStatus != Error::kNone) return;
    mShortAddress = aShortAddress;
    mPoll.SetParent(mNlme.ParentAddress());
    mLink.SetParent(mNlme.ParentAddress());
    mApp.Start();
  }
  void HandleLeft(bool) override { mApp.Stop(); }
  void HandleChildJoined(uint16_t, uint64_t) override {}
  void HandleChildLeft(uint16_t) override {}

  phy::SimRadio mRadio;
  coordinator::MacNwkAdapter mAdapter;
  mac::Mac mMac;
  Rng mNwkRng;
  nwk::NwkDataService mNwk;
  ApsUplink mUplink;
  nwk::ApsDataService mAps;
  nwk::Nlme mNlme;
  SimulatedSensorSource mSensors;
  LocalNetworkClock mClock;
  FakeBoard mBoard;
  MacPollHook mPoll;
  MacLinkStatus mLink;
  NodeApp mApp;
  bool mRxOnWhenIdle;
  uint16_t mShortAddress = 0xffff;
};

class NodeDeviceTest : public ::testing::TestWithParam<bool> {
 protected:
  NodeDeviceTest()
      : mScheduler(21),
        mMedium(mScheduler, 21),
        mTruth(StaticAttitude),
        mCoordinatorRadio(mMedium, phy::Position{0, 0, 0}),
        mCoordinator(mScheduler, mCoordinatorRadio, mScheduler.CreateRng(1), mScheduler.CreateRng(2),
                     0x00124b0000c00001ULL, mSink,
                     // The node here has no MAC security (this tests the application
                     // stack); secured nodes: tests/security_attacks.
                     coordinator::CoordinatorDeviceSecurity{false}),
        mNode(std::make_unique<NodeDevice>(mScheduler, mMedium, mTruth, GetParam())) {
    mMedium.SetLinkPathLoss(mCoordinatorRadio.NodeId(), mNode->mRadio.NodeId(), 60.0);
  }

  void FormAndJoin() {
    coordinator::CoordinatorConfig config;
    config.nlme.channelMask = kChannelMask;
    ASSERT_EQ(mCoordinator.App().Start(config), Error::kNone);
    mScheduler.RunFor(2 * kSecond);
    ASSERT_TRUE(mCoordinator.App().IsFormed());
    ASSERT_EQ(mNode->Join(), Error::kNone);
    mScheduler.RunFor(3 * kSecond);
    ASSERT_TRUE(mNode->mApp.IsStarted());
  }

  // The node's messages as the host receives them, by cluster.
  std::vector<bsn_NodeFrame> NodeFrames(size_t aFrom = 0) {
    std::vector<bsn_NodeFrame> out;
    std::vector<uint8_t> buffer(app::kHostLinkMaxEncodedLength);
    app::HostLinkDeframer deframer(MutableByteView(buffer.data(), buffer.size()));
    deframer.Feed(ByteView(mSink.bytes.data() + aFrom, mSink.bytes.size() - aFrom),
                  [&](const app::HostLinkRecord& aRecord) {
                    if (aRecord.type != static_cast<uint8_t>(app::RecordType::kNodeFrame)) return;
                    bsn_NodeFrame frame = bsn_NodeFrame_init_default;
                    if (app::ParseMessage(aRecord.body, frame) == Error::kNone) out.push_back(frame);
                  });
    return out;
  }
  template <typename T>
  static std::vector<T> Messages(const std::vector<bsn_NodeFrame>& aFrames) {
    std::vector<T> out;
    for (const bsn_NodeFrame& frame : aFrames) {
      if (frame.cluster_id != static_cast<uint16_t>(app::MessageTraits<T>::kCluster)) continue;
      T message{};
      EXPECT_EQ(app::ParseMessage(ByteView(frame.payload.bytes, frame.payload.size), message), Error::kNone);
      out.push_back(message);
    }
    return out;
  }

  VirtualScheduler mScheduler;
  phy::Medium mMedium;
  ScriptedTruth mTruth;
  CaptureSink mSink;
  phy::SimRadio mCoordinatorRadio;
  coordinator::CoordinatorDevice mCoordinator;
  std::unique_ptr<NodeDevice> mNode;
};

TEST_P(NodeDeviceTest, JoinsStreamsAndReportsThroughTheCoordinator) {
  FormAndJoin();
  mScheduler.RunFor(6 * kSecond);
  const auto frames = NodeFrames();
  for (const bsn_NodeFrame& frame : frames) {
    EXPECT_EQ(frame.short_address, mNode->mShortAddress);
  }
  const auto infos = Messages<bsn_NodeInfo>(frames);
  ASSERT_EQ(infos.size(), 1u);
  EXPECT_STREQ(infos[0].label, "shank_l");
  const auto batches = Messages<bsn_OrientationBatch>(frames);
  ASSERT_GE(batches.size(), 55u);  // 10 per second for over 5.5 s
  // Over the air with MAC ACKs and retries: no batch lost or duplicated.
  for (size_t i = 1; i < batches.size(); ++i) {
    EXPECT_EQ(batches[i].first_sample_index, batches[i - 1].first_sample_index + 10);
  }
  const auto statuses = Messages<bsn_NodeStatus>(frames);
  ASSERT_GE(statuses.size(), 1u);
  ASSERT_TRUE(statuses.back().has_mac);
  EXPECT_GT(statuses.back().mac.frames_sent, 50u);  // the MAC's own count
  EXPECT_EQ(statuses.back().parent_short_address, 0x0000u);
  EXPECT_GE(Messages<bsn_CalibrationState>(frames).size(), 1u);
}

TEST_P(NodeDeviceTest, HostCommandReachesTheNodeAndIsAnswered) {
  FormAndJoin();
  mScheduler.RunFor(kSecond);
  const size_t before = mSink.bytes.size();
  bsn_HostCommand command = bsn_HostCommand_init_default;
  command.sequence = 4242;
  command.which_action = bsn_HostCommand_forward_command_tag;
  command.action.forward_command.short_address = mNode->mShortAddress;
  command.action.forward_command.has_command = true;
  command.action.forward_command.command.sequence = 77;
  command.action.forward_command.command.which_action = bsn_Command_set_rate_tag;
  command.action.forward_command.command.action.set_rate.rate_hz = 50;
  app::HostLinkFramer framer;
  std::vector<uint8_t> scratch(app::kMaxRecordLength);
  std::vector<uint8_t> bytes(app::CalculateHostLinkFrameMaxLength(app::kMaxRecordLength));
  size_t length = 0;
  ASSERT_EQ(app::WriteHostLinkRecord(framer, command, MutableByteView(scratch.data(), scratch.size()),
                                     MutableByteView(bytes.data(), bytes.size()), length),
            Error::kNone);
  mCoordinator.App().FeedHostBytes(ByteView(bytes.data(), length));
  mScheduler.RunFor(2 * kSecond);

  EXPECT_EQ(mNode->mApp.GetRateHz(), 50);
  const auto frames = NodeFrames(before);
  const auto responses = Messages<bsn_CommandResponse>(frames);
  ASSERT_EQ(responses.size(), 1u);
  EXPECT_EQ(responses[0].sequence, 77u);
  EXPECT_EQ(responses[0].type, bsn_CommandType_COMMAND_TYPE_SET_RATE);
  EXPECT_EQ(responses[0].status, bsn_CommandStatus_COMMAND_STATUS_OK);
  const auto batches = Messages<bsn_OrientationBatch>(frames);
  ASSERT_FALSE(batches.empty());
  EXPECT_EQ(batches.back().sample_period_us, 20000u);
  if (!GetParam()) {
    EXPECT_GT(mNode->mApp.GetCounters().polls, 10u);  // rx off: the command came on a poll
  }
}

INSTANTIATE_TEST_SUITE_P(RxOnAndRxOffWhenIdle, NodeDeviceTest, ::testing::Values(true, false));

}  // namespace
}  // namespace bsn::node::test
