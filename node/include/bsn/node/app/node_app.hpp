// The MARG node application: samples the sensors on a Scheduler timer at
// 10-200 Hz, converts counts to SI units, runs the magnetometer calibration
// and the selected fusion filter, packs the samples into OrientationBatch /
// RawBatch messages as large as the frame budget allows, reports
// CalibrationState, NodeStatus and NodeInfo, and executes Commands from the
// coordinator, answering each with a CommandResponse. docs/node-app.md has
// the timing and the message schedule.
//
// Portable core: no heap, no exceptions; time only from the Scheduler.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/app/delta_batch.hpp"
#include "bsn/app/messages.hpp"
#include "bsn/node/app/node_interfaces.hpp"
#include "bsn/node/app/sensor_source.hpp"
#include "bsn/node/calib/mag_calibrator.hpp"
#include "bsn/node/fusion/filter_set.hpp"
#include "bsn/stack/scheduler.hpp"

namespace bsn::node {

struct NodeAppSettings {
  uint16_t rateHz = 100;  // 10..200 (bsn.SetRate)
  bsn_StreamMode streamMode = bsn_StreamMode_STREAM_MODE_ORIENTATION;
  bsn_Representation representation = bsn_Representation_REPRESENTATION_QUATERNION;
  FusionAlgorithm algorithm = FusionAlgorithm::kRobust;
  bool streamOnStart = true;   // Stream as soon as Start() runs (after joining).
  bool rxOffWhenIdle = false;  // Radio off between batches; commands arrive by polling.
  TimeUs pollIntervalUs = 500000;         // Longest time between polls when rx is off.
  TimeUs statusIntervalUs = 5000000;      // NodeStatus period.
  TimeUs calibrationIntervalUs = 10000000;  // CalibrationState period (also sent on every phase change).
  // Samples per batch; 0 = as many as the frame budget allows.
  uint8_t orientationBatchSamples = 0;
  uint8_t rawBatchSamples = 0;
  // |calibrated B| further than this fraction from the fitted field strength
  // flags a magnetic disturbance.
  float magDisturbanceFraction = 0.15f;
  uint64_t ieeeAddress = 0;
  const char* firmwareVersion = "0.1.0";
  const char* label = "";  // Copied; at most 15 characters are kept.
};

// What happened since Start (wrap at 2^32).
struct NodeAppCounters {
  uint32_t samplesTaken = 0;
  uint32_t sensorReadFailures = 0;  // Samples skipped: a sensor did not answer.
  uint32_t orientationBatchesSent = 0;
  uint32_t rawBatchesSent = 0;
  uint32_t calibrationStatesSent = 0;
  uint32_t statusesSent = 0;
  uint32_t infosSent = 0;
  uint32_t responsesSent = 0;
  uint32_t sendFailures = 0;        // Messages the uplink refused (dropped).
  uint32_t commandsReceived = 0;    // Commands answered (valid or refused).
  uint32_t commandsMalformed = 0;   // Undecodable Command payloads, dropped (no sequence to answer).
  uint32_t polls = 0;
  uint32_t pollFailures = 0;
};

class NodeApp {
 public:
  // aLinkStatus and aPollHook may be null (no MAC counters to report; a
  // device that keeps its receiver on). Every reference must outlive the app.
  NodeApp(Scheduler& aScheduler, SensorSource& aSensors, Uplink& aUplink, const NetworkClock& aClock,
          NodeBoard& aBoard, const LinkStatus* aLinkStatus = nullptr, PollHook* aPollHook = nullptr);

  // kInvalidArgs for a rate outside 10..200, an unknown mode or
  // representation, batch sizes above the budget, rx off without a PollHook.
  // kInvalidState after Start.
  [[nodiscard]] Error SetSettings(const NodeAppSettings& aSettings);

