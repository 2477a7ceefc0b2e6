// The numbers a body run is judged by, from decoded samples and the body
// model's truth: latency percentiles, RMS roll/pitch/yaw error, knee
// flexion RMS error. Internal to bsn_sim_body.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <Eigen/Geometry>

#include "bsn/sim/body/body_model.hpp"

namespace bsn::sim {

struct TimedQuaternion {
  int64_t timeUs;
  Eigen::Quaterniond q;
};

// The nearest-rank percentile (0 when empty).
inline double Percentile(std::vector<double> aValues, double aFraction) {
  if (aValues.empty()) return 0.0;
  std::sort(aValues.begin(), aValues.end());
  const size_t rank = static_cast<size_t>(std::ceil(aFraction * static_cast<double>(aValues.size())));
  return aValues[std::min(rank == 0 ? 0 : rank - 1, aValues.size() - 1)];
}

// Roll, pitch, yaw (Z-Y-X, the seed's eq. 3.5-3.7) of a rotation, radians.
inline Eigen::Vector3d RollPitchYaw(const Eigen::Quaterniond& aQ) {
  const Eigen::Matrix3d r = aQ.toRotationMatrix();
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)),
                         std::atan2(r(1, 0), r(0, 0)));
}

// RMS of the roll/pitch/yaw of truth^-1 * measured over the samples from
// aFromUs on, degrees (zero without samples). aTruth(seconds) -> quaternion.
template <typename TruthFn>
Eigen::Vector3d RmsRollPitchYawDeg(const std::vector<TimedQuaternion>& aSamples, int64_t aFromUs, TruthFn aTruth) {
  constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  size_t n = 0;
  for (const TimedQuaternion& s : aSamples) {
    if (s.timeUs < aFromUs) continue;
    const Eigen::Vector3d e = RollPitchYaw(aTruth(s.timeUs * 1e-6).conjugate() * s.q);
    sq += e.cwiseProduct(e);
    ++n;
  }
  if (n == 0) return Eigen::Vector3d::Zero();
  return (sq / static_cast<double>(n)).cwiseSqrt() * kRadToDeg;
}

// Knee RMS error: each thigh sample with the shank sample nearest in time
// (within half a period); aTruthDeg(thighUs, shankUs) gives the true knee
// flexion at the same two instants.
template <typename TruthFn>
double KneeRmsDeg(const std::vector<TimedQuaternion>& aThigh, const std::vector<TimedQuaternion>& aShank,
                  int64_t aFromUs, int64_t aHalfPeriodUs, size_t& aPairs, TruthFn aTruthDeg) {
  double sum = 0.0;
  aPairs = 0;
  size_t j = 0;
  for (const TimedQuaternion& thigh : aThigh) {
    if (thigh.timeUs < aFromUs) continue;
    while (j + 1 < aShank.size() &&
           std::llabs(aShank[j + 1].timeUs - thigh.timeUs) <= std::llabs(aShank[j].timeUs - thigh.timeUs)) {
      ++j;
    }
    if (j >= aShank.size() || std::llabs(aShank[j].timeUs - thigh.timeUs) > aHalfPeriodUs) continue;
    const double measured = BodyModel::KneeFlexionDeg(thigh.q, aShank[j].q);
    const double truth = aTruthDeg(thigh.timeUs, aShank[j].timeUs);
    sum += (measured - truth) * (measured - truth);
    ++aPairs;
  }
  return aPairs == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(aPairs));
}

}  // namespace bsn::sim
