// NodeApp: the reports it sends unasked (CalibrationState, NodeStatus,
// NodeInfo) and the LED (identify blinking, calibration complete).
#include <cstring>

#include "bsn/node/app/node_app.hpp"

namespace bsn::node {

namespace {

constexpr TimeUs kIdentifyHalfPeriodUs = 250000;        // 2 Hz blink
constexpr TimeUs kCalibrationCompleteLedUs = 2000000;  // Solid for 2 s (the seed's "calibrated" LED)
constexpr TimeUs kMicrosecondsPerSecond = 1000000;

// Copies at most aSize - 1 characters and terminates (nanopb strings are
// bounded by their array).
void CopyString(char* aOut, size_t aSize, const char* aIn) {
  size_t length = 0;
  while (aIn != nullptr && length + 1 < aSize && aIn[length] != '\0') {
    aOut[length] = aIn[length];
    ++length;
  }
  aOut[length] = '\0';
}

bsn_CalibrationSolver SolverEnum(uint8_t aSolver) {
  switch (aSolver) {
    case 4:
      return bsn_CalibrationSolver_CALIBRATION_SOLVER_4;
    case 7:
      return bsn_CalibrationSolver_CALIBRATION_SOLVER_7;
    case 10:
      return bsn_CalibrationSolver_CALIBRATION_SOLVER_10;
    default:
      return bsn_CalibrationSolver_CALIBRATION_SOLVER_NONE;
  }
}

}  // namespace

Error NodeApp::SendCalibrationState() {
  bsn_CalibrationState state = bsn_CalibrationState_init_zero;
  state.phase = GetCalibrationPhase();
  const int bins = mCalibrator.GetBuffer().GetCount();
  state.bins_filled = static_cast<uint8_t>(bins > static_cast<int>(app::kMaxCalibrationBins)
                                               ? app::kMaxCalibrationBins
                                               : static_cast<uint32_t>(bins));
  state.sample_count = mCalibrationSamples;
  // The fit in use: the calibrator's, or the one held while a restarted
  // calibration collects.
  const bool own = mCalibrator.GetCalibration().valid;
  const MagCalibration& fit = own ? mCalibrator.GetCalibration() : mHeldCalibration;
  if (fit.valid) {
    state.hard_iron_ut_count = 3;
    for (int axis = 0; axis < 3; ++axis) {
      state.hard_iron_ut[axis] = fit.hardIronUt[axis];
    }
    state.soft_iron_inverse_count = 6;
    const Eigen::Matrix3f& w = fit.invSoftIron;
    const float upper[6] = {w(0, 0), w(0, 1), w(0, 2), w(1, 1), w(1, 2), w(2, 2)};
    std::memcpy(state.soft_iron_inverse, upper, sizeof(upper));
    state.field_strength_ut = fit.fieldUt;
    state.fit_error_percent = fit.fitErrorPct;
    state.solver = SolverEnum(fit.solver);
    state.fit_age_s = static_cast<uint32_t>((mScheduler.Now() - mFitTime) / kMicrosecondsPerSecond);
  }
  const Error error = SendMessage(state);
  if (error == Error::kNone) {
    ++mCounters.calibrationStatesSent;
  }
  return error;
}

Error NodeApp::SendNodeStatus() {
  bsn_NodeStatus status = bsn_NodeStatus_init_zero;
  status.battery_mv = mBoard.GetBatteryMv();
  status.uptime_s = static_cast<uint32_t>((mScheduler.Now() - mBootTime) / kMicrosecondsPerSecond);
  if (mLinkStatus != nullptr) {
    const LinkCounters counters = mLinkStatus->GetCounters();
    status.has_mac = true;
    status.mac.frames_sent = counters.framesSent;
    status.mac.retries = counters.retries;
    status.mac.cca_failures = counters.ccaFailures;
    status.mac.no_ack_drops = counters.noAckDrops;
    status.mac.queue_drops = counters.queueDrops;
    status.parent_short_address = mLinkStatus->GetParentAddress();
    status.parent_lqi = mLinkStatus->GetParentLqi();
  }
  status.stream_mode = mSettings.streamMode;
  status.streaming = mStreaming;
  status.stream_rate_hz = mStreaming ? mSettings.rateHz : 0;
  status.slot_stream = mSlotStream;
  const Error error = SendMessage(status);
  if (error == Error::kNone) {
    ++mCounters.statusesSent;
  }
  return error;
}

Error NodeApp::SendNodeInfo() {
  bsn_NodeInfo info = bsn_NodeInfo_init_zero;
  info.ieee_address = mSettings.ieeeAddress;
  CopyString(info.firmware_version, sizeof(info.firmware_version), mSettings.firmwareVersion);
  // The MARG-UFES board's sensors (seed Tabela 4).
  CopyString(info.accel_model, sizeof(info.accel_model), "ADXL345");
  CopyString(info.gyro_model, sizeof(info.gyro_model), "ITG-3200");
  CopyString(info.mag_model, sizeof(info.mag_model), "HMC5883L");
  CopyString(info.label, sizeof(info.label), mLabel);
  const Error error = SendMessage(info);
  if (error == Error::kNone) {
    ++mCounters.infosSent;
  }
  return error;
}

void NodeApp::SetLabel(const char* aLabel) {
  CopyString(mLabel, sizeof(mLabel), aLabel);
}

void NodeApp::HandleStatusTimer() {
  mStatusTimer.StartIn(mSettings.statusIntervalUs);
  IgnoreError(SendNodeStatus());
}

void NodeApp::HandleCalibrationTimer() {
  mCalibrationTimer.StartIn(mSettings.calibrationIntervalUs);
  IgnoreError(SendCalibrationState());
}

void NodeApp::StartIdentify(uint8_t aDurationS) {
  mIdentifyEnd = mScheduler.Now() + static_cast<TimeUs>(aDurationS) * kMicrosecondsPerSecond;
  mLedOn = true;
  mBoard.SetLed(true);
  mLedTimer.StartIn(kIdentifyHalfPeriodUs);
}

void NodeApp::ShowCalibrationComplete() {
  if (mIdentifyEnd != 0) {
    return;  // Identify owns the LED until it ends.
  }
  mLedOn = true;
  mBoard.SetLed(true);
  mLedTimer.StartIn(kCalibrationCompleteLedUs);
}

void NodeApp::HandleLedTimer() {
  if (mIdentifyEnd != 0 && mScheduler.Now() < mIdentifyEnd) {
    mLedOn = !mLedOn;
    mBoard.SetLed(mLedOn);
    mLedTimer.StartIn(kIdentifyHalfPeriodUs);
    return;
  }
  mIdentifyEnd = 0;
  if (mLedOn) {
    mLedOn = false;
    mBoard.SetLed(false);
  }
}

}  // namespace bsn::node
