// A simulated BSN node for the coordinator tests, built from the stack
// directly (SimRadio, MAC, the MAC/NWK adapter, NWK, APS, NLME) rather than
// the real node application: it joins, sends BSN-profile APS frames the
// test gives it, answers every Command with a CommandResponse and, when its
// receiver is off when idle, polls its parent periodically.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "bsn/app/messages.hpp"
#include "bsn/app/profile_ids.hpp"
#include "bsn/coordinator/coordinator_config.hpp"
#include "bsn/coordinator/mac_nwk_adapter.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/nwk/aps_data_service.hpp"
#include "bsn/nwk/nlme.hpp"
#include "bsn/nwk/nwk_data_service.hpp"
#include "bsn/phy/sim_radio.hpp"
#include "bsn/stack/virtual_scheduler.hpp"

namespace bsn::coordinator::test {

class TestNode final : public nwk::NlmeObserver, public nwk::ApsObserver {
 public:
  TestNode(VirtualScheduler& aScheduler, phy::Medium& aMedium, const phy::Position& aPosition, uint64_t aStream,
           uint64_t aIeee, bool aRxOnWhenIdle)
      : mScheduler(aScheduler),
        radio(aMedium, aPosition),
        mac(aScheduler, radio, aScheduler.CreateRng(aStream), aIeee, adapter),
        mNwkRng(aScheduler.CreateRng(aStream + 1000)),
        nwk(aScheduler, adapter, mNwkRng),
        aps(aScheduler, nwk, *this),
        nlme(aScheduler, adapter, nwk, mNwkRng, *this),
        mRxOnWhenIdle(aRxOnWhenIdle) {
    nwk.SetDataObserver(&aps);
    adapter.Bind(mac, nlme, nwk, nullptr);
    // macRxOnWhenIdle defaults to FALSE (802.15.4-2006 Table 86); the NLME
    // does not set it, so the device does, as its capability says.
    IgnoreStatus(mac.MlmeSet(mac::PibAttribute::kRxOnWhenIdle, aRxOnWhenIdle ? 1 : 0));
  }

  Error Join(uint32_t aChannelMask) {
    nwk::NlmeConfig config;
    config.role = nwk::DeviceType::kEndDevice;
    config.tree = kBodyNetworkTree;
    config.channelMask = aChannelMask;
    config.rxOnWhenIdle = mRxOnWhenIdle;
    return nlme.Join(config);
  }

  // One APS frame of the BSN profile to the coordinator.
  template <typename T>
  Error Send(const T& aMessage) {
    uint8_t payload[app::kMaxAppPayload];
    size_t length = 0;
    BSN_RETURN_IF_ERROR(app::WriteMessage(aMessage, MutableByteView(payload, sizeof(payload)), length));
    sentPayloads.emplace_back(payload, payload + length);
    return SendRaw(static_cast<uint16_t>(app::MessageTraits<T>::kCluster), ByteView(payload, length));
  }
  Error SendRaw(uint16_t aCluster, ByteView aPayload, uint16_t aProfile = app::kProfileId) {
    nwk::ApsDataRequest request;
    request.dstAddress = nwk::kCoordinatorAddress;
    request.dstEndpoint = app::kCoordinatorEndpoint;
    request.srcEndpoint = app::kNodeEndpoint;
    request.cluster = aCluster;
    request.profile = aProfile;
    request.asdu = aPayload;
    uint8_t handle = 0;
    return aps.Send(request, handle);
  }

  // nwk::NlmeObserver.
  void HandleNetworkFormed(Error) override {}
  void HandleJoined(Error aStatus, uint16_t aShortAddress, bool aRejoin) override {
    joinResults.push_back(aStatus);
    (void)aRejoin;
    if (aStatus != Error::kNone) return;
    shortAddress = aShortAddress;
    if (!mRxOnWhenIdle) mPollTimer.StartIn(pollInterval);
  }
  void HandleLeft(bool) override {}
  void HandleChildJoined(uint16_t, uint64_t) override {}
  void HandleChildLeft(uint16_t) override {}
  // nwk::ApsObserver.
  void HandleApsDataConfirm(uint8_t, Error) override {}
  void HandleApsDataIndication(const nwk::ApsDataIndication& aIndication) override {
    if (aIndication.profile != app::kProfileId) return;
    if (aIndication.cluster != static_cast<uint16_t>(app::ClusterId::kCommand)) {
      otherFrames.push_back({aIndication.cluster, std::vector<uint8_t>(aIndication.asdu.data,
                                                                       aIndication.asdu.data + aIndication.asdu.size)});
      return;
    }
    bsn_Command command = bsn_Command_init_default;
    if (app::ParseMessage(aIndication.asdu, command) != Error::kNone) return;
    commands.push_back(command);
    commandTimes.push_back(mScheduler.Now());
    bsn_CommandResponse response = bsn_CommandResponse_init_default;
    response.sequence = command.sequence;
    response.type = static_cast<bsn_CommandType>(command.which_action);
    response.status = bsn_CommandStatus_COMMAND_STATUS_OK;
    IgnoreError(Send(response));
  }

  VirtualScheduler& mScheduler;
  phy::SimRadio radio;
  MacNwkAdapter adapter;
  mac::Mac mac;
  Rng mNwkRng;
  nwk::NwkDataService nwk;
  nwk::ApsDataService aps;
  nwk::Nlme nlme;
  bool mRxOnWhenIdle;
  TimeUs pollInterval = Milliseconds(250);
  uint16_t shortAddress = 0xffff;
  uint32_t polls = 0;
  std::vector<Error> joinResults;
  std::vector<bsn_Command> commands;
  std::vector<TimeUs> commandTimes;
  std::vector<std::vector<uint8_t>> sentPayloads;
  std::vector<std::pair<uint16_t, std::vector<uint8_t>>> otherFrames;  // BSN clusters other than Command

 private:
  static void IgnoreStatus(mac::Status) {}
  void HandlePollTimer() {
    ++polls;
    IgnoreStatus(mac.MlmePollRequest(mac::MacAddress::Short(nwk::kCoordinatorAddress), mac.Pib().panId));
    mPollTimer.StartIn(pollInterval);
  }
  Timer mPollTimer{mScheduler, &Timer::Member<TestNode, &TestNode::HandlePollTimer>, this};
};

}  // namespace bsn::coordinator::test
