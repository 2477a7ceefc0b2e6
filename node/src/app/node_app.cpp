// NodeApp: lifecycle, sampling, fusion, calibration and batching.
#include "bsn/node/app/node_app.hpp"

#include <cmath>
#include <cstring>

#include "bsn/app/samples.hpp"
#include "bsn/node/fusion/euler.hpp"

namespace bsn::node {

namespace {

constexpr uint32_t kMicrosecondsPerSecond = 1000000;

// Sample period for a rate, rounded to the microsecond the batches carry
// (exact for every divisor of 10^6: 10, 20, 25, 40, 50, 100, 125, 200 Hz).
uint32_t PeriodForRate(uint16_t aRateHz) { return (kMicrosecondsPerSecond + aRateHz / 2u) / aRateHz; }

bool IsValidRate(uint32_t aRateHz) { return aRateHz >= app::kMinRateHz && aRateHz <= app::kMaxRateHz; }

Eigen::Vector3f ToSi(const AxisCounts& aCounts, float aScale) {
  return Eigen::Vector3f(aCounts.x * aScale, aCounts.y * aScale, aCounts.z * aScale);
}

}  // namespace

NodeApp::NodeApp(Scheduler& aScheduler, SensorSource& aSensors, Uplink& aUplink, const NetworkClock& aClock,
                 NodeBoard& aBoard, const LinkStatus* aLinkStatus, PollHook* aPollHook)
    : mScheduler(aScheduler),
      mSensors(aSensors),
      mUplink(aUplink),
      mClock(aClock),
      mBoard(aBoard),
      mLinkStatus(aLinkStatus),
      mPollHook(aPollHook),
      mBootTime(aScheduler.Now()),
      mSampleTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandleSampleTimer>, this),
      mStatusTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandleStatusTimer>, this),
      mCalibrationTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandleCalibrationTimer>, this),
      mPollTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandlePollTimer>, this),
      mLedTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandleLedTimer>, this),
      mRebootTimer(aScheduler, &Timer::Member<NodeApp, &NodeApp::HandleRebootTimer>, this) {
  mSamplePeriodUs = PeriodForRate(mSettings.rateHz);
}

Error NodeApp::SetSettings(const NodeAppSettings& aSettings) {
  if (mStarted) {
    return Error::kInvalidState;
  }
  const int32_t mode = app::EnumValue(aSettings.streamMode);
  const int32_t representation = app::EnumValue(aSettings.representation);
  if (!IsValidRate(aSettings.rateHz) || mode < _bsn_StreamMode_MIN || mode > _bsn_StreamMode_MAX ||
      app::MaxOrientationSamples(representation) == 0 || aSettings.rawBatchSamples > app::kMaxRawSamples ||
      aSettings.orientationBatchSamples > app::MaxOrientationSamples(representation) ||
      (aSettings.rxOffWhenIdle && mPollHook == nullptr) || aSettings.pollIntervalUs <= 0 ||
      aSettings.statusIntervalUs <= 0 || aSettings.calibrationIntervalUs <= 0) {
    return Error::kInvalidArgs;
  }
  mSettings = aSettings;
  SetLabel(aSettings.label);
  mSettings.label = mLabel;
  mSamplePeriodUs = PeriodForRate(mSettings.rateHz);
  return Error::kNone;
}

void NodeApp::Start() {
  if (mStarted) {
    return;
  }
  mStarted = true;
  mStreaming = mSettings.streamOnStart;
  ResetBatches();
  IgnoreError(mSensors.SetSampleRate(mSettings.rateHz));
  mFilters.SetSampleRate(mSettings.rateHz);
  if (mPollHook != nullptr) {
    mPollHook->SetRxOnWhenIdle(!mSettings.rxOffWhenIdle);
  }
  IgnoreError(SendNodeInfo());
  mReportedPhase = GetCalibrationPhase();
  IgnoreError(SendCalibrationState());
  mStatusTimer.StartIn(mSettings.statusIntervalUs);
  mCalibrationTimer.StartIn(mSettings.calibrationIntervalUs);
  if (mSettings.rxOffWhenIdle) {
    mPollTimer.StartIn(mSettings.pollIntervalUs);
  }
  StartSampling(mScheduler.Now() + mSamplePeriodUs);
}

