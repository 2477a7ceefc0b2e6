// One node's stream: batches into sample events with explicit gaps.
#include "node_stream.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/samples.hpp"
#include "bsn/app/smallest_three.hpp"

namespace bsn::host::detail {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

uint32_t FlagsOf(uint32_t aBatchFlags) {
  uint32_t flags = 0;
  flags |= (aBatchFlags & bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED) ? kSampleCalibrated : 0;
  flags |= (aBatchFlags & bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE) ? kSampleMagDisturbance : 0;
  flags |= (aBatchFlags & bsn_OrientationFlag_ORIENTATION_FLAG_ACCELEROMETER_SATURATED) ? kSampleAccelSaturated : 0;
  return flags;
}

void MakeLost(OrientationSample& aSample) {
  aSample.quaternion = Quaternion{kNaN, kNaN, kNaN, kNaN};
}

void MakeLost(RawSample& aSample) {
  aSample.accelMps2.fill(kNaN);
  aSample.gyroRadps.fill(kNaN);
  aSample.magUt.fill(kNaN);
}

// Smallest-three form restored in double (app::RestoreSmallestThree): the
// result is unit to rounding, so only a sum pushed past 1 needs normalising.
Quaternion ReadSmallestThree(const bsn_OrientationBatch& aBatch, size_t aIndex) {
  constexpr double kInverseScale = 1.0 / app::kQuaternionScale;
  constexpr size_t kSent = 3;  // components per sample
  const uint32_t dropped = (aBatch.dropped_components >> (aIndex * app::kDroppedComponentBits)) & 3u;
  double q[4];
  if (!app::RestoreSmallestThree(&aBatch.samples[aIndex * kSent], dropped, kInverseScale, q)) {
    return NormaliseQuaternion(Quaternion{q[0], q[1], q[2], q[3]});
  }
  return Quaternion{q[0], q[1], q[2], q[3]};
}

// The batch's sample aIndex as a unit quaternion, whatever the
// representation. A DCM or Euler sample goes through its rotation matrix;
// DcmToQuaternion projects the rounded elements onto a rotation first.
bool ReadQuaternion(const bsn_OrientationBatch& aBatch, size_t aIndex, Quaternion& aQuaternion) {
  switch (aBatch.representation) {
    case bsn_Representation_REPRESENTATION_QUATERNION:
      aQuaternion = ReadSmallestThree(aBatch, aIndex);  // aIndex < GetSampleCount(aBatch): the caller's loop
      return true;
    case bsn_Representation_REPRESENTATION_DCM: {
      app::Dcm d;
      if (app::GetDcm(aBatch, aIndex, d) != Error::kNone) return false;
      Dcm dcm{};
      for (size_t i = 0; i < 9; ++i) dcm[i] = d.m[i / 3][i % 3];
      aQuaternion = DcmToQuaternion(dcm);
      return true;
    }
    case bsn_Representation_REPRESENTATION_EULER: {
      app::EulerAngles e;
      if (app::GetEuler(aBatch, aIndex, e) != Error::kNone) return false;
      aQuaternion = DcmToQuaternion(EulerToDcm(EulerAngles{e.roll, e.pitch, e.yaw}));
      return true;
    }
    default:
      return false;
  }
}
}  // namespace

NodeStream::NodeStream(uint16_t aShortAddress, const DecoderSettings& aSettings)
    : mShortAddress(aShortAddress), mSettings(aSettings) {
  char label[16];
  std::snprintf(label, sizeof(label), "node_%04x", aShortAddress);
  mLabel = label;
  if (aSettings.referenceSamples > 0) {
    mReference.emplace(aSettings.referenceSamples);
  }
}

int64_t NodeStream::RestoreTime(uint32_t aLow, uint64_t aRxTimeUs) {
  uint64_t t = (aRxTimeUs & ~uint64_t{0xFFFFFFFF}) | aLow;
  if (t > aRxTimeUs && t >= (uint64_t{1} << 32)) {
    t -= uint64_t{1} << 32;
  }
  return static_cast<int64_t>(t);
}

