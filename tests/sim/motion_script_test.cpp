// Motion scripts drive the body as the steps say: the goniometer holds the
// commanded angles, sitting-to-standing takes the knee from ~90 deg to 0
// with the feet in place, stairs lift the pelvis one riser per step, the
// arms swing against the legs, calibration rotations are seeded, and the
// cross-fades between steps leave no acceleration impulse.
#include <gtest/gtest.h>

#include <cmath>

#include "bsn/sim/body/body_model.hpp"
#include "bsn/sim/body/gait_profile.hpp"

namespace bsn::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

MotionStep Stand(double aSeconds) {
  MotionStep step;
  step.kind = MotionKind::kStand;
  step.durationS = aSeconds;
  return step;
}

BodyModel Model(std::vector<MotionStep> aSteps, uint64_t aSeed = 1) {
  MotionScript script;
  script.steps = std::move(aSteps);
  script.seed = aSeed;
  return BodyModel(BodyDimensions{}, script);
}

double AngleBetweenDeg(const Eigen::Quaterniond& aA, const Eigen::Quaterniond& aB) {
  return aA.angularDistance(aB) / kDeg;
}

TEST(MotionScriptTest, StandingBodyHasTheAnthropometricHeights) {
  const BodyModel body = Model({Stand(5.0)});
  const BodyDimensions d;
  const double hip = body.PelvisPosition(1.0).z();
  // Hip joint at ~0.530 H (Winter's 0.285 + 0.245), plus the soft contact's
  // float of at most kContactSoftnessM ln 4 above the sole.
  EXPECT_GT(hip, 0.530 * d.heightM - 0.01);
  EXPECT_LT(hip, 0.530 * d.heightM + BodyModel::kContactSoftnessM * std::log(4.0) + 0.01);
  const double vertex = body.PointPosition(Placement{Segment::kHead, Eigen::Vector3d(0, 0, d.HeadM())}, 1.0).z();
  EXPECT_NEAR(vertex - hip, (1.0 - 0.530) * d.heightM, 0.01);
  const double wrist = body.PointPosition(Placement{Segment::kRightHand, Eigen::Vector3d::Zero()}, 1.0).z();
  EXPECT_NEAR(wrist - hip, (0.485 - 0.530) * d.heightM, 0.01);  // Winter: wrist at 0.485 H
  // Shoulders a shoulder width apart, left on +y.
  const Eigen::Vector3d left = body.PointPosition(Placement{Segment::kLeftUpperArm, Eigen::Vector3d::Zero()}, 1.0);
  const Eigen::Vector3d right = body.PointPosition(Placement{Segment::kRightUpperArm, Eigen::Vector3d::Zero()}, 1.0);
  EXPECT_NEAR(left.y() - right.y(), d.ShoulderWidthM(), 1e-9);
  // Still: no rate, no acceleration.
  const node::TruthState truth = body.SensorTruth(Placement{Segment::kTrunk, Eigen::Vector3d(0.1, 0, 0.3)}, 2.0);
  EXPECT_LT(truth.angularRateBody.norm(), 1e-9);
  EXPECT_LT(truth.accelerationEarth.norm(), 1e-6);
}

TEST(MotionScriptTest, GoniometerHoldsTheCommandedAngles) {
  MotionStep roll;
  roll.kind = MotionKind::kGoniometer;
  roll.axis = RotationAxis::kRoll;
  roll.stepDeg = 20.0;
  roll.maxDeg = 180.0;
  roll.holdSeconds = 10.0;
  MotionStep pitch = roll;
  pitch.axis = RotationAxis::kPitch;
  pitch.stepDeg = 10.0;
  pitch.maxDeg = 90.0;
  EXPECT_DOUBLE_EQ(MotionStepSeconds(roll), 100.0);  // 0, 20, ..., 180: ten holds of 10 s
  const BodyModel body = Model({Stand(5.0), roll, pitch});
  const Placement sensor{Segment::kPelvis, Eigen::Vector3d::Zero()};
  for (int k = 0; k <= 9; ++k) {
    // From 1 s after the step (the transition) to its end the angle holds.
    for (double into : {1.5, 5.0, 9.9}) {
      const double t = 5.0 + 10.0 * k + into;
      const Eigen::Quaterniond expected(Eigen::AngleAxisd(20.0 * k * kDeg, Eigen::Vector3d::UnitX()));
      EXPECT_LT(AngleBetweenDeg(body.SegmentOrientation(Segment::kPelvis, t), expected), 1e-6) << k << " " << into;
      EXPECT_LT(body.SensorTruth(sensor, t).angularRateBody.norm(), 1e-6);
    }
    // Mid-transition it is turning about x only.
    if (k > 0) {
      const Eigen::Vector3d rate = body.SensorTruth(sensor, 5.0 + 10.0 * k + 0.5).angularRateBody;
      EXPECT_GT(rate.x(), 0.2);
      EXPECT_LT(std::hypot(rate.y(), rate.z()), 1e-6);
    }
  }
  // Pitch steps of 10 deg about y, as Euler pitch (rotation about +y).
  for (int k = 1; k <= 9; ++k) {
    const double t = 105.0 + 10.0 * k + 5.0;
    const Eigen::Quaterniond expected(Eigen::AngleAxisd(10.0 * k * kDeg, Eigen::Vector3d::UnitY()));
    EXPECT_LT(AngleBetweenDeg(body.SegmentOrientation(Segment::kPelvis, t), expected), 1e-6) << k;
  }
}