void NodeApp::Stop() {
  mStarted = false;
  mStreaming = false;
  ResetBatches();
  mSampleTimer.Stop();
  mStatusTimer.Stop();
  mCalibrationTimer.Stop();
  mPollTimer.Stop();
  mRebootTimer.Stop();
  if (mIdentifyEnd != 0 || mLedOn) {
    mIdentifyEnd = 0;
    mLedOn = false;
    mLedTimer.Stop();
    mBoard.SetLed(false);
  }
}

void NodeApp::StartSampling(TimeUs aFirstSampleTime) {
  mNextSampleTime = aFirstSampleTime;
  mSampleGridOnNetworkTime = false;
  FollowNetworkGrid();
  mSampleTimer.StartAt(mNextSampleTime);
}

// Samples run on absolute times (first + k * period), so the timer's
// latency never accumulates into the sample clock.
void NodeApp::HandleSampleTimer() {
  const TimeUs sampleTime = mNextSampleTime;
  mNextSampleTime += mSamplePeriodUs;
  mNextSampleNetworkTime += mSamplePeriodUs;
  FollowNetworkGrid();
  mSampleTimer.StartAt(mNextSampleTime);
  TakeSample(sampleTime);
}

// With network time to follow, sample k is taken at the local time the
// disciplined clock reaches first + k * period in network time, so the
// samples keep the coordinator's period whatever the crystal's error. The
// grid is anchored at the next sample once the clock can follow (the first
// beacon), and again if the mapping moves the next sample by more than a
// period (network time jumped: a restarted coordinator).
void NodeApp::FollowNetworkGrid() {
  if (!mSampleGridOnNetworkTime) mNextSampleNetworkTime = mClock.ToNetworkTime(mNextSampleTime);
  TimeUs local = 0;
  if (!mClock.LocalTimeAt(mNextSampleNetworkTime, local)) {
    mSampleGridOnNetworkTime = false;
    return;
  }
  const TimeUs shift = local - mNextSampleTime;
  if (mSampleGridOnNetworkTime && (shift > mSamplePeriodUs || shift < -static_cast<TimeUs>(mSamplePeriodUs))) {
    mNextSampleNetworkTime = mClock.ToNetworkTime(mNextSampleTime);
    if (!mClock.LocalTimeAt(mNextSampleNetworkTime, local)) return;
  }
  mSampleGridOnNetworkTime = true;
  mNextSampleTime = local;
}

void NodeApp::TakeSample(TimeUs aSampleTime) {
  // The index counts every sample period since boot, read or not, so a
  // skipped read shows up as a gap in the indices rather than as a shift
  // of the time base.
  const uint32_t index = mSampleIndex++;
  SensorCounts counts;
  if (mSensors.Read(aSampleTime, counts) != Error::kNone) {
    ++mCounters.sensorReadFailures;
    FlushBatches();  // Batches hold consecutive samples only.
    return;
  }
  ++mCounters.samplesTaken;
  const SensorScales scales = mSensors.GetScales();

  ImuSample sample;
  sample.dt = static_cast<float>(mSamplePeriodUs) * 1e-6f;
  sample.accelerometer = ToSi(counts.accel, scales.accelMps2PerLsb);
  sample.gyroscope = ToSi(counts.gyro, scales.gyroRadpsPerLsb);
  if (counts.magNew) {
    // The HMC5883L's overflow code is no reading (data sheet, data output registers).
    constexpr int16_t kOverflow = -4096;
    if (counts.mag.x != kOverflow && counts.mag.y != kOverflow && counts.mag.z != kOverflow) {
      mLastRawMagUt = ToSi(counts.mag, scales.magUtPerLsb);
      mHaveMag = true;
      UpdateCalibration(mLastRawMagUt, sample.accelerometer, aSampleTime);
      sample.magnetometerValid = true;
    }
  }
  sample.magnetometer = ApplyCalibration(mLastRawMagUt);

  // A filter initialises itself from its first sample's accelerometer and
  // magnetometer (the HMC5883L has a reading from the first sample on).
  mFilters.Get(mSettings.algorithm).Update(sample);
  mLastSample = sample;

  if (!mStreaming) {
    return;
  }
  if (StreamsOrientation()) {
    AppendOrientation(index, aSampleTime, SampleFlags(counts, sample));
  }
  if (StreamsRaw()) {
    AppendRaw(index, aSampleTime, counts);
  }
}

