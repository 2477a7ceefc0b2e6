#include "bsn/sim/body/gait_profile.hpp"

#include <algorithm>
#include <cmath>

namespace bsn::sim {

JointAngleProfile::JointAngleProfile(std::vector<KeyPoint> aPoints) : mPoints(std::move(aPoints)) {}

double JointAngleProfile::AngleDeg(double aPhase) const {
  double phase = aPhase - std::floor(aPhase);
  const size_t n = mPoints.size();
  // Segment [i, i+1) containing the phase, with wrap-around.
  size_t i = n - 1;
  for (size_t k = 0; k + 1 < n; ++k) {
    if (phase >= mPoints[k].phase && phase < mPoints[k + 1].phase) {
      i = k;
      break;
    }
  }
  if (phase < mPoints[0].phase) phase += 1.0;  // before the first key point: last segment
  auto at = [&](long aIndex, double& aPhaseOut) {
    const long wrapped = ((aIndex % static_cast<long>(n)) + static_cast<long>(n)) % static_cast<long>(n);
    aPhaseOut = mPoints[static_cast<size_t>(wrapped)].phase + std::floor(static_cast<double>(aIndex) / static_cast<double>(n));
    return mPoints[static_cast<size_t>(wrapped)].angleDeg;
  };
  double t0, t1, tm, tp;
  const long li = static_cast<long>(i);
  const double p0 = at(li, t0), p1 = at(li + 1, t1), pm = at(li - 1, tm), pp = at(li + 2, tp);
  // Non-uniform Catmull-Rom tangents (finite differences over the neighbours).
  const double m0 = (p1 - pm) / (t1 - tm);
  const double m1 = (pp - p0) / (tp - t0);
  const double h = t1 - t0;
  const double s = (phase - t0) / h;
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * m1;
}

double JointAngleProfile::MinDeg() const {
  double value = 1e9;
  for (int k = 0; k < 1000; ++k) value = std::min(value, AngleDeg(k / 1000.0));
  return value;
}

double JointAngleProfile::MaxDeg() const {
  double value = -1e9;
  for (int k = 0; k < 1000; ++k) value = std::max(value, AngleDeg(k / 1000.0));
  return value;
}

const JointAngleProfile& NormalHipFlexion() {
  static const JointAngleProfile kProfile({{0.00, 30.0}, {0.15, 25.0}, {0.30, 8.0}, {0.50, -10.0}, {0.62, 0.0},
                                           {0.75, 25.0}, {0.87, 35.0}});
  return kProfile;
}

const JointAngleProfile& NormalKneeFlexion() {
  static const JointAngleProfile kProfile({{0.00, 5.0}, {0.15, 18.0}, {0.40, 3.0}, {0.62, 40.0}, {0.73, 60.0},
                                           {0.87, 25.0}, {0.97, 2.0}});
  return kProfile;
}

const JointAngleProfile& NormalAnkleDorsiflexion() {
  static const JointAngleProfile kProfile({{0.00, 0.0}, {0.07, -5.0}, {0.30, 5.0}, {0.45, 10.0}, {0.62, -15.0},
                                           {0.75, -2.0}, {0.90, 0.0}});
  return kProfile;
}

const JointAngleProfile& WalkShoulderFlexion() {
  static const JointAngleProfile kProfile({{0.00, -24.0}, {0.25, -10.0}, {0.50, 6.0}, {0.75, -8.0}});
  return kProfile;
}

const JointAngleProfile& WalkElbowFlexion() {
  static const JointAngleProfile kProfile({{0.00, 20.0}, {0.25, 28.0}, {0.50, 40.0}, {0.75, 32.0}});
  return kProfile;
}

const JointAngleProfile& StairHipFlexion() {
  static const JointAngleProfile kProfile({{0.00, 60.0}, {0.25, 40.0}, {0.50, 12.0}, {0.62, 10.0}, {0.78, 45.0},
                                           {0.88, 65.0}});
  return kProfile;
}

const JointAngleProfile& StairKneeFlexion() {
  static const JointAngleProfile kProfile({{0.00, 60.0}, {0.20, 40.0}, {0.45, 10.0}, {0.60, 25.0}, {0.75, 90.0},
                                           {0.88, 75.0}});
  return kProfile;
}

const JointAngleProfile& StairAnkleDorsiflexion() {
  static const JointAngleProfile kProfile({{0.00, -5.0}, {0.15, 15.0}, {0.45, 8.0}, {0.65, -15.0}, {0.78, 10.0},
                                           {0.92, 5.0}});
  return kProfile;
}

}  // namespace bsn::sim
