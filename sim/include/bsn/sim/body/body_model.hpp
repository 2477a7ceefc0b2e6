// The body: 15 segments (pelvis, trunk, head, and per side upper arm,
// forearm, hand, thigh, shank, foot) in a kinematic tree rooted at the
// pelvis, posed by joint angles in the sagittal plane and driven either by
// level walking (the legacy constructor) or by a motion script
// (motion_script.hpp). Earth frame as in node/truth: x north (the walking
// direction), y west (the subject's left), z up. Each segment's frame is
// the pelvis frame (x forward, y left, z up) rotated by the joint angles on
// the way from the pelvis, so a sensor strapped to it with identity
// mounting has that orientation. Leg and arm segments hang down from their
// proximal joint (-z), trunk and head stand up from theirs (+z).
//
// Pelvis height (walking, standing, sit-to-stand): the lowest foot point
// (heel or toe) of the two legs rests on the floor (z = 0, or the landing
// the stairs led to), through a soft minimum over kContactSoftnessM so the
// vertical velocity is continuous. On stairs the pelvis rises one riser per
// step at the stair gait's mean height (the feet are on different stairs). Walking moves the pelvis forward at the
// walking speed; standing up keeps the feet where they are. The goniometer
// and calibration steps turn the whole body (a rig) about the pelvis point.
// Not modelled: pelvic tilt, rotation and obliquity, frontal/transverse
// joint angles, trunk sway, foot roll-over (the stance foot may slide a few
// cm per step since the forward speed is imposed).
#pragma once

#include <memory>

#include <Eigen/Geometry>

#include "bsn/node/truth/truth_to_sensors.hpp"
#include "bsn/sim/body/motion_script.hpp"

namespace bsn::sim {

enum class Segment : int {
  kPelvis = 0,
  kLeftThigh,
  kLeftShank,
  kLeftFoot,
  kRightThigh,
  kRightShank,
  kRightFoot,
  kTrunk,
  kHead,
  kLeftUpperArm,
  kLeftForearm,
  kLeftHand,
  kRightUpperArm,
  kRightForearm,
  kRightHand,
  kCount,
};
constexpr int kSegmentCount = static_cast<int>(Segment::kCount);

const char* SegmentName(Segment aSegment);
// "pelvis", "left_thigh", ...; returns false for an unknown name.
bool ParseSegment(const char* aName, Segment& aOut);

struct BodyDimensions {
  // Segment lengths as fractions of body height (Winter 1991, Table 3.1 /
  // Fig. 3.1 anthropometric proportions after Drillis & Contini: thigh
  // 0.245 H, shank 0.246 H, foot length 0.152 H, hip width 0.191 H, hip
  // joint to shoulder 0.818 - 0.530 H, shoulder width 0.259 H, shoulder to
  // vertex 0.182 H, upper arm 0.186 H, forearm 0.146 H, hand 0.108 H).
  double heightM = 1.75;
  double ThighM() const { return 0.245 * heightM; }
  double ShankM() const { return 0.246 * heightM; }
  double FootM() const { return 0.152 * heightM; }
  double HipWidthM() const { return 0.191 * heightM; }
  double AnkleHeightM() const { return 0.039 * heightM; }  // ankle joint above the sole
  double TrunkM() const { return 0.288 * heightM; }        // hip joints to the shoulder line
  double ShoulderWidthM() const { return 0.259 * heightM; }
  double HeadM() const { return 0.182 * heightM; }  // shoulder line to the vertex
  double UpperArmM() const { return 0.186 * heightM; }
  double ForearmM() const { return 0.146 * heightM; }
  double HandM() const { return 0.108 * heightM; }
};

struct WalkParams {
  double cadenceStepsPerMin = 110.0;  // normal adult ~100-120 (Perry 2010)
  double speedMps = 1.3;              // normal adult ~1.2-1.4 m/s
};

// A point fixed to a segment, in the segment frame (metres from the
// segment's proximal joint; x forward, y left, z up).
struct Placement {
  Segment segment = Segment::kPelvis;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
};

// Joint angles in degrees, [0] left, [1] right. Signs: hip flexion +
// (thigh forward), knee flexion + (shank backward), ankle dorsiflexion +
// (toes up), shoulder flexion + (arm forward), elbow flexion + (forearm
// forward), wrist flexion + (hand forward), trunk and neck flexion +
// (forward lean).
struct JointAngles {
  double hip[2] = {0, 0};
  double knee[2] = {0, 0};
  double ankle[2] = {0, 0};
  double shoulder[2] = {0, 0};
  double elbow[2] = {0, 0};
  double wrist[2] = {0, 0};
  double trunk = 0;
  double neck = 0;
};

struct BodyPose {
  Eigen::Vector3d pelvisPosition = Eigen::Vector3d::Zero();  // mid-hip point, earth frame
  Eigen::Quaterniond pelvisOrientation = Eigen::Quaterniond::Identity();
  JointAngles angles;
};

class BodyModel {
 public:
  // Scale of the soft foot-ground contact (see the file comment): the feet
  // float at most kContactSoftnessM x ln 4 = 2.8 cm above the ground at the
  // contact switch; smaller values raise the pelvis acceleration peaks.
  static constexpr double kContactSoftnessM = 0.02;

