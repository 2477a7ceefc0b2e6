// One node's stream: batches into sample events with explicit gaps.
#include "node_stream.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/samples.hpp"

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
  aSample.dcm.fill(kNaN);
  aSample.euler = EulerAngles{kNaN, kNaN, kNaN};
}

void MakeLost(RawSample& aSample) {
  aSample.accelMps2.fill(kNaN);
  aSample.gyroRadps.fill(kNaN);
  aSample.magUt.fill(kNaN);
}

// The batch's sample aIndex as a DCM, whatever the representation.
bool ReadDcm(const bsn_OrientationBatch& aBatch, size_t aIndex, Dcm& aDcm, Quaternion& aQuaternion, bool& aHaveQ) {
  aHaveQ = false;
  switch (aBatch.representation) {
    case bsn_Representation_REPRESENTATION_QUATERNION: {
      app::Quaternion q;
      if (app::GetQuaternion(aBatch, aIndex, q) != Error::kNone) return false;
      aQuaternion = NormaliseQuaternion(Quaternion{q.w, q.x, q.y, q.z});
      aHaveQ = true;
      aDcm = UnitQuaternionToDcm(aQuaternion);
      return true;
    }
    case bsn_Representation_REPRESENTATION_DCM: {
      app::Dcm d;
      if (app::GetDcm(aBatch, aIndex, d) != Error::kNone) return false;
      for (size_t i = 0; i < 9; ++i) aDcm[i] = d.m[i / 3][i % 3];
      aDcm = Orthonormalise(aDcm);  // the scaled elements are rounded
      return true;
    }
    case bsn_Representation_REPRESENTATION_EULER: {
      app::EulerAngles e;
      if (app::GetEuler(aBatch, aIndex, e) != Error::kNone) return false;
      aDcm = EulerToDcm(EulerAngles{e.roll, e.pitch, e.yaw});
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

SampleHeader NodeStream::MakeHeader(uint64_t aIndex, int64_t aNetworkUs, uint32_t aFlags,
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
                  [&](size_t aIndex, Dcm& aDcm, Quaternion& aQuaternion, bool& aHaveQ) {
                    return ReadDcm(aBatch, aIndex, aDcm, aQuaternion, aHaveQ);
                  });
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
                  [&](size_t aIndex, Dcm& aDcm, Quaternion& aQuaternion, bool& aHaveQ) {
                    const app::Quaternion q = app::DeltaSampleToQuaternion(samples[aIndex], aBatch.dropped_component);
                    aQuaternion = NormaliseQuaternion(Quaternion{q.w, q.x, q.y, q.z});
                    aDcm = UnitQuaternionToDcm(aQuaternion);
                    aHaveQ = true;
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
  for (size_t i = 0; i < aHeader.count; ++i) {
    const uint32_t counter = aHeader.firstSampleIndex + static_cast<uint32_t>(i);
    const int64_t sampleTime = firstTime + static_cast<int64_t>(i) * aHeader.samplePeriodUs;
    const LossTracker::Outcome outcome = mOrientationStats.OnSample(counter, sampleTime, rxTime);
    if (outcome.verdict == LossTracker::Verdict::kDuplicate || outcome.verdict == LossTracker::Verdict::kLate) {
      continue;  // counted by the tracker; a duplicate adds no information
    }
    EmitLostSlots<OrientationSample>(outcome, sampleTime, aHeader.samplePeriodUs, aClock, aSink, aCounters, false);
    // Built inside the event: no copy of the sample on the way to the sink.
    Event event(std::in_place_type<OrientationSample>);
    OrientationSample& sample = std::get<OrientationSample>(event);
    uint32_t flags = aHeader.flags | (outcome.verdict == LossTracker::Verdict::kOutOfOrder ? kSampleOutOfOrder : 0);
    bool haveQ = false;
    if (!aRead(i, sample.dcm, sample.quaternion, haveQ)) {
      continue;
    }
    if (mReference) {
      if (!mReference->Ready()) {
        mReference->AddSample(sample.dcm);
      } else {
        sample.dcm = mReference->Apply(sample.dcm);
        haveQ = false;
        flags |= kSampleRelative;
      }
    }
    if (!haveQ) {
      sample.quaternion = DcmToQuaternion(sample.dcm);
    }
    sample.euler = DcmToEuler(sample.dcm);
    sample.header = MakeHeader(outcome.index, sampleTime, flags, aClock);
    ++aCounters.samples;
    aSink(event);
    EmitLostSlots<OrientationSample>(outcome, sampleTime, aHeader.samplePeriodUs, aClock, aSink, aCounters, true);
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
    EmitLostSlots<RawSample>(outcome, sampleTime, aBatch.sample_period_us, aClock, aSink, aCounters, false);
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
    EmitLostSlots<RawSample>(outcome, sampleTime, aBatch.sample_period_us, aClock, aSink, aCounters, true);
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