TEST(MotionScriptTest, SitToStandTakesTheKneeFrom90To0WithFeetInPlace) {
  MotionStep rise;
  rise.kind = MotionKind::kSitToStand;
  rise.sitSeconds = 3.0;
  rise.riseSeconds = 2.0;
  const BodyModel body = Model({Stand(2.0), rise, Stand(3.0)});
  auto knee = [&](double aT) {
    return BodyModel::KneeFlexionDeg(body.SegmentOrientation(Segment::kLeftThigh, aT),
                                     body.SegmentOrientation(Segment::kLeftShank, aT));
  };
  const Placement ankle{Segment::kRightFoot, Eigen::Vector3d::Zero()};
  const double seatedHip = body.PelvisPosition(4.0).z();
  EXPECT_NEAR(knee(4.0), 90.0, 1e-6);   // seated
  EXPECT_NEAR(knee(5.6), 90.0, 1e-6);   // leaning forward before seat-off (35 % of the rise)
  EXPECT_NEAR(knee(7.5), 0.0, 1e-6);    // standing
  // Seated, the hip is at knee height (thigh horizontal); standing, a
  // thigh length higher.
  EXPECT_NEAR(body.PelvisPosition(7.5).z() - seatedHip, BodyDimensions{}.ThighM(), 0.01);
  double previous = 1e9;
  const double ankleX = body.PointPosition(ankle, 4.0).x();
  for (double t = 5.0; t <= 7.0; t += 0.01) {
    EXPECT_LE(knee(t), previous + 1e-9) << t;  // extends monotonically
    previous = knee(t);
    EXPECT_NEAR(body.PointPosition(ankle, t).x(), ankleX, 0.005) << t;  // feet stay put
    // Foot flat on the floor: the foot segment does not pitch.
    EXPECT_NEAR(body.SegmentPitch(Segment::kRightFoot, t), 0.0, 1e-9);
  }
}

TEST(MotionScriptTest, StairsRaiseThePelvisOneRiserPerStep) {
  MotionStep stairs;
  stairs.kind = MotionKind::kStairs;
  stairs.stairs = 8;
  stairs.cadenceStepsPerMin = 90.0;
  stairs.stepHeightM = 0.17;
  stairs.stepDepthM = 0.28;
  const double step = 60.0 / 90.0;
  EXPECT_DOUBLE_EQ(MotionStepSeconds(stairs), 8 * step);
  const BodyModel body = Model({Stand(2.0), stairs, Stand(3.0)});
  // A whole gait cycle (two steps) after any instant past the cross-fade:
  // two risers up and two treads forward.
  for (double t = 3.0; t < 2.0 + 6 * step; t += 0.05) {
    const Eigen::Vector3d a = body.PelvisPosition(t), b = body.PelvisPosition(t + 2 * step);
    EXPECT_NEAR(b.z() - a.z(), 2 * 0.17, 1e-9) << t;
    EXPECT_NEAR(b.x() - a.x(), 2 * 0.28, 1e-9) << t;
  }
  // Standing at the top: eight risers above standing on the ground floor.
  const double top = 2.0 + 8 * step + 2.0;
  EXPECT_NEAR(body.PelvisPosition(top).z() - body.PelvisPosition(1.0).z(), 8 * 0.17, 1e-9);
  // The stance knee flexes far more than in level walking (peak ~90 deg).
  double peak = 0.0;
  for (double t = 3.0; t < 3.0 + 2 * step; t += 0.005) {
    peak = std::max(peak, BodyModel::KneeFlexionDeg(body.SegmentOrientation(Segment::kRightThigh, t),
                                                    body.SegmentOrientation(Segment::kRightShank, t)));
  }
  EXPECT_NEAR(peak, StairKneeFlexion().MaxDeg(), 1.0);
  EXPECT_GT(peak, 80.0);
}

