// SlotStreamClient: StreamRequest out, StreamResponse in.
#include "bsn/node/app/slot_stream_client.hpp"

namespace bsn::node {

const char* StreamStatusToString(bsn_StreamStatus aStatus) {
  switch (aStatus) {
    case bsn_StreamStatus_STREAM_STATUS_NONE: return "none";
    case bsn_StreamStatus_STREAM_STATUS_ADMITTED: return "admitted";
    case bsn_StreamStatus_STREAM_STATUS_INVALID_REQUEST: return "invalid_request";
    case bsn_StreamStatus_STREAM_STATUS_FRAME_TOO_LONG: return "frame_too_long";
    case bsn_StreamStatus_STREAM_STATUS_SUPERFRAME_FULL: return "superframe_full";
    case bsn_StreamStatus_STREAM_STATUS_BEACON_PAYLOAD_FULL: return "beacon_payload_full";
    case bsn_StreamStatus_STREAM_STATUS_TABLE_FULL: return "table_full";
    case bsn_StreamStatus_STREAM_STATUS_NO_SCHEDULE: return "no_schedule";
  }
  return "unknown";
}

SlotStreamClient::SlotStreamClient(Scheduler& aScheduler, Uplink& aUplink, SlotStreamLink& aLink, NodeApp& aApp)
    : mScheduler(aScheduler),
      mUplink(aUplink),
      mLink(aLink),
      mApp(aApp),
      mTimer(aScheduler, &Timer::Member<SlotStreamClient, &SlotStreamClient::HandleTimer>, this) {}

void SlotStreamClient::Start(uint16_t aPanId, uint16_t aShortAddress) {
  mPanId = aPanId;
  mShortAddress = aShortAddress;
  mLink.StopStream();  // A rejoin: the coordinator released the old stream.
  mStatus = bsn_StreamStatus_STREAM_STATUS_NONE;
  mApp.SetSlotStreamStatus(mStatus, false);
  mAsking = true;
  mTimer.StartIn(0);
}

void SlotStreamClient::Stop() {
  mAsking = false;
  mTimer.Stop();
  mLink.StopStream();
  mStatus = bsn_StreamStatus_STREAM_STATUS_NONE;
  mApp.SetSlotStreamStatus(mStatus, false);
}

void SlotStreamClient::HandleTimer() {
  if (!mAsking) return;
  bsn_StreamRequest request = bsn_StreamRequest_init_default;
  if (!mLink.IsClockSynchronised() || !mApp.IsStarted() ||
      !mLink.Source().Sample0TimeUs(request.sample0_time_us)) {
    mTimer.StartIn(kReadyPollUs);
    return;
  }
  request.rate_hz = mApp.GetRateHz();
  request.header_octets = mModel.headerOctets;
  request.first_sample_octets = mModel.firstSampleOctets;
  request.sample_octets = mModel.sampleOctets;
  uint8_t payload[bsn_StreamRequest_size] = {};
  size_t length = 0;
  if (app::WriteMessage(request, MutableByteView(payload, sizeof(payload)), length) == Error::kNone &&
      mUplink.Send(app::ClusterId::kStreamRequest, ByteView(payload, length)) == Error::kNone) {
    ++mCounters.requests;
  }
  mTimer.StartIn(kRequestIntervalUs);
}

void SlotStreamClient::HandleStreamResponse(ByteView aPayload) {
  bsn_StreamResponse response = bsn_StreamResponse_init_default;
  if (app::ParseMessage(aPayload, response) != Error::kNone) {
    ++mCounters.malformed;
    return;
  }
  if (!mAsking) return;  // Late answer to a request of an earlier membership.
  ++mCounters.responses;
  mAsking = false;
  mTimer.Stop();
  mResponse = response;
  mStatus = response.status;
  if (mStatus == bsn_StreamStatus_STREAM_STATUS_ADMITTED) {
    mac::BsnDeviceConfig device;
    device.panId = mPanId;
    device.shortAddress = mShortAddress;
    device.stream = static_cast<uint8_t>(response.stream);
    mLink.StartStream(device, mApp.GetSamplePeriodUs());
  }
  mApp.SetSlotStreamStatus(mStatus, mStatus != bsn_StreamStatus_STREAM_STATUS_ADMITTED);
}

}  // namespace bsn::node
