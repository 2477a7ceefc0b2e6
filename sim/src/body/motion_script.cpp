#include "bsn/sim/body/motion_script.hpp"

#include <cmath>
#include <limits>

namespace bsn::sim {

namespace {
const char* const kKindNames[] = {"stand", "walk", "stairs", "sit_to_stand", "goniometer", "calibration"};
}  // namespace

const char* MotionKindName(MotionKind aKind) { return kKindNames[static_cast<int>(aKind)]; }

bool ParseMotionKind(const std::string& aName, MotionKind& aOut) {
  for (int i = 0; i < 6; ++i) {
    if (aName == kKindNames[i]) {
      aOut = static_cast<MotionKind>(i);
      return true;
    }
  }
  return false;
}

double MotionStepSeconds(const MotionStep& aStep) {
  switch (aStep.kind) {
    case MotionKind::kStand:
    case MotionKind::kWalk:
      return aStep.durationS > 0.0 ? aStep.durationS : std::numeric_limits<double>::infinity();
    case MotionKind::kStairs:
      return aStep.stairs * 60.0 / aStep.cadenceStepsPerMin;
    case MotionKind::kSitToStand:
      return aStep.sitSeconds + aStep.riseSeconds;
    case MotionKind::kGoniometer: {
      const int targets = static_cast<int>(std::floor(aStep.maxDeg / aStep.stepDeg + 1e-9)) + 1;
      return aStep.repetitions * targets * aStep.holdSeconds;
    }
    case MotionKind::kCalibration:
      return aStep.rotations * (aStep.transitionSeconds + aStep.holdSeconds);
  }
  return 0.0;
}

}  // namespace bsn::sim
