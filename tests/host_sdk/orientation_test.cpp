// Orientation conversions (seed eq. 3.1-3.7, 3.32), the reference-frame
// change (eq. 4.1-4.2) and joint angles.
#include "bsn/host/orientation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "bsn/host/events.hpp"

#include "bsn/host/reference_frame.hpp"

namespace bsn::host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

void ExpectDcmNear(const Dcm& aA, const Dcm& aB, double aTol) {
  for (size_t i = 0; i < 9; ++i) {
    EXPECT_NEAR(aA[i], aB[i], aTol) << "element " << i;
  }
}

// Hand-computed: yaw 90° about z maps sensor x to earth y: R21 = 1.
TEST(OrientationTest, YawNinetyDegreesHasExpectedDcm) {
  const Dcm r = EulerToDcm(EulerAngles{0, 0, 90 * kDeg});
  ExpectDcmNear(r, Dcm{0, -1, 0, 1, 0, 0, 0, 0, 1}, 1e-12);
  const Quaternion q = DcmToQuaternion(r);
  EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-12);
}

// Rz(psi) Ry(theta) Rx(phi) composed from the elementary matrices of eq. 3.2-3.4.
TEST(OrientationTest, EulerToDcmIsZYXProduct) {
  const double phi = 0.3, theta = -0.4, psi = 1.1;
  const Dcm rx = {1, 0, 0, 0, std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi)};
  const Dcm ry = {std::cos(theta), 0, std::sin(theta), 0, 1, 0, -std::sin(theta), 0, std::cos(theta)};
  const Dcm rz = {std::cos(psi), -std::sin(psi), 0, std::sin(psi), std::cos(psi), 0, 0, 0, 1};
  ExpectDcmNear(EulerToDcm(EulerAngles{phi, theta, psi}), Multiply(rz, Multiply(ry, rx)), 1e-12);
}

TEST(OrientationTest, EulerRoundTripWithinSeedRanges) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> rollYaw(-179.9 * kDeg, 179.9 * kDeg);
  std::uniform_real_distribution<double> pitch(-89.5 * kDeg, 89.5 * kDeg);
  for (int i = 0; i < 1000; ++i) {
    const EulerAngles e{rollYaw(rng), pitch(rng), rollYaw(rng)};
    const Dcm r = EulerToDcm(e);
    const EulerAngles back = DcmToEuler(r);
    EXPECT_NEAR(back.roll, e.roll, 1e-9);
    EXPECT_NEAR(back.pitch, e.pitch, 1e-9);
    EXPECT_NEAR(back.yaw, e.yaw, 1e-9);
    ExpectDcmNear(QuaternionToDcm(DcmToQuaternion(r)), r, 1e-12);
  }
}

TEST(OrientationTest, PitchBeyondNinetyFoldsIntoRange) {
  // Pitch 100° is the same rotation as pitch 80° with roll and yaw flipped.
  const EulerAngles e = DcmToEuler(EulerToDcm(EulerAngles{0, 100 * kDeg, 0}));
  EXPECT_NEAR(e.pitch, 80 * kDeg, 1e-9);
  EXPECT_NEAR(std::fabs(e.roll), kPi, 1e-9);
  EXPECT_NEAR(std::fabs(e.yaw), kPi, 1e-9);
}

TEST(OrientationTest, OrthonormaliseProjectsOntoRotation) {
  Dcm noisy = EulerToDcm(EulerAngles{0.2, 0.1, -0.5});
  noisy[0] += 0.01;
  noisy[4] -= 0.02;
  const Dcm r = Orthonormalise(noisy);
  ExpectDcmNear(Multiply(Transpose(r), r), kIdentityDcm, 1e-12);
  ExpectDcmNear(r, EulerToDcm(EulerAngles{0.2, 0.1, -0.5}), 0.02);
}

