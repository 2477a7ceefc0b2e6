// A motion script: what the body does over time, as a list of steps played
// one after the other (docs/scenarios.md, [motion]). Each step is a pose
// function of its own time; the body model (body_model.hpp) turns poses
// into segment orientations and positions. Consecutive steps are
// cross-faded over kBlendSeconds (the previous step carried on, the next
// one faded in with a smoothstep weight) so orientations and positions stay
// C1 and the simulated accelerometers see no impulses at a step change.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace bsn::sim {

// Cross-fade between consecutive steps (at most half the next step).
constexpr double kMotionBlendSeconds = 0.8;

enum class MotionKind : uint8_t {
  kStand,        // neutral standing pose, still
  kWalk,         // level walking (gait_profile.hpp), forward along +x
  kStairs,       // stair ascent, `stairs` steps of stepHeightM x stepDepthM
  kSitToStand,   // seated for sitSeconds, then rising over riseSeconds
  kGoniometer,   // the seed's validation protocol on the rig (pelvis frame)
  kCalibration,  // random orientations held in turn (magnetometer calibration)
};

const char* MotionKindName(MotionKind aKind);
// "stand", "walk", ...; false for an unknown name.
bool ParseMotionKind(const std::string& aName, MotionKind& aOut);

enum class RotationAxis : uint8_t { kRoll, kPitch, kYaw };

struct MotionStep {
  MotionKind kind = MotionKind::kStand;
  // Seconds the step lasts; <= 0: derived (goniometer, calibration,
  // stairs, sit-to-stand) or, for the last stand/walk step, to the end.
  double durationS = 0.0;
  // walk, stairs
  double cadenceStepsPerMin = 110.0;
  double speedMps = 1.3;  // walk
  // stairs (building-code riser/tread, e.g. 0.17 m x 0.28 m)
  int stairs = 10;
  double stepHeightM = 0.17;
  double stepDepthM = 0.28;
  // sit-to-stand
  double sitSeconds = 2.0;
  double riseSeconds = 2.0;
  // goniometer: targets 0, step, 2 step, ... max about `axis`, each held
  // holdSeconds (reached after transitionSeconds), `repetitions` times.
  RotationAxis axis = RotationAxis::kRoll;
  double stepDeg = 20.0;
  double maxDeg = 180.0;
  double holdSeconds = 10.0;
  double transitionSeconds = 1.0;
  int repetitions = 1;
  // calibration: `rotations` random orientations, each held holdSeconds
  // after a transitionSeconds slerp.
  int rotations = 12;
};

struct MotionScript {
  std::vector<MotionStep> steps;
  uint64_t seed = 1;  // random calibration orientations
  bool Empty() const { return steps.empty(); }
};

// Seconds a step lasts (its own duration, or the one its parameters give).
double MotionStepSeconds(const MotionStep& aStep);

}  // namespace bsn::sim
