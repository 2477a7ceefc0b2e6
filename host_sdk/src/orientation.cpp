// Orientation conversions (orientation.hpp), on Eigen for the SVD.
#include "bsn/host/orientation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace bsn::host {

namespace {
Eigen::Matrix3d ToEigen(const Dcm& aR) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      m(r, c) = aR[static_cast<size_t>(r * 3 + c)];
    }
  }
  return m;
}

Dcm FromEigen(const Eigen::Matrix3d& aM) {
  Dcm r{};
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 3; ++c) {
      r[static_cast<size_t>(i * 3 + c)] = aM(i, c);
    }
  }
  return r;
}
}  // namespace

Quaternion NormaliseQuaternion(const Quaternion& aQ) {
  const double n = std::sqrt(aQ.w * aQ.w + aQ.x * aQ.x + aQ.y * aQ.y + aQ.z * aQ.z);
  if (n == 0.0 || !std::isfinite(n)) {
    return Quaternion{};
  }
  return Quaternion{aQ.w / n, aQ.x / n, aQ.y / n, aQ.z / n};
}

Dcm QuaternionToDcm(const Quaternion& aQ) { return UnitQuaternionToDcm(NormaliseQuaternion(aQ)); }

Dcm UnitQuaternionToDcm(const Quaternion& aQ) {
  const double w = aQ.w, x = aQ.x, y = aQ.y, z = aQ.z;
  return Dcm{1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
             2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
             2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

Quaternion DcmToQuaternion(const Dcm& aR) {
  Eigen::Quaterniond q(ToEigen(Orthonormalise(aR)));
  q.normalize();
  if (q.w() < 0) {
    q.coeffs() = -q.coeffs();
  }
  return Quaternion{q.w(), q.x(), q.y(), q.z()};
}

EulerAngles DcmToEuler(const Dcm& aR) {
  EulerAngles e;
  e.roll = std::atan2(aR[7], aR[8]);                       // eq. 3.5: R32 / R33
  e.pitch = std::asin(std::clamp(-aR[6], -1.0, 1.0));      // eq. 3.6: -R31
  e.yaw = std::atan2(aR[3], aR[0]);                        // eq. 3.7: R21 / R11
  return e;
}

EulerAngles QuaternionToEuler(const Quaternion& aQ) {
  const double w = aQ.w, x = aQ.x, y = aQ.y, z = aQ.z;
  // The elements of UnitQuaternionToDcm, written the same way so the angles
  // equal DcmToEuler(UnitQuaternionToDcm(aQ)) to the bit.
  const double r11 = 1 - 2 * (y * y + z * z);
  const double r21 = 2 * (x * y + w * z);
  const double r31 = 2 * (x * z - w * y);
  const double r32 = 2 * (y * z + w * x);
  const double r33 = 1 - 2 * (x * x + y * y);
  EulerAngles e;
  e.roll = std::atan2(r32, r33);                      // eq. 3.5
  e.pitch = std::asin(std::clamp(-r31, -1.0, 1.0));   // eq. 3.6
  e.yaw = std::atan2(r21, r11);                       // eq. 3.7
  return e;
}

Dcm EulerToDcm(const EulerAngles& aE) {
  const double cr = std::cos(aE.roll), sr = std::sin(aE.roll);
  const double cp = std::cos(aE.pitch), sp = std::sin(aE.pitch);
  const double cy = std::cos(aE.yaw), sy = std::sin(aE.yaw);
  return Dcm{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
             sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
             -sp,     cp * sr,                cp * cr};
}

Dcm Multiply(const Dcm& aA, const Dcm& aB) { return FromEigen(ToEigen(aA) * ToEigen(aB)); }

Dcm Transpose(const Dcm& aR) { return FromEigen(ToEigen(aR).transpose()); }

Dcm Orthonormalise(const Dcm& aM) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(ToEigen(aM), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d u = svd.matrixU();
  const Eigen::Matrix3d v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) {
    u.col(2) = -u.col(2);
  }
  return FromEigen(u * v.transpose());
}

Dcm RelativeOrientation(const Dcm& aProximal, const Dcm& aDistal) {
  return FromEigen(ToEigen(aProximal).transpose() * ToEigen(aDistal));
}

}  // namespace bsn::host
