// Forward kinematics of the 15-segment body; the motion comes from the
// compiled plan (motion_plan.hpp).
#include "bsn/sim/body/body_model.hpp"

#include <cmath>
#include <cstring>

#include "motion_plan.hpp"

namespace bsn::sim {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
const char* const kSegmentNames[] = {"pelvis",         "left_thigh",   "left_shank",    "left_foot",
                                     "right_thigh",    "right_shank",  "right_foot",    "trunk",
                                     "head",           "left_upper_arm", "left_forearm", "left_hand",
                                     "right_upper_arm", "right_forearm", "right_hand"};
static_assert(sizeof(kSegmentNames) / sizeof(kSegmentNames[0]) == kSegmentCount, "a name per segment");

// Rotation about -y by aPitch (rad): + pitch moves a hanging segment's
// distal end forward (+x).
Eigen::Quaterniond PitchRotation(double aPitch) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(-aPitch, Eigen::Vector3d::UnitY()));
}

// Side index of a limb segment into JointAngles: 0 left, 1 right.
int Side(Segment aSegment) {
  switch (aSegment) {
    case Segment::kLeftThigh:
    case Segment::kLeftShank:
    case Segment::kLeftFoot:
    case Segment::kLeftUpperArm:
    case Segment::kLeftForearm:
    case Segment::kLeftHand:
      return 0;
    default:
      return 1;
  }
}

// The segment's pitch relative to the pelvis (rad), i.e. the sum of the
// joint rotations on the way from the pelvis (all about the same axis).
double RelativePitch(const JointAngles& aAngles, Segment aSegment) {
  const int s = Side(aSegment);
  const double legs[] = {aAngles.hip[s], aAngles.hip[s] - aAngles.knee[s],
                         aAngles.hip[s] - aAngles.knee[s] + aAngles.ankle[s]};
  const double arms[] = {-aAngles.trunk + aAngles.shoulder[s], -aAngles.trunk + aAngles.shoulder[s] + aAngles.elbow[s],
                         -aAngles.trunk + aAngles.shoulder[s] + aAngles.elbow[s] + aAngles.wrist[s]};
  switch (aSegment) {
    case Segment::kPelvis:
      return 0.0;
    case Segment::kLeftThigh:
    case Segment::kRightThigh:
      return legs[0] * kDegToRad;
    case Segment::kLeftShank:
    case Segment::kRightShank:
      return legs[1] * kDegToRad;
    case Segment::kLeftFoot:
    case Segment::kRightFoot:
      return legs[2] * kDegToRad;
    case Segment::kTrunk:
      return -aAngles.trunk * kDegToRad;
    case Segment::kHead:
      return -(aAngles.trunk + aAngles.neck) * kDegToRad;
    case Segment::kLeftUpperArm:
    case Segment::kRightUpperArm:
      return arms[0] * kDegToRad;
    case Segment::kLeftForearm:
    case Segment::kRightForearm:
      return arms[1] * kDegToRad;
    default:
      return arms[2] * kDegToRad;
  }
}

}  // namespace

const char* SegmentName(Segment aSegment) { return kSegmentNames[static_cast<int>(aSegment)]; }

bool ParseSegment(const char* aName, Segment& aOut) {
  for (int i = 0; i < kSegmentCount; ++i) {
    if (std::strcmp(aName, kSegmentNames[i]) == 0) {
      aOut = static_cast<Segment>(i);
      return true;
    }
  }
  return false;
}

BodyModel::BodyModel(const BodyDimensions& aDimensions, const WalkParams& aWalk)
    : mDimensions(aDimensions), mWalk(aWalk), mPlan(std::make_shared<const Plan>(aDimensions, aWalk)) {}

BodyModel::BodyModel(const BodyDimensions& aDimensions, const MotionScript& aScript)
    : mDimensions(aDimensions), mPlan(std::make_shared<const Plan>(aDimensions, aScript)) {}

BodyPose BodyModel::PoseAt(double aT) const { return mPlan->PoseAt(aT); }

double BodyModel::RightPhase(double aT) const { return mPlan->RightPhase(aT); }

double BodyModel::ScriptSeconds() const { return mPlan->Seconds(); }

double BodyModel::SegmentPitch(Segment aSegment, double aT) const {
  return RelativePitch(PoseAt(aT).angles, aSegment);
}

