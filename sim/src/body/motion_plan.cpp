// The pose functions of the motion steps and their cross-fade.
#include "motion_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bsn/sim/body/gait_profile.hpp"
#include "bsn/stack/random.hpp"

namespace bsn::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

double Smoothstep(double aX) {
  const double x = std::clamp(aX, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double Lerp(double aA, double aB, double aW) { return aA + (aB - aA) * aW; }

JointAngles Mix(const JointAngles& aA, const JointAngles& aB, double aW) {
  JointAngles out;
  for (int s = 0; s < 2; ++s) {
    out.hip[s] = Lerp(aA.hip[s], aB.hip[s], aW);
    out.knee[s] = Lerp(aA.knee[s], aB.knee[s], aW);
    out.ankle[s] = Lerp(aA.ankle[s], aB.ankle[s], aW);
    out.shoulder[s] = Lerp(aA.shoulder[s], aB.shoulder[s], aW);
    out.elbow[s] = Lerp(aA.elbow[s], aB.elbow[s], aW);
    out.wrist[s] = Lerp(aA.wrist[s], aB.wrist[s], aW);
  }
  out.trunk = Lerp(aA.trunk, aB.trunk, aW);
  out.neck = Lerp(aA.neck, aB.neck, aW);
  return out;
}

// Legs and arms of a cyclic gait at the right leg's phase (left: +0.5).
JointAngles GaitAngles(double aRightPhase, bool aStairs) {
  JointAngles a;
  for (int s = 0; s < 2; ++s) {
    const double phase = aRightPhase + (s == 0 ? 0.5 : 0.0);
    a.hip[s] = (aStairs ? StairHipFlexion() : NormalHipFlexion()).AngleDeg(phase);
    a.knee[s] = (aStairs ? StairKneeFlexion() : NormalKneeFlexion()).AngleDeg(phase);
    a.ankle[s] = (aStairs ? StairAnkleDorsiflexion() : NormalAnkleDorsiflexion()).AngleDeg(phase);
    a.shoulder[s] = WalkShoulderFlexion().AngleDeg(phase);
    a.elbow[s] = WalkElbowFlexion().AngleDeg(phase);
  }
  return a;
}

// Sit-to-stand at aRise (0 seated .. 1 standing), after the phases of
//   M. Schenkman et al., "Whole-body movements during rising to standing
//   from sitting", Phys. Ther. 70(10):638-648, 1990:
// flexion momentum (trunk leans forward ~40 deg, hips and knees stay at
// ~90 deg) until seat-off at ~35 %, then extension of hips, knees and trunk
// to upright, the knees lagging the hips. The feet stay flat (ankle =
// knee - hip), so the shank tilts forward (dorsiflexion) while rising.
JointAngles SitToStandAngles(double aRise) {
  constexpr double kSeatOff = 0.35;
  JointAngles a;
  const double lean = Smoothstep(aRise / kSeatOff);
  const double extend = Smoothstep((aRise - kSeatOff) / (1.0 - kSeatOff));
  const double kneeExtend = Smoothstep((aRise - 0.40) / 0.60);
  a.trunk = 40.0 * lean * (1.0 - extend);
  for (int s = 0; s < 2; ++s) {
    a.hip[s] = 90.0 * (1.0 - extend);
    a.knee[s] = 90.0 * (1.0 - kneeExtend);
    a.ankle[s] = a.knee[s] - a.hip[s];
  }
  return a;
}

Eigen::Vector3d Axis(RotationAxis aAxis) {
  switch (aAxis) {
    case RotationAxis::kRoll:
      return Eigen::Vector3d::UnitX();
    case RotationAxis::kPitch:
      return Eigen::Vector3d::UnitY();
    default:
      return Eigen::Vector3d::UnitZ();
  }
}

// Uniformly distributed rotation (K. Shoemake, "Uniform random rotations",
// Graphics Gems III, 1992).
Eigen::Quaterniond RandomRotation(Rng& aRng) {
  const double u1 = aRng.NextDouble(), u2 = aRng.NextDouble(), u3 = aRng.NextDouble();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::sin(2 * M_PI * u2), a * std::cos(2 * M_PI * u2), b * std::sin(2 * M_PI * u3),
                            b * std::cos(2 * M_PI * u3));
}

}  // namespace

BodyModel::Plan::Plan(const BodyDimensions& aDimensions, const WalkParams& aWalk) : mDimensions(aDimensions) {
  Step walk;
  walk.step.kind = MotionKind::kWalk;
  walk.step.cadenceStepsPerMin = aWalk.cadenceStepsPerMin;
  walk.step.speedMps = aWalk.speedMps;
  walk.seconds = std::numeric_limits<double>::infinity();
  mSteps.push_back(walk);
}

