// A node's admission to the coordinator's BSN schedule over the air
// (docs/app-profile.md, "Stream admission"): once the node is joined,
// holds its key, its clock follows the beacons and it has a sample, it
// sends a StreamRequest (rate, batch size model, network time of sample
// index 0) in the CAP, again every kRequestIntervalUs until a
// StreamResponse comes. Admitted: the SlotStreamLink streams in the
// stream's slots. Refused: nothing goes in slots, and NodeStatus carries
// the refusal (slot_stream), sent at once, so the host sees why.
// Portable core: no heap.
#pragma once

#include <cstdint>

#include "bsn/app/messages.hpp"
#include "bsn/node/app/node_app.hpp"
#include "bsn/node/app/node_interfaces.hpp"
#include "bsn/node/app/slot_stream_link.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::node {

// The batch size model a node states: header + first + (n - 1) * sample
// octets for n samples (docs/streaming.md, "Airtime per sample": the
// typical slot form 6 + 6 + 4(n - 1)).
struct SlotStreamModel {
  uint8_t headerOctets = 6;
  uint8_t firstSampleOctets = 6;
  uint8_t sampleOctets = 4;
};

// Lower_snake names of the StreamStatus values ("admitted", "superframe_full", ...).
const char* StreamStatusToString(bsn_StreamStatus aStatus);

struct SlotStreamClientCounters {
  uint32_t requests = 0;       // StreamRequests handed to the uplink
  uint32_t responses = 0;      // StreamResponses taken
  uint32_t malformed = 0;      // undecodable StreamResponses (dropped)
};

class SlotStreamClient final : public StreamResponseObserver {
 public:
  // An unanswered request is sent again (request and answer take one or
  // two CAPs, 61.44 ms apart at BO 2); the coordinator answers a repeated
  // request with the same stream.
  static constexpr TimeUs kRequestIntervalUs = 250000;

  SlotStreamClient(Scheduler& aScheduler, Uplink& aUplink, SlotStreamLink& aLink, NodeApp& aApp);
  SlotStreamClient(const SlotStreamClient&) = delete;
  SlotStreamClient& operator=(const SlotStreamClient&) = delete;

  void SetModel(const SlotStreamModel& aModel) { mModel = aModel; }
  // Joined with its key as aShortAddress in aPanId: ask for a stream (the
  // first request as soon as the clock and a sample allow).
  void Start(uint16_t aPanId, uint16_t aShortAddress);
  // Left the network: no stream any more.
  void Stop();

  bsn_StreamStatus Status() const { return mStatus; }
  const bsn_StreamResponse& LastResponse() const { return mResponse; }
  const SlotStreamClientCounters& Counters() const { return mCounters; }

  // StreamResponseObserver.
  void HandleStreamResponse(ByteView aPayload) override;

 private:
  static constexpr TimeUs kReadyPollUs = 20000;  // waiting for the clock or a first sample

  void HandleTimer();

  Scheduler& mScheduler;
  Uplink& mUplink;
  SlotStreamLink& mLink;
  NodeApp& mApp;
  SlotStreamModel mModel;
  Timer mTimer;
  bool mAsking = false;
  uint16_t mPanId = 0xffff;
  uint16_t mShortAddress = 0xffff;
  bsn_StreamStatus mStatus = bsn_StreamStatus_STREAM_STATUS_NONE;
  bsn_StreamResponse mResponse = bsn_StreamResponse_init_default;
  SlotStreamClientCounters mCounters;
};

}  // namespace bsn::node