void NodeApp::UpdateCalibration(const Eigen::Vector3f& aRawMagUt, const Eigen::Vector3f& aAccel,
                                TimeUs aSampleTime) {
  const uint32_t nowMs = static_cast<uint32_t>(aSampleTime / 1000);  // 32-bit stamps (seed 3.3.1)
  const int fitsBefore = mCalibrator.GetFitCount();
  const bool accepted = mCalibrator.Update(aRawMagUt, aAccel, nowMs);
  ++mCalibrationSamples;
  if (accepted) {
    mLastFitRejected = false;
    mFitTime = aSampleTime;
    mHeldCalibration = MagCalibration{};
  } else if (mCalibrator.GetFitCount() != fitsBefore) {
    mLastFitRejected = true;
  }
  if (mCalibrator.TakeCompleteEvent()) {
    ShowCalibrationComplete();
  }
  const bsn_CalibrationPhase phase = GetCalibrationPhase();
  if (phase != mReportedPhase) {
    mReportedPhase = phase;
    IgnoreError(SendCalibrationState());
  }
}

Eigen::Vector3f NodeApp::ApplyCalibration(const Eigen::Vector3f& aRawMagUt) const {
  if (mCalibrator.GetCalibration().valid) {
    return mCalibrator.Apply(aRawMagUt);
  }
  return mHeldCalibration.valid ? mHeldCalibration.Apply(aRawMagUt) : aRawMagUt;
}

bsn_CalibrationPhase NodeApp::GetCalibrationPhase() const {
  if (mCalibrator.GetCalibration().valid) {
    return bsn_CalibrationPhase_CALIBRATION_PHASE_VALID;
  }
  if (mLastFitRejected) {
    return bsn_CalibrationPhase_CALIBRATION_PHASE_REJECTED;
  }
  return mCalibrator.GetBuffer().GetCount() >= mCalibrator.GetSettings().minSamples4
             ? bsn_CalibrationPhase_CALIBRATION_PHASE_FITTING
             : bsn_CalibrationPhase_CALIBRATION_PHASE_COLLECTING;
}

uint32_t NodeApp::SampleFlags(const SensorCounts& aCounts, const ImuSample& aSample) {
  uint32_t flags = 0;
  const MagCalibration& fit =
      mCalibrator.GetCalibration().valid ? mCalibrator.GetCalibration() : mHeldCalibration;
  if (fit.valid) {
    flags |= bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED;
    const float norm = aSample.magnetometer.norm();
    if (std::fabs(norm - fit.fieldUt) > mSettings.magDisturbanceFraction * fit.fieldUt) {
      flags |= bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE;
    }
  }
  if (mSettings.algorithm == FusionAlgorithm::kRobust && mFilters.GetRobust().IsMagDisturbed()) {
    flags |= bsn_OrientationFlag_ORIENTATION_FLAG_MAGNETIC_DISTURBANCE;
  }
  if (aCounts.accelSaturated) {
    flags |= bsn_OrientationFlag_ORIENTATION_FLAG_ACCELEROMETER_SATURATED;
  }
  return flags;
}

bool NodeApp::StreamsOrientation() const {
  return mSettings.streamMode != bsn_StreamMode_STREAM_MODE_RAW;
}

bool NodeApp::StreamsRaw() const { return mSettings.streamMode != bsn_StreamMode_STREAM_MODE_ORIENTATION; }

size_t NodeApp::GetOrientationBatchCapacity() const {
  const size_t budget = app::MaxOrientationSamples(app::EnumValue(mSettings.representation));
  return mSettings.orientationBatchSamples != 0 ? mSettings.orientationBatchSamples : budget;
}

size_t NodeApp::GetRawBatchCapacity() const {
  return mSettings.rawBatchSamples != 0 ? mSettings.rawBatchSamples : app::kMaxRawSamples;
}