void NodeStream::OnFrame(const bsn_NodeFrame& aFrame) {
  if (aFrame.ieee_address != 0) {
    mIeeeAddress = aFrame.ieee_address;
  }
}

inline SampleHeader NodeStream::MakeHeader(uint64_t aIndex, int64_t aNetworkUs, uint32_t aFlags,
                                    const ClockMapper& aClock) const {
  SampleHeader header;
  header.shortAddress = mShortAddress;
  header.ieeeAddress = mIeeeAddress;
  header.sampleIndex = aIndex;
  header.networkTimeUs = aNetworkUs;
  header.hostTimeUs = aClock.ToHostUs(aNetworkUs);
  header.flags = aFlags;
  return header;
}

template <typename SampleT>
void NodeStream::EmitLostSlots(const LossTracker::Outcome& aOutcome, int64_t aTimeUs, uint32_t aPeriodUs,
                               const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink,
                               DecoderCounters& aCounters, bool aAfter) {
  if (!mSettings.emitLostSlots || (aAfter ? aOutcome.gapAfter : aOutcome.gap) == 0) {
    return;
  }
  if (aAfter) {
    EmitLostSlotsAfter<SampleT>(aOutcome, aTimeUs, aPeriodUs, aClock, aSink, aCounters);
    return;
  }
  // Only the newest slots of a huge gap are emitted; all are counted.
  const uint64_t before = std::min(aOutcome.gap, mSettings.maxLostSlotsPerGap);
  for (uint64_t k = before; k >= 1; --k) {
    SampleT lost;
    const int64_t slotTime = aTimeUs - static_cast<int64_t>(k) * aPeriodUs;
    lost.header = MakeHeader(aOutcome.index - k, slotTime, kSampleLost, aClock);
    MakeLost(lost);
    ++aCounters.lostSlots;
    aSink(Event(std::move(lost)));
  }
}

// A late sample below the first one seen: the slots up to that first one.
template <typename SampleT>
void NodeStream::EmitLostSlotsAfter(const LossTracker::Outcome& aOutcome, int64_t aTimeUs, uint32_t aPeriodUs,
                                    const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink,
                                    DecoderCounters& aCounters) {
  const uint64_t after = std::min(aOutcome.gapAfter, mSettings.maxLostSlotsPerGap);
  for (uint64_t k = 1; k <= after; ++k) {
    SampleT lost;
    const int64_t slotTime = aTimeUs + static_cast<int64_t>(k) * aPeriodUs;
    lost.header = MakeHeader(aOutcome.index + k, slotTime, kSampleLost, aClock);
    MakeLost(lost);
    ++aCounters.lostSlots;
    aSink(Event(std::move(lost)));
  }
}

void NodeStream::OnOrientation(const bsn_NodeFrame& aFrame, const bsn_OrientationBatch& aBatch, int64_t,
                               const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink,
                               DecoderCounters& aCounters) {
  const BatchHeader header{aBatch.first_sample_index, aBatch.sample_period_us, aBatch.first_sample_time_us,
                           FlagsOf(aBatch.flags), app::GetSampleCount(aBatch)};
  EmitOrientation(aFrame, header, aClock, aSink, aCounters,
                  [&](size_t aIndex, Quaternion& aQuaternion) { return ReadQuaternion(aBatch, aIndex, aQuaternion); });
}

void NodeStream::OnOrientationDelta(const bsn_NodeFrame& aFrame, const bsn_OrientationDeltaBatch& aBatch,
                                    const ClockMapper& aClock, const HostLinkDecoder::Sink& aSink,
                                    DecoderCounters& aCounters) {
  app::DeltaSample samples[app::kMaxDeltaBatchSamples];
  size_t count = 0;
  if (app::ReadDeltaBatch(aBatch, samples, app::kMaxDeltaBatchSamples, count) != Error::kNone) {
    return;  // Parse validated it already.
  }
  const BatchHeader header{aBatch.first_sample_index, aBatch.sample_period_us, aBatch.first_sample_time_us,
                           FlagsOf(aBatch.flags), count};
  EmitOrientation(aFrame, header, aClock, aSink, aCounters,
                  [&](size_t aIndex, Quaternion& aQuaternion) {
                    const app::Quaternion q = app::DeltaSampleToQuaternion(samples[aIndex], aBatch.dropped_component);
                    aQuaternion = NormaliseQuaternion(Quaternion{q.w, q.x, q.y, q.z});
                    return true;
                  });
}