Eigen::Quaterniond BodyModel::SegmentOrientationIn(const BodyPose& aPose, Segment aSegment) {
  // All joints turn about the pelvis' y axis, so the chain's product is the
  // pelvis orientation times one pitch rotation.
  return aPose.pelvisOrientation * PitchRotation(RelativePitch(aPose.angles, aSegment));
}

Eigen::Vector3d BodyModel::PointPositionIn(const BodyDimensions& aDimensions, const BodyPose& aPose,
                                           const Placement& aPlacement) {
  const BodyDimensions& d = aDimensions;
  const Segment s = aPlacement.segment;
  const Eigen::Quaterniond& pelvis = aPose.pelvisOrientation;
  auto orientation = [&](Segment aSegment) { return SegmentOrientationIn(aPose, aSegment); };
  const Eigen::Vector3d down(0, 0, -1);
  const double side = Side(s) == 0 ? 0.5 : -0.5;
  Eigen::Vector3d joint = aPose.pelvisPosition;  // proximal joint of s, earth frame
  switch (s) {
    case Segment::kPelvis:
    case Segment::kTrunk:
      break;
    case Segment::kHead:
      joint += orientation(Segment::kTrunk) * Eigen::Vector3d(0, 0, d.TrunkM());
      break;
    case Segment::kLeftThigh:
    case Segment::kRightThigh:
    case Segment::kLeftShank:
    case Segment::kRightShank:
    case Segment::kLeftFoot:
    case Segment::kRightFoot: {
      const bool left = Side(s) == 0;
      const Segment thigh = left ? Segment::kLeftThigh : Segment::kRightThigh;
      const Segment shank = left ? Segment::kLeftShank : Segment::kRightShank;
      joint += pelvis * Eigen::Vector3d(0, side * d.HipWidthM(), 0);  // hip
      if (s == thigh) break;
      joint += orientation(thigh) * (down * d.ThighM());  // knee
      if (s == shank) break;
      joint += orientation(shank) * (down * d.ShankM());  // ankle
      break;
    }
    default: {
      const bool left = Side(s) == 0;
      const Segment upper = left ? Segment::kLeftUpperArm : Segment::kRightUpperArm;
      const Segment fore = left ? Segment::kLeftForearm : Segment::kRightForearm;
      joint += orientation(Segment::kTrunk) * Eigen::Vector3d(0, side * d.ShoulderWidthM(), d.TrunkM());  // shoulder
      if (s == upper) break;
      joint += orientation(upper) * (down * d.UpperArmM());  // elbow
      if (s == fore) break;
      joint += orientation(fore) * (down * d.ForearmM());  // wrist
      break;
    }
  }
  return joint + orientation(s) * aPlacement.offset;
}

Eigen::Quaterniond BodyModel::SegmentOrientation(Segment aSegment, double aT) const {
  return SegmentOrientationIn(PoseAt(aT), aSegment);
}

Eigen::Vector3d BodyModel::PelvisPosition(double aT) const { return PoseAt(aT).pelvisPosition; }

Eigen::Vector3d BodyModel::PointPosition(const Placement& aPlacement, double aT) const {
  return PointPositionIn(mDimensions, PoseAt(aT), aPlacement);
}

node::TruthState BodyModel::SensorTruth(const Placement& aPlacement, double aT) const {
  // One pose per instant for both the orientation and the position.
  const double h = 1e-3;
  const BodyPose before = PoseAt(aT - h), now = PoseAt(aT), after = PoseAt(aT + h);
  const Segment s = aPlacement.segment;
  return node::TruthFromSamples(SegmentOrientationIn(before, s), SegmentOrientationIn(now, s),
                                SegmentOrientationIn(after, s), PointPositionIn(mDimensions, before, aPlacement),
                                PointPositionIn(mDimensions, now, aPlacement), PointPositionIn(mDimensions, after, aPlacement), h);
}

double BodyModel::KneeFlexionDeg(const Eigen::Quaterniond& aThigh, const Eigen::Quaterniond& aShank) {
  // Shank relative to thigh; its rotation about the thigh's y axis, with
  // flexion = the shank's distal end moving backwards (+ rotation about y).
  const Eigen::Quaterniond relative = aThigh.conjugate() * aShank;
  const Eigen::Vector3d axis = relative.coeffs().head<3>();
  const double angle = 2.0 * std::atan2(axis.y(), relative.w());
  return angle / kDegToRad;
}

}  // namespace bsn::sim