void NodeApp::AppendOrientation(uint32_t aIndex, TimeUs aSampleTime, uint32_t aFlags) {
  if (mOrientationSink != nullptr) {
    const Eigen::Quaternionf q = mFilters.Get(mSettings.algorithm).GetQuaternion().normalized();
    mOrientationSink->HandleOrientationSample(aIndex, mClock.ToNetworkTime(aSampleTime), q.w(), q.x(), q.y(), q.z(),
                                              aFlags);
    return;
  }
  if (mSettings.representation == bsn_Representation_REPRESENTATION_QUATERNION_DELTA) {
    AppendOrientationDelta(aIndex, aSampleTime, aFlags);
    return;
  }
  if (mOrientation.samples_count == 0) {
    mOrientation = bsn_OrientationBatch_init_zero;
    mOrientation.first_sample_index = aIndex;
    mOrientation.sample_period_us = mSamplePeriodUs;
    mOrientation.first_sample_time_us = static_cast<uint32_t>(mClock.ToNetworkTime(aSampleTime));
    mOrientation.representation = mSettings.representation;
    mOrientationAllFlags = aFlags;
    mOrientationAnyFlags = 0;
  }
  mOrientationAllFlags &= aFlags;
  mOrientationAnyFlags |= aFlags;

  const Eigen::Quaternionf q = mFilters.Get(mSettings.algorithm).GetQuaternion().normalized();
  Error error = Error::kNone;
  switch (mSettings.representation) {
    case bsn_Representation_REPRESENTATION_DCM: {
      const Eigen::Matrix3f r = q.toRotationMatrix();
      app::Dcm dcm;
      for (int row = 0; row < 3; ++row) {
        for (int column = 0; column < 3; ++column) {
          dcm.m[row][column] = r(row, column);
        }
      }
      error = app::AppendDcm(mOrientation, dcm);
      break;
    }
    case bsn_Representation_REPRESENTATION_EULER: {
      const EulerAngles angles = EulerFromQuaternion(q);  // eq. 3.5-3.7
      error = app::AppendEuler(mOrientation, app::EulerAngles{angles.roll, angles.pitch, angles.yaw});
      break;
    }
    case bsn_Representation_REPRESENTATION_QUATERNION:
    default:
      error = app::AppendQuaternion(mOrientation, app::Quaternion{q.w(), q.x(), q.y(), q.z()});
      break;
  }
  if (error != Error::kNone) {
    ++mCounters.sendFailures;  // Cannot happen with the capacity check below; counted if it does.
  }
  if (app::GetSampleCount(mOrientation) >= GetOrientationBatchCapacity()) {
    FlushOrientation();
  }
}

// The delta coder decides when a batch is full (octets, residual range), so
// a refused sample goes out first in the next batch.
void NodeApp::AppendOrientationDelta(uint32_t aIndex, TimeUs aSampleTime, uint32_t aFlags) {
  const Eigen::Quaternionf q = mFilters.Get(mSettings.algorithm).GetQuaternion().normalized();
  const app::Quaternion sample{q.w(), q.x(), q.y(), q.z()};
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (mDelta.IsEmpty()) {
      mDelta = app::DeltaBatchEncoder(GetOrientationBatchCapacity());
      mDelta.Start(aIndex, mSamplePeriodUs, static_cast<uint32_t>(mClock.ToNetworkTime(aSampleTime)));
      mOrientationAllFlags = aFlags;
      mOrientationAnyFlags = 0;
    }
    const Error error = mDelta.Append(sample);
    if (error == Error::kNone) {
      mOrientationAllFlags &= aFlags;
      mOrientationAnyFlags |= aFlags;
      break;
    }
    if (error != Error::kNoBufs || attempt == 1) {
      ++mCounters.sendFailures;  // A non-finite filter output: the sample is dropped, counted.
      break;
    }
    FlushOrientation();
  }
  if (mDelta.GetSampleCount() >= GetOrientationBatchCapacity()) {
    FlushOrientation();
  }
}