BodyModel::Plan::Plan(const BodyDimensions& aDimensions, const MotionScript& aScript) : mDimensions(aDimensions) {
  for (const MotionStep& step : aScript.steps) Add(step, aScript.seed);
  if (mSteps.empty()) {
    MotionStep stand;
    Add(stand, aScript.seed);
  }
}

void BodyModel::Plan::Add(const MotionStep& aStep, uint64_t aSeed) {
  Step step;
  step.step = aStep;
  step.seconds = MotionStepSeconds(aStep);
  if (aStep.kind == MotionKind::kStairs) {
    // The feet stand on different stairs, so the lowest-foot contact of
    // level walking would switch feet with a jump; the pelvis instead rises
    // steadily at the stair gait's mean height (no vertical bobbing).
    constexpr int kSamples = 200;
    for (int i = 0; i < kSamples; ++i) {
      BodyPose pose;
      pose.angles = GaitAngles(static_cast<double>(i) / kSamples, true);
      step.stairPelvisZ += GroundedZ(pose, 0.0) / kSamples;
    }
  }
  if (aStep.kind == MotionKind::kCalibration) {
    Rng rng(aSeed, 0x6ca1 + mSteps.size());
    step.targets.push_back(Eigen::Quaterniond::Identity());
    for (int i = 0; i < aStep.rotations; ++i) step.targets.push_back(RandomRotation(rng));
  }
  if (!mSteps.empty()) {
    const Step& previous = mSteps.back();
    step.start = previous.start + previous.seconds;
    step.blend = std::min(kMotionBlendSeconds, 0.5 * step.seconds);
    // Where the previous motion, carried on through half the cross-fade, is.
    step.origin = StepPose(previous, previous.seconds + 0.5 * step.blend).pelvisPosition;
    step.groundZ = previous.groundZ;
    if (previous.step.kind == MotionKind::kStairs) {
      step.groundZ += previous.step.stairs * previous.step.stepHeightM;
    }
  } else {
    step.origin = Eigen::Vector3d(0, 0, 0);
  }
  mSteps.push_back(step);
  // A grounded first step starts with the pelvis at standing height.
  if (mSteps.size() == 1) mSteps[0].origin.z() = GroundedZ(BodyPose{}, 0.0);
}

double BodyModel::Plan::GroundedZ(const BodyPose& aPose, double aGroundZ) const {
  // Heel and toe of each foot, in the foot frame: the sole is AnkleHeight
  // below the ankle; heel 0.25 and toe 0.75 of the foot length either side.
  // A soft minimum (log-sum-exp over kContactSoftnessM) instead of the hard
  // one: the hard minimum switches contact point with a jump in vertical
  // velocity, i.e. an unbounded acceleration spike at the pelvis. The soft
  // one lies at most kContactSoftnessM x ln 4 below the true lowest point.
  constexpr double kScaleM = kContactSoftnessM;
  BodyPose relative = aPose;
  relative.pelvisPosition = Eigen::Vector3d::Zero();
  const double h = mDimensions.AnkleHeightM();
  const double l = mDimensions.FootM();
  double z[4];
  int n = 0;
  for (Segment foot : {Segment::kLeftFoot, Segment::kRightFoot}) {
    for (double x : {-0.25 * l, 0.75 * l}) {
      z[n++] = PointPositionIn(mDimensions, relative, Placement{foot, Eigen::Vector3d(x, 0, -h)}).z();
    }
  }
  const double lowest = std::min(std::min(z[0], z[1]), std::min(z[2], z[3]));
  double sum = 0.0;
  for (double value : z) sum += std::exp(-(value - lowest) / kScaleM);
  return aGroundZ - (lowest - kScaleM * std::log(sum));
}