template <typename ReadSample>
void NodeStream::EmitOrientation(const bsn_NodeFrame& aFrame, const BatchHeader& aHeader, const ClockMapper& aClock,
                                 const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters,
                                 ReadSample&& aRead) {
  const int64_t firstTime = RestoreTime(aHeader.firstSampleTimeUs, aFrame.rx_time_us);
  const auto rxTime = static_cast<int64_t>(aFrame.rx_time_us);
  mOrientationStats.OnFrame(rxTime, aFrame.rssi_dbm, aFrame.lqi, firstTime);
  // Sample i as an event with the given index and flags; false if unreadable.
  auto emit = [&](size_t aI, uint64_t aIndex, int64_t aSampleTime, uint32_t aFlags) {
    // Written into the stream's own event: no construction, destruction or
    // copy of a variant per sample on the way to the sink.
    OrientationSample& sample = *std::get_if<OrientationSample>(&mOrientationEvent);
    if (!aRead(aI, sample.quaternion)) {
      return;
    }
    if (mReference) {
      const Dcm srg = UnitQuaternionToDcm(sample.quaternion);
      if (!mReference->Ready()) {
        mReference->AddSample(srg);
      } else {
        sample.quaternion = DcmToQuaternion(mReference->Apply(srg));  // DCM_SRL, seed eq. 4.2
        aFlags |= kSampleRelative;
      }
    }
    sample.header = MakeHeader(aIndex, aSampleTime, aFlags, aClock);
    ++aCounters.samples;
    aSink(mOrientationEvent);
  };
  // The usual batch continues the sequence: no gap, duplicate or reorder to
  // classify sample by sample.
  uint64_t firstIndex = 0;
  if (mOrientationStats.OnInOrderRun(aHeader.firstSampleIndex, aHeader.count, firstTime, aHeader.samplePeriodUs,
                                     rxTime, firstIndex)) {
    for (size_t i = 0; i < aHeader.count; ++i) {
      emit(i, firstIndex + i, firstTime + static_cast<int64_t>(i) * aHeader.samplePeriodUs, aHeader.flags);
    }
    return;
  }
  for (size_t i = 0; i < aHeader.count; ++i) {
    const uint32_t counter = aHeader.firstSampleIndex + static_cast<uint32_t>(i);
    const int64_t sampleTime = firstTime + static_cast<int64_t>(i) * aHeader.samplePeriodUs;
    const LossTracker::Outcome outcome = mOrientationStats.OnSample(counter, sampleTime, rxTime);
    if (outcome.verdict == LossTracker::Verdict::kDuplicate || outcome.verdict == LossTracker::Verdict::kLate) {
      continue;  // counted by the tracker; a duplicate adds no information
    }
    if (outcome.gap != 0) {
      EmitLostSlots<OrientationSample>(outcome, sampleTime, aHeader.samplePeriodUs, aClock, aSink, aCounters, false);
    }
    emit(i, outcome.index, sampleTime,
         aHeader.flags | (outcome.verdict == LossTracker::Verdict::kOutOfOrder ? kSampleOutOfOrder : 0));
    if (outcome.gapAfter != 0) {
      EmitLostSlots<OrientationSample>(outcome, sampleTime, aHeader.samplePeriodUs, aClock, aSink, aCounters, true);
    }
  }
}