  // After joining: sends NodeInfo and CalibrationState, starts sampling,
  // the status and calibration report timers and (rx off) polling.
  void Start();
  // After leaving: stops every timer (a partial batch is discarded).
  void Stop();
  bool IsStarted() const { return mStarted; }

  // Orientation samples go to aSink, one by one, instead of into the
  // application's batches (a node streaming in BSN slots); nullptr: back
  // to the batches. Raw batches are not affected.
  void SetOrientationSink(OrientationSampleSink* aSink) { mOrientationSink = aSink; }
  // The node's stream in the BSN schedule as NodeStatus reports it
  // (slot_stream); aReportNow sends a NodeStatus at once (a refusal the
  // host should see without waiting for the next periodic report).
  void SetSlotStreamStatus(bsn_StreamStatus aStatus, bool aReportNow) {
    mSlotStream = aStatus;
    if (aReportNow && mStarted) IgnoreError(SendNodeStatus());
  }
  bsn_StreamStatus GetSlotStreamStatus() const { return mSlotStream; }

  // The ASDU of a Command cluster frame from the coordinator.
  void HandleCommand(ByteView aPayload);
  // NodeInfo on request (and after a label change).
  [[nodiscard]] Error SendNodeInfo();

  bool IsStreaming() const { return mStreaming; }
  uint16_t GetRateHz() const { return mSettings.rateHz; }
  uint32_t GetSamplePeriodUs() const { return mSamplePeriodUs; }
  bsn_StreamMode GetStreamMode() const { return mSettings.streamMode; }
  bsn_Representation GetRepresentation() const { return mSettings.representation; }
  const char* GetLabel() const { return mLabel; }
  uint32_t GetNextSampleIndex() const { return mSampleIndex; }
  // Samples per batch under the current representation.
  size_t GetOrientationBatchCapacity() const;
  size_t GetRawBatchCapacity() const;
  bool IsIdentifying() const { return mIdentifyEnd != 0; }
  const NodeAppCounters& GetCounters() const { return mCounters; }
  const MagCalibrator& GetCalibrator() const { return mCalibrator; }
  OrientationFilter& GetFilter() { return mFilters.Get(mSettings.algorithm); }
  // The last sample in SI units (calibrated magnetometer).
  const ImuSample& GetLastSample() const { return mLastSample; }
  // The calibration phase as CalibrationState reports it.
  bsn_CalibrationPhase GetCalibrationPhase() const;

 private:
  // node_app.cpp: sampling, fusion and batching.
  void HandleSampleTimer();
  void TakeSample(TimeUs aSampleTime);
  void UpdateCalibration(const Eigen::Vector3f& aRawMagUt, const Eigen::Vector3f& aAccel, TimeUs aSampleTime);
  Eigen::Vector3f ApplyCalibration(const Eigen::Vector3f& aRawMagUt) const;
  uint32_t SampleFlags(const SensorCounts& aCounts, const ImuSample& aSample);
  void AppendOrientation(uint32_t aIndex, TimeUs aSampleTime, uint32_t aFlags);
  void AppendOrientationDelta(uint32_t aIndex, TimeUs aSampleTime, uint32_t aFlags);
  void AppendRaw(uint32_t aIndex, TimeUs aSampleTime, const SensorCounts& aCounts);
  void FlushBatches();
  void FlushOrientation();
  void FlushRaw();
  void ResetBatches();
  void ApplyRate(uint16_t aRateHz);
  void StartSampling(TimeUs aFirstSampleTime);
  void FollowNetworkGrid();
  bool StreamsOrientation() const;
  bool StreamsRaw() const;

  // node_app_reports.cpp: CalibrationState, NodeStatus, NodeInfo, LED.
  template <typename T>
  Error SendMessage(const T& aMessage);
  Error SendCalibrationState();
  Error SendNodeStatus();
  void HandleStatusTimer();
  void HandleCalibrationTimer();
  void HandleLedTimer();
  void StartIdentify(uint8_t aDurationS);
  void ShowCalibrationComplete();