TEST(MotionScriptTest, ArmsSwingAgainstTheLegs) {
  MotionStep walk;
  walk.kind = MotionKind::kWalk;
  walk.durationS = 10.0;
  const BodyModel body = Model({walk});
  double crossSum = 0.0, thighSq = 0.0, armSq = 0.0;
  for (double t = 0.0; t < 4.0; t += 0.01) {
    const double thigh = body.SegmentPitch(Segment::kRightThigh, t);
    const double arm = body.SegmentPitch(Segment::kRightUpperArm, t);
    crossSum += thigh * arm;
    thighSq += thigh * thigh;
    armSq += arm * arm;
  }
  // Strongly anti-correlated (arm back when the same leg is forward).
  EXPECT_LT(crossSum / std::sqrt(thighSq * armSq), -0.5);
  // Total arc of the shoulder ~30 deg (Perry & Burnfield, ch. 8).
  EXPECT_NEAR(WalkShoulderFlexion().MaxDeg() - WalkShoulderFlexion().MinDeg(), 30.0, 3.0);
}

TEST(MotionScriptTest, CalibrationRotationsAreSeeded) {
  MotionStep calibration;
  calibration.kind = MotionKind::kCalibration;
  calibration.rotations = 6;
  calibration.holdSeconds = 2.0;
  calibration.transitionSeconds = 1.0;
  EXPECT_DOUBLE_EQ(MotionStepSeconds(calibration), 18.0);
  const BodyModel a = Model({Stand(1.0), calibration}, 5);
  const BodyModel b = Model({Stand(1.0), calibration}, 5);
  const BodyModel c = Model({Stand(1.0), calibration}, 6);
  double spread = 0.0;
  for (int k = 1; k <= 6; ++k) {
    const double t = 1.0 + 3.0 * k - 0.5;  // held
    const Eigen::Quaterniond qa = a.SegmentOrientation(Segment::kPelvis, t);
    EXPECT_LT(AngleBetweenDeg(qa, b.SegmentOrientation(Segment::kPelvis, t)), 1e-12);
    EXPECT_GT(AngleBetweenDeg(qa, c.SegmentOrientation(Segment::kPelvis, t)), 1.0);
    EXPECT_LT(a.SensorTruth(Placement{Segment::kPelvis, Eigen::Vector3d::Zero()}, t).angularRateBody.norm(), 1e-6);
    spread += AngleBetweenDeg(qa, a.SegmentOrientation(Segment::kPelvis, t - 3.0));
  }
  EXPECT_GT(spread / 6.0, 30.0);  // really different orientations in turn
}

TEST(MotionScriptTest, StepChangesLeaveNoAccelerationImpulse) {
  MotionStep walk;
  walk.kind = MotionKind::kWalk;
  walk.durationS = 4.0;
  MotionStep stairs;
  stairs.kind = MotionKind::kStairs;
  stairs.stairs = 4;
  MotionStep rise;
  rise.kind = MotionKind::kSitToStand;
  const BodyModel body = Model({Stand(1.0), walk, Stand(1.0), stairs, Stand(1.0), rise, Stand(2.0)});
  // The feet are left out: their heel-strike peaks (the soft ground
  // contact switching to the other foot, ~20 g) belong to the gait itself.
  double peak = 0.0;
  for (int s = 0; s < kSegmentCount; ++s) {
    const Segment segment = static_cast<Segment>(s);
    if (segment == Segment::kLeftFoot || segment == Segment::kRightFoot) continue;
    const Placement sensor{segment, Eigen::Vector3d(0.05, 0, 0)};
    for (double t = 0.01; t < 16.0; t += 0.002) {
      peak = std::max(peak, body.SensorTruth(sensor, t).accelerationEarth.norm());
    }
  }
  // A position or velocity jump at a step change would give 10^2..10^3
  // m/s^2 through the 1 ms differences.
  std::printf("peak acceleration off the feet: %.1f m/s^2\n", peak);
  EXPECT_LT(peak, 60.0);  // shanks in stair ascent: ~4 g
  EXPECT_GT(peak, 3.0);
}

}  // namespace
}  // namespace bsn::sim