BodyPose BodyModel::Plan::StepPose(const Step& aStep, double aLocal) const {
  const MotionStep& m = aStep.step;
  BodyPose pose;
  pose.pelvisPosition = aStep.origin;
  // Feet where the neutral stance put them (mean ankle x).
  auto keepFeet = [&] {
    BodyPose relative = pose;
    relative.pelvisPosition = Eigen::Vector3d::Zero();
    const double ankles =
        0.5 * (PointPositionIn(mDimensions, relative, Placement{Segment::kLeftFoot, Eigen::Vector3d::Zero()}).x() +
               PointPositionIn(mDimensions, relative, Placement{Segment::kRightFoot, Eigen::Vector3d::Zero()}).x());
    pose.pelvisPosition.x() = aStep.origin.x() - ankles;
    pose.pelvisPosition.z() = GroundedZ(pose, aStep.groundZ);
  };
  switch (m.kind) {
    case MotionKind::kStand:
      keepFeet();
      break;
    case MotionKind::kWalk: {
      const double stride = 120.0 / m.cadenceStepsPerMin;
      const double phase = aLocal / stride;
      pose.angles = GaitAngles(phase - std::floor(phase), false);
      pose.pelvisPosition.x() = aStep.origin.x() + m.speedMps * aLocal;
      pose.pelvisPosition.z() = GroundedZ(pose, aStep.groundZ);
      break;
    }
    case MotionKind::kStairs: {
      // One stair per step: the pelvis climbs one riser and moves one tread
      // forward per step period.
      const double stepPeriod = 60.0 / m.cadenceStepsPerMin;
      const double phase = aLocal / (2.0 * stepPeriod);
      const double climbed = aLocal / stepPeriod;
      pose.angles = GaitAngles(phase - std::floor(phase), true);
      pose.pelvisPosition.x() = aStep.origin.x() + m.stepDepthM * climbed;
      pose.pelvisPosition.z() = aStep.groundZ + aStep.stairPelvisZ + m.stepHeightM * climbed;
      break;
    }
    case MotionKind::kSitToStand:
      pose.angles = SitToStandAngles((aLocal - m.sitSeconds) / m.riseSeconds);
      keepFeet();
      break;
    case MotionKind::kGoniometer: {
      const int targets = static_cast<int>(std::floor(m.maxDeg / m.stepDeg + 1e-9)) + 1;
      const int total = targets * m.repetitions;
      const int index = std::clamp(static_cast<int>(std::floor(aLocal / m.holdSeconds)), 0, total - 1);
      const double target = (index % targets) * m.stepDeg;
      const double from = index == 0 ? 0.0 : ((index - 1) % targets) * m.stepDeg;
      const double w = Smoothstep((aLocal - index * m.holdSeconds) / m.transitionSeconds);
      pose.pelvisOrientation = Eigen::Quaterniond(Eigen::AngleAxisd(Lerp(from, target, w) * kDegToRad, Axis(m.axis)));
      break;
    }
    case MotionKind::kCalibration: {
      const double period = m.transitionSeconds + m.holdSeconds;
      const int last = static_cast<int>(aStep.targets.size()) - 1;
      const int index = std::clamp(static_cast<int>(std::floor(aLocal / period)), 0, last - 1);
      const double w = aLocal >= period * last ? 1.0 : Smoothstep((aLocal - index * period) / m.transitionSeconds);
      pose.pelvisOrientation = aStep.targets[static_cast<size_t>(index)].slerp(w, aStep.targets[static_cast<size_t>(index) + 1]);
      break;
    }
  }
  return pose;
}

size_t BodyModel::Plan::StepAt(double aT) const {
  size_t i = 0;
  while (i + 1 < mSteps.size() && aT >= mSteps[i + 1].start) ++i;
  return i;
}

BodyPose BodyModel::Plan::PoseAt(double aT) const {
  const size_t i = StepAt(aT);
  const Step& step = mSteps[i];
  const double local = aT - step.start;
  BodyPose pose = StepPose(step, local);
  if (i == 0 || local >= step.blend) return pose;
  const Step& previous = mSteps[i - 1];
  const BodyPose before = StepPose(previous, previous.seconds + local);
  const double w = Smoothstep(local / step.blend);
  BodyPose mixed;
  mixed.angles = Mix(before.angles, pose.angles, w);
  mixed.pelvisOrientation = before.pelvisOrientation.slerp(w, pose.pelvisOrientation);
  mixed.pelvisPosition = before.pelvisPosition + (pose.pelvisPosition - before.pelvisPosition) * w;
  return mixed;
}

double BodyModel::Plan::RightPhase(double aT) const {
  const Step& step = mSteps[StepAt(aT)];
  const double local = aT - step.start;
  double cycles = 0.0;
  if (step.step.kind == MotionKind::kWalk) {
    cycles = local * step.step.cadenceStepsPerMin / 120.0;
  } else if (step.step.kind == MotionKind::kStairs) {
    cycles = local * step.step.cadenceStepsPerMin / 120.0;
  } else {
    return 0.0;
  }
  return cycles - std::floor(cycles);
}

double BodyModel::Plan::Seconds() const { return mSteps.back().start + mSteps.back().seconds; }

}  // namespace bsn::sim