TEST(ReferenceFrameTest, CaptureStartsAtZero) {
  // Node mounted at roll 10°, pitch -5°, yaw 120°, with small noise at rest.
  const EulerAngles mount{10 * kDeg, -5 * kDeg, 120 * kDeg};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.5 * kDeg);
  ReferenceFrame frame;
  EXPECT_EQ(ReferenceFrame::kDefaultSamples, 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(frame.Ready());
    frame.AddSample(EulerToDcm(EulerAngles{mount.roll + noise(rng), mount.pitch + noise(rng), mount.yaw + noise(rng)}));
  }
  ASSERT_TRUE(frame.Ready());
  const Dcm ref = frame.Reference();
  ExpectDcmNear(Multiply(Transpose(ref), ref), kIdentityDcm, 1e-12);
  const EulerAngles atRest = DcmToEuler(frame.Apply(EulerToDcm(mount)));
  EXPECT_NEAR(atRest.roll, 0.0, 0.2 * kDeg);
  EXPECT_NEAR(atRest.pitch, 0.0, 0.2 * kDeg);
  EXPECT_NEAR(atRest.yaw, 0.0, 0.2 * kDeg);
  // A later yaw of the sensor by 30° about the earth vertical: DCM_SRL =
  // ref^T * Rz(30°) * ref, a 30° rotation.
  const Dcm moved = Multiply(EulerToDcm(EulerAngles{0, 0, 30 * kDeg}), EulerToDcm(mount));
  const Dcm srl = frame.Apply(moved);
  const double angle = std::acos(std::clamp((srl[0] + srl[4] + srl[8] - 1.0) / 2.0, -1.0, 1.0));
  EXPECT_NEAR(angle, 30 * kDeg, 0.3 * kDeg);
}

TEST(JointAngleTest, KneeFlexionFromThighAndShank) {
  // Both segments face the same heading; the shank pitched 40° further than
  // the thigh about the shared medio-lateral (y) axis: knee flexion 40°.
  const Dcm thigh = EulerToDcm(EulerAngles{0, 15 * kDeg, 70 * kDeg});
  const Dcm shank = Multiply(thigh, EulerToDcm(EulerAngles{0, 40 * kDeg, 0}));
  const EulerAngles knee = DcmToEuler(RelativeOrientation(thigh, shank));
  EXPECT_NEAR(knee.pitch, 40 * kDeg, 1e-9);
  EXPECT_NEAR(knee.roll, 0.0, 1e-9);
  EXPECT_NEAR(knee.yaw, 0.0, 1e-9);
}

}  // namespace
}  // namespace bsn::host

namespace bsn::host {
namespace {

// The decoder delivers the quaternion only; the angles and the matrix a
// consumer asks for must be what the seed's equations give on the DCM.
TEST(OrientationTest, SampleAnglesOnRequestEqualTheSeedEquationsOnItsDcm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    OrientationSample sample;
    sample.quaternion = NormaliseQuaternion(Quaternion{unit(rng), unit(rng), unit(rng), unit(rng)});
    const Dcm dcm = sample.ToDcm();
    EXPECT_EQ(dcm, UnitQuaternionToDcm(sample.quaternion));
    const EulerAngles expected = DcmToEuler(dcm);
    const EulerAngles euler = sample.ToEuler();
    ASSERT_EQ(euler.roll, expected.roll);  // the same elements, so the same bits
    ASSERT_EQ(euler.pitch, expected.pitch);
    ASSERT_EQ(euler.yaw, expected.yaw);
    ASSERT_GE(euler.pitch, -kPi / 2);  // seed eq. 3.32
    ASSERT_LE(euler.pitch, kPi / 2);
  }
  // Hand-computed: a 90° yaw, q = (cos 45°, 0, 0, sin 45°).
  OrientationSample yaw;
  yaw.quaternion = Quaternion{std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5)};
  EXPECT_NEAR(yaw.ToEuler().yaw, kPi / 2, 1e-12);
  EXPECT_NEAR(yaw.ToEuler().roll, 0.0, 1e-12);
  EXPECT_NEAR(yaw.ToDcm()[3], 1.0, 1e-12);  // R21: sensor x to earth y
}

TEST(OrientationTest, LostSampleHasNanDcmAndAngles) {
  OrientationSample lost;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  lost.quaternion = Quaternion{nan, nan, nan, nan};
  for (double v : lost.ToDcm()) EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(std::isnan(lost.ToEuler().roll));
  EXPECT_TRUE(std::isnan(lost.ToEuler().pitch));
  EXPECT_TRUE(std::isnan(lost.ToEuler().yaw));
}

}  // namespace
}  // namespace bsn::host
