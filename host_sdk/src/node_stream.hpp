// Internal: one node's stream state inside the decoder: counters unwrapped
// to sample indices, 32-bit sample times restored, statistics, the optional
// reference frame, and the conversion of batches into sample events.
#pragma once

#include <optional>

#include "bsn/app/messages.hpp"
#include "bsn/host/clock_mapper.hpp"
#include "bsn/host/decoder.hpp"
#include "bsn/host/reference_frame.hpp"

namespace bsn::host::detail {

// Datasheet scales for a RawBatch without SensorConfig (seed Tabela 4).
inline constexpr double kStandardGravityMps2 = 9.80665;
inline constexpr double kAdxl345ScaleMps2 = 0.0039 * kStandardGravityMps2;  // ADXL345 full resolution: 3.9 mg/LSB
inline constexpr double kItg3200ScaleRadps = (3.14159265358979323846 / 180.0) / 14.375;  // ITG-3200: 14.375 LSB/(deg/s)
inline constexpr double kHmc5883lScaleUt = 100.0 / 230.0;  // HMC5883L at +/-8.1 Ga: 230 LSB/Ga, 1 Ga = 100 uT

class NodeStream {
 public:
  NodeStream(uint16_t aShortAddress, const DecoderSettings& aSettings);

  void OnFrame(const bsn_NodeFrame& aFrame);
  void OnOrientation(const bsn_NodeFrame& aFrame, const bsn_OrientationBatch& aBatch, int64_t aHostTimeUs,
                     const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters);
  void OnOrientationDelta(const bsn_NodeFrame& aFrame, const bsn_OrientationDeltaBatch& aBatch,
                          const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters);
  void OnRaw(const bsn_NodeFrame& aFrame, const bsn_RawBatch& aBatch, const ClockMapper& aClock,
             const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters);
  void OnStatus(const NodeStatusUpdate& aStatus);
  void OnInfo(const NodeInfoUpdate& aInfo);
  void OnCalibration(const CalibrationUpdate& aCalibration) { mCalibrationPhase = aCalibration.phase; }
  void StartReferenceFrame(size_t aSamples) { mReference.emplace(aSamples); }

  NodeSummary Summary() const;
  uint64_t IeeeAddress() const { return mIeeeAddress; }
  void OnIdentity(uint64_t aIeeeAddress) { mIeeeAddress = aIeeeAddress; }
  // The node's stream moved to another short address (a rejoin or a
  // reassignment): its tracking continues under the new one.
  void SetShortAddress(uint16_t aShortAddress) { mShortAddress = aShortAddress; }

 private:
  // What both orientation batch messages say about their samples.
  struct BatchHeader {
    uint32_t firstSampleIndex;
    uint32_t samplePeriodUs;
    uint32_t firstSampleTimeUs;
    uint32_t flags;  // kSample* flags of the batch
    size_t count;
  };
  // Turns a batch into sample events; aRead(i, quaternion) reads sample i
  // as a unit quaternion (false: skip it).
  template <typename ReadSample>
  void EmitOrientation(const bsn_NodeFrame& aFrame, const BatchHeader& aHeader, const ClockMapper& aClock,
                       const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters, ReadSample&& aRead);

  // The 64-bit network time of a 32-bit sample time: the value nearest
  // before the frame's rx time with the same low 32 bits.
  static int64_t RestoreTime(uint32_t aLow, uint64_t aRxTimeUs);
  SampleHeader MakeHeader(uint64_t aIndex, int64_t aNetworkUs, uint32_t aFlags, const ClockMapper& aClock) const;
  template <typename SampleT>
  void EmitLostSlots(const LossTracker::Outcome& aOutcome, int64_t aTimeUs, uint32_t aPeriodUs,
                     const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters,
                     bool aAfter);
  template <typename SampleT>
  void EmitLostSlotsAfter(const LossTracker::Outcome& aOutcome, int64_t aTimeUs, uint32_t aPeriodUs,
                          const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters);

  uint16_t mShortAddress;
  uint64_t mIeeeAddress = 0;
  const DecoderSettings& mSettings;
  NodeStatsCollector mOrientationStats;
  NodeStatsCollector mRawStats;
  std::optional<ReferenceFrame> mReference;
  // Holds an OrientationSample only: every decoded orientation sample is
  // written into it and handed to the sink by reference.
  Event mOrientationEvent{std::in_place_type<OrientationSample>};
  std::string mLabel;
  bool mHasStatus = false;
  uint32_t mBatteryMv = 0;
  uint32_t mStreamRateHz = 0;
  int mCalibrationPhase = -1;
};

}  // namespace bsn::host::detail