void NodeStream::OnRaw(const bsn_NodeFrame& aFrame, const bsn_RawBatch& aBatch, const ClockMapper& aClock,
                       const HostLinkDecoder::Sink& aSink, DecoderCounters& aCounters) {
  const size_t count = app::GetSampleCount(aBatch);
  const int64_t firstTime = RestoreTime(aBatch.first_sample_time_us, aFrame.rx_time_us);
  const auto rxTime = static_cast<int64_t>(aFrame.rx_time_us);
  mRawStats.OnFrame(rxTime, aFrame.rssi_dbm, aFrame.lqi, firstTime);
  bool defaults = !aBatch.has_config || aBatch.config.accel_scale_mps2 == 0.0f ||
                  aBatch.config.gyro_scale_radps == 0.0f || aBatch.config.mag_scale_ut == 0.0f;
  const double accelScale = defaults ? kAdxl345ScaleMps2 : aBatch.config.accel_scale_mps2;
  const double gyroScale = defaults ? kItg3200ScaleRadps : aBatch.config.gyro_scale_radps;
  const double magScale = defaults ? kHmc5883lScaleUt : aBatch.config.mag_scale_ut;
  for (size_t i = 0; i < count; ++i) {
    const uint32_t counter = aBatch.first_sample_index + static_cast<uint32_t>(i);
    const int64_t sampleTime = firstTime + static_cast<int64_t>(i) * aBatch.sample_period_us;
    const LossTracker::Outcome outcome = mRawStats.OnSample(counter, sampleTime, rxTime);
    if (outcome.verdict == LossTracker::Verdict::kDuplicate || outcome.verdict == LossTracker::Verdict::kLate) {
      continue;
    }
    if (outcome.gap != 0) {
      EmitLostSlots<RawSample>(outcome, sampleTime, aBatch.sample_period_us, aClock, aSink, aCounters, false);
    }
    app::RawSample counts;
    if (app::GetRawSample(aBatch, i, counts) != Error::kNone) {
      continue;
    }
    RawSample sample;
    const uint32_t flags = (outcome.verdict == LossTracker::Verdict::kOutOfOrder ? kSampleOutOfOrder : 0) |
                           (defaults ? kSampleDefaultScales : 0);
    sample.header = MakeHeader(outcome.index, sampleTime, flags, aClock);
    for (size_t axis = 0; axis < 3; ++axis) {
      sample.accelMps2[axis] = counts.accel[axis] * accelScale;
      sample.gyroRadps[axis] = counts.gyro[axis] * gyroScale;
      sample.magUt[axis] = counts.mag[axis] * magScale;
      sample.counts[axis] = counts.accel[axis];
      sample.counts[3 + axis] = counts.gyro[axis];
      sample.counts[6 + axis] = counts.mag[axis];
    }
    ++aCounters.samples;
    aSink(Event(std::move(sample)));
    if (outcome.gapAfter != 0) {
      EmitLostSlots<RawSample>(outcome, sampleTime, aBatch.sample_period_us, aClock, aSink, aCounters, true);
    }
  }
}

void NodeStream::OnStatus(const NodeStatusUpdate& aStatus) {
  mHasStatus = true;
  mBatteryMv = aStatus.batteryMv;
  mStreamRateHz = aStatus.streamRateHz;
  mOrientationStats.OnNodeStatus(aStatus.macRetries, aStatus.macNoAckDrops);
  mRawStats.OnNodeStatus(aStatus.macRetries, aStatus.macNoAckDrops);
}

void NodeStream::OnInfo(const NodeInfoUpdate& aInfo) {
  if (!aInfo.label.empty()) {
    mLabel = aInfo.label;
  }
  if (aInfo.header.ieeeAddress != 0) {
    mIeeeAddress = aInfo.header.ieeeAddress;
  }
}

NodeSummary NodeStream::Summary() const {
  NodeSummary summary;
  summary.shortAddress = mShortAddress;
  summary.ieeeAddress = mIeeeAddress;
  summary.label = mLabel;
  summary.orientation = mOrientationStats.Snapshot();
  summary.raw = mRawStats.Snapshot();
  summary.hasStatus = mHasStatus;
  summary.batteryMv = mBatteryMv;
  summary.streamRateHz = mStreamRateHz;
  summary.calibrationPhase = mCalibrationPhase;
  summary.referenceReady = mReference.has_value() && mReference->Ready();
  return summary;
}

}  // namespace bsn::host::detail