void NodeApp::AppendRaw(uint32_t aIndex, TimeUs aSampleTime, const SensorCounts& aCounts) {
  if (mRaw.counts_count == 0) {
    const SensorScales scales = mSensors.GetScales();
    mRaw = bsn_RawBatch_init_zero;
    mRaw.first_sample_index = aIndex;
    mRaw.sample_period_us = mSamplePeriodUs;
    mRaw.first_sample_time_us = static_cast<uint32_t>(mClock.ToNetworkTime(aSampleTime));
    mRaw.has_config = true;
    mRaw.config.accel_range_g = scales.accelRangeG;
    mRaw.config.gyro_range_dps = scales.gyroRangeDps;
    mRaw.config.mag_range_mgauss = scales.magRangeMgauss;
    mRaw.config.accel_scale_mps2 = scales.accelMps2PerLsb;
    mRaw.config.gyro_scale_radps = scales.gyroRadpsPerLsb;
    mRaw.config.mag_scale_ut = scales.magUtPerLsb;
  }
  // The magnetometer counts repeat the last reading on samples without a
  // new one (the HMC5883L's registers hold it too).
  const float magScale = mSensors.GetScales().magUtPerLsb;
  app::RawSample raw;
  raw.accel[0] = aCounts.accel.x;
  raw.accel[1] = aCounts.accel.y;
  raw.accel[2] = aCounts.accel.z;
  raw.gyro[0] = aCounts.gyro.x;
  raw.gyro[1] = aCounts.gyro.y;
  raw.gyro[2] = aCounts.gyro.z;
  for (int axis = 0; axis < 3; ++axis) {
    raw.mag[axis] = static_cast<int16_t>(std::lround(mLastRawMagUt[axis] / magScale));
  }
  if (app::AppendRawSample(mRaw, raw) != Error::kNone) {
    ++mCounters.sendFailures;
  }
  if (app::GetSampleCount(mRaw) >= GetRawBatchCapacity()) {
    FlushRaw();
  }
}

void NodeApp::FlushBatches() {
  FlushOrientation();
  FlushRaw();
}

void NodeApp::FlushOrientation() {
  const uint32_t flags = (mOrientationAllFlags & bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED) |
                         (mOrientationAnyFlags & ~static_cast<uint32_t>(bsn_OrientationFlag_ORIENTATION_FLAG_CALIBRATED));
  if (!mDelta.IsEmpty()) {
    mDelta.SetFlags(flags);
    if (SendMessage(mDelta.GetBatch()) == Error::kNone) {
      ++mCounters.orientationBatchesSent;
    }
    mDelta.Clear();
    Poll();
  }
  if (mOrientation.samples_count == 0) {
    return;
  }
  mOrientation.flags = static_cast<uint8_t>(flags);
  if (SendMessage(mOrientation) == Error::kNone) {
    ++mCounters.orientationBatchesSent;
  }
  mOrientation.samples_count = 0;
  Poll();
}

void NodeApp::FlushRaw() {
  if (mRaw.counts_count == 0) {
    return;
  }
  if (SendMessage(mRaw) == Error::kNone) {
    ++mCounters.rawBatchesSent;
  }
  mRaw.counts_count = 0;
  Poll();
}

void NodeApp::ResetBatches() {
  mOrientation.samples_count = 0;
  mDelta.Clear();
  mRaw.counts_count = 0;
}

void NodeApp::ApplyRate(uint16_t aRateHz) {
  FlushBatches();  // A batch has one sample period.
  const TimeUs lastSample = mNextSampleTime - mSamplePeriodUs;
  mSettings.rateHz = aRateHz;
  mSamplePeriodUs = PeriodForRate(aRateHz);
  IgnoreError(mSensors.SetSampleRate(aRateHz));
  // The filters re-derive their rate-dependent gains; the orientation is kept.
  OrientationFilter& filter = mFilters.Get(mSettings.algorithm);
  const Eigen::Quaternionf kept = filter.GetQuaternion();
  mFilters.SetSampleRate(aRateHz);
  filter.SetQuaternion(kept);
  if (mStarted) {
    const TimeUs next = lastSample + mSamplePeriodUs;
    StartSampling(next >= mScheduler.Now() ? next : mScheduler.Now() + mSamplePeriodUs);
  }
}

}  // namespace bsn::node