  // Level walking from time 0 on (the legacy lower-body-7 body).
  BodyModel(const BodyDimensions& aDimensions, const WalkParams& aWalk);
  // Driven by a motion script from time 0 (an empty script stands still).
  BodyModel(const BodyDimensions& aDimensions, const MotionScript& aScript);

  // The whole pose at aT.
  BodyPose PoseAt(double aT) const;
  // Phase 0..1 of the right leg's gait cycle at aT (left leg: +0.5) while
  // walking or climbing stairs; 0 otherwise.
  double RightPhase(double aT) const;
  // Sagittal pitch (rad, + = distal end forward for a hanging segment) of
  // a segment relative to the pelvis at aT.
  double SegmentPitch(Segment aSegment, double aT) const;
  Eigen::Quaterniond SegmentOrientation(Segment aSegment, double aT) const;
  // Earth-frame position of a point on a segment at aT.
  Eigen::Vector3d PointPosition(const Placement& aPlacement, double aT) const;
  // Pelvis (mid-hip) position at aT.
  Eigen::Vector3d PelvisPosition(double aT) const;
  // The true motion of a sensor at aPlacement (identity mounting), ready
  // for node::ComputeSensorFrame / SimulatedMarg::Sample.
  node::TruthState SensorTruth(const Placement& aPlacement, double aT) const;
  // Knee flexion (deg) from thigh and shank orientations: the pitch of the
  // shank relative to the thigh, as a host computes it from decoded
  // quaternions (positive = flexed).
  static double KneeFlexionDeg(const Eigen::Quaterniond& aThigh, const Eigen::Quaterniond& aShank);

  // Forward kinematics of a pose: a segment's orientation and a point's
  // earth position.
  static Eigen::Quaterniond SegmentOrientationIn(const BodyPose& aPose, Segment aSegment);
  static Eigen::Vector3d PointPositionIn(const BodyDimensions& aDimensions, const BodyPose& aPose,
                                         const Placement& aPlacement);

  const BodyDimensions& Dimensions() const { return mDimensions; }
  // The legacy walk's stride (walking constructor).
  double StridePeriodS() const { return 120.0 / mWalk.cadenceStepsPerMin; }
  // Seconds the script lasts (infinite if its last step runs to the end).
  double ScriptSeconds() const;

  class Plan;  // the compiled script (motion_plan.cpp)

 private:
  BodyDimensions mDimensions;
  WalkParams mWalk;
  std::shared_ptr<const Plan> mPlan;
};

}  // namespace bsn::sim
