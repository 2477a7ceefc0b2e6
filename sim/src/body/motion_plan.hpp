// The compiled motion script behind BodyModel: each step's start time,
// start point and ground level, and the pose of any instant (the step's
// pose function, cross-faded into the next step). Private to sim/src/body.
#pragma once

#include <vector>

#include "bsn/sim/body/body_model.hpp"

namespace bsn::sim {

class BodyModel::Plan {
 public:
  Plan(const BodyDimensions& aDimensions, const WalkParams& aWalk);  // walking from 0, no cross-fade
  Plan(const BodyDimensions& aDimensions, const MotionScript& aScript);

  BodyPose PoseAt(double aT) const;
  double RightPhase(double aT) const;
  double Seconds() const;

 private:
  struct Step {
    MotionStep step;
    double start = 0.0;    // s
    double seconds = 0.0;  // s (may be infinite for the last)
    double blend = 0.0;    // cross-fade from the previous step, s
    Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // pelvis point where the step starts
    double groundZ = 0.0;  // floor level under the feet
    double stairPelvisZ = 0.0;  // stairs: mean pelvis height of the stair gait above the feet's floor
    std::vector<Eigen::Quaterniond> targets;  // calibration orientations
  };

  void Add(const MotionStep& aStep, uint64_t aSeed);
  size_t StepAt(double aT) const;
  // Step aIndex's pose at its own time aLocal (also past its end).
  BodyPose StepPose(const Step& aStep, double aLocal) const;
  // The pelvis height that puts the lowest foot point on aGroundZ.
  double GroundedZ(const BodyPose& aPose, double aGroundZ) const;

  BodyDimensions mDimensions;
  std::vector<Step> mSteps;
};

}  // namespace bsn::sim