  // node_app_commands.cpp: Command execution and polling.
  bsn_CommandStatus Execute(const bsn_Command& aCommand);
  bsn_CommandStatus ExecuteSetRate(uint32_t aRateHz);
  bsn_CommandStatus ExecuteSetStreamMode(int32_t aMode);
  bsn_CommandStatus ExecuteSetRepresentation(int32_t aRepresentation);
  bsn_CommandStatus ExecuteSetLabel(const char* aLabel);
  void SetLabel(const char* aLabel);
  void Poll();
  void HandlePollTimer();
  void HandleRebootTimer();

  Scheduler& mScheduler;
  SensorSource& mSensors;
  Uplink& mUplink;
  const NetworkClock& mClock;
  NodeBoard& mBoard;
  const LinkStatus* mLinkStatus;
  PollHook* mPollHook;
  OrientationSampleSink* mOrientationSink = nullptr;
  bsn_StreamStatus mSlotStream = bsn_StreamStatus_STREAM_STATUS_NONE;

  NodeAppSettings mSettings;
  char mLabel[16] = {};
  TimeUs mBootTime;
  bool mStarted = false;
  bool mStreaming = false;
  uint32_t mSamplePeriodUs = 10000;
  TimeUs mNextSampleTime = 0;
  // On a clock with network time to follow (NetworkClock::LocalTimeAt):
  // the next sample's network time; mNextSampleTime is the local time it is reached.
  bool mSampleGridOnNetworkTime = false;
  uint64_t mNextSampleNetworkTime = 0;
  uint32_t mSampleIndex = 0;  // Wraps at 2^32 (bsn_profile.proto first_sample_index).

  FilterSet mFilters;
  MagCalibrator mCalibrator;
  MagCalibration mHeldCalibration;  // In use while a restarted calibration collects.
  bool mLastFitRejected = false;
  uint32_t mCalibrationSamples = 0;  // Magnetometer samples offered since the last reset.
  TimeUs mFitTime = 0;               // When the fit in use was accepted.
  bsn_CalibrationPhase mReportedPhase = bsn_CalibrationPhase_CALIBRATION_PHASE_COLLECTING;
  ImuSample mLastSample;
  Eigen::Vector3f mLastRawMagUt = Eigen::Vector3f::Zero();
  bool mHaveMag = false;

  bsn_OrientationBatch mOrientation = bsn_OrientationBatch_init_zero;
  app::DeltaBatchEncoder mDelta;  // REPRESENTATION_QUATERNION_DELTA batches
  uint32_t mOrientationAllFlags = 0;  // AND over the batch (CALIBRATED)
  uint32_t mOrientationAnyFlags = 0;  // OR over the batch (disturbance, saturation)
  bsn_RawBatch mRaw = bsn_RawBatch_init_zero;

  TimeUs mIdentifyEnd = 0;  // 0 = not identifying
  bool mLedOn = false;
  NodeAppCounters mCounters;

  Timer mSampleTimer;
  Timer mStatusTimer;
  Timer mCalibrationTimer;
  Timer mPollTimer;
  Timer mLedTimer;
  Timer mRebootTimer;
};

// Encodes into one frame's application payload (the frame budget,
// app::kMaxAppPayload) and hands it to the uplink; a refused or oversize
// message counts as a send failure and is dropped.
template <typename T>
Error NodeApp::SendMessage(const T& aMessage) {
  uint8_t buffer[app::kMaxAppPayload];
  size_t length = 0;
  Error error = app::WriteMessage(aMessage, MutableByteView(buffer, sizeof(buffer)), length);
  if (error == Error::kNone) {
    error = mUplink.Send(app::MessageTraits<T>::kCluster, ByteView(buffer, length));
  }
  if (error != Error::kNone) {
    ++mCounters.sendFailures;
  }
  return error;
}

}  // namespace bsn::node
