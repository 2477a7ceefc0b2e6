// NodeApp: Command execution (one CommandResponse per decodable Command)
// and the polling of an rx-off-when-idle node.
#include <cstring>

#include "bsn/node/app/node_app.hpp"

namespace bsn::node {

namespace {

// Time between answering Reboot and rebooting: the CommandResponse must
// leave the MAC queue first (one frame with CSMA-CA and retries takes
// well under 20 ms, 802.15.4-2006 7.4.2 macMaxFrameRetries 3).
constexpr TimeUs kRebootDelayUs = 100000;

}  // namespace

void NodeApp::HandleCommand(ByteView aPayload) {
  bsn_Command command = bsn_Command_init_zero;
  const Error parsed = app::ParseMessage(aPayload, command);
  if (parsed == Error::kParse) {
    ++mCounters.commandsMalformed;  // No sequence number to answer: dropped.
    return;
  }
  ++mCounters.commandsReceived;
  bsn_CommandResponse response = bsn_CommandResponse_init_zero;
  response.sequence = command.sequence;
  // The oneof tags are numbered as the CommandType values (bsn_profile.proto).
  const bool knownType = command.which_action >= bsn_Command_start_streaming_tag &&
                         command.which_action <= bsn_Command_reboot_tag;
  response.type = knownType ? static_cast<bsn_CommandType>(command.which_action) : bsn_CommandType_COMMAND_TYPE_NONE;
  // Validation refused an argument (rate outside 10..200, identify 0 s, an
  // unknown mode) or the action is missing.
  response.status = parsed == Error::kNone ? Execute(command) : bsn_CommandStatus_COMMAND_STATUS_INVALID_ARGUMENT;
  if (SendMessage(response) == Error::kNone) {
    ++mCounters.responsesSent;
  }
  if (response.type == bsn_CommandType_COMMAND_TYPE_REBOOT &&
      response.status == bsn_CommandStatus_COMMAND_STATUS_OK) {
    mRebootTimer.StartIn(kRebootDelayUs);
  }
}

bsn_CommandStatus NodeApp::Execute(const bsn_Command& aCommand) {
  switch (aCommand.which_action) {
    case bsn_Command_start_streaming_tag:
      mStreaming = true;
      return bsn_CommandStatus_COMMAND_STATUS_OK;
    case bsn_Command_stop_streaming_tag:
      FlushBatches();  // What was sampled while streaming still goes out.
      mStreaming = false;
      return bsn_CommandStatus_COMMAND_STATUS_OK;
    case bsn_Command_set_rate_tag:
      return ExecuteSetRate(aCommand.action.set_rate.rate_hz);
    case bsn_Command_set_stream_mode_tag:
      return ExecuteSetStreamMode(app::EnumValue(aCommand.action.set_stream_mode.mode));
    case bsn_Command_set_representation_tag:
      return ExecuteSetRepresentation(app::EnumValue(aCommand.action.set_representation.representation));
    case bsn_Command_start_calibration_tag:
      // A new procedure: the grid is emptied, but the fit in use stays in
      // use until the new one is accepted, so the heading never falls back
      // to the raw field.
      if (mCalibrator.GetCalibration().valid) {
        mHeldCalibration = mCalibrator.GetCalibration();
      }
      mCalibrator.Reset();
      mCalibrationSamples = 0;
      mLastFitRejected = false;
      mReportedPhase = GetCalibrationPhase();
      IgnoreError(SendCalibrationState());
      return bsn_CommandStatus_COMMAND_STATUS_OK;
    case bsn_Command_reset_calibration_tag:
      // Forget every fit: the raw field is used until a new fit.
      mCalibrator.Reset();
      mHeldCalibration = MagCalibration{};
      mCalibrationSamples = 0;
      mLastFitRejected = false;
      mReportedPhase = GetCalibrationPhase();
      IgnoreError(SendCalibrationState());
      return bsn_CommandStatus_COMMAND_STATUS_OK;
    case bsn_Command_set_label_tag:
      return ExecuteSetLabel(aCommand.action.set_label.label);
    case bsn_Command_identify_tag:
      StartIdentify(aCommand.action.identify.duration_s);
      return bsn_CommandStatus_COMMAND_STATUS_OK;
    case bsn_Command_reboot_tag:
      return bsn_CommandStatus_COMMAND_STATUS_OK;  // After the response (HandleCommand).
    default:
      return bsn_CommandStatus_COMMAND_STATUS_UNSUPPORTED;
  }
}

bsn_CommandStatus NodeApp::ExecuteSetRate(uint32_t aRateHz) {
  if (aRateHz < app::kMinRateHz || aRateHz > app::kMaxRateHz) {
    return bsn_CommandStatus_COMMAND_STATUS_INVALID_ARGUMENT;
  }
  if (aRateHz != mSettings.rateHz) {
    ApplyRate(static_cast<uint16_t>(aRateHz));
  }
  return bsn_CommandStatus_COMMAND_STATUS_OK;
}

bsn_CommandStatus NodeApp::ExecuteSetStreamMode(int32_t aMode) {
  if (aMode < _bsn_StreamMode_MIN || aMode > _bsn_StreamMode_MAX) {
    return bsn_CommandStatus_COMMAND_STATUS_INVALID_ARGUMENT;
  }
  FlushBatches();
  mSettings.streamMode = static_cast<bsn_StreamMode>(aMode);
  return bsn_CommandStatus_COMMAND_STATUS_OK;
}

bsn_CommandStatus NodeApp::ExecuteSetRepresentation(int32_t aRepresentation) {
  if (app::MaxOrientationSamples(aRepresentation) == 0) {
    return bsn_CommandStatus_COMMAND_STATUS_INVALID_ARGUMENT;
  }
  const bsn_Representation representation = static_cast<bsn_Representation>(aRepresentation);
  if (mSettings.orientationBatchSamples > app::MaxOrientationSamples(aRepresentation)) {
    return bsn_CommandStatus_COMMAND_STATUS_INVALID_ARGUMENT;  // Configured batch no longer fits.
  }
  FlushOrientation();  // A batch has one representation.
  mSettings.representation = representation;
  return bsn_CommandStatus_COMMAND_STATUS_OK;
}

bsn_CommandStatus NodeApp::ExecuteSetLabel(const char* aLabel) {
  SetLabel(aLabel);
  IgnoreError(SendNodeInfo());  // The coordinator's node table shows the new label.
  return bsn_CommandStatus_COMMAND_STATUS_OK;
}

void NodeApp::Poll() {
  if (!mSettings.rxOffWhenIdle || mPollHook == nullptr || !mStarted) {
    return;
  }
  ++mCounters.polls;
  if (mPollHook->RequestPoll() != Error::kNone) {
    ++mCounters.pollFailures;
  }
  // The timer covers the gaps between batches (and streaming off).
  mPollTimer.StartIn(mSettings.pollIntervalUs);
}

void NodeApp::HandlePollTimer() { Poll(); }

void NodeApp::HandleRebootTimer() { mBoard.Reboot(); }

}  // namespace bsn::node
