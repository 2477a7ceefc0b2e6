// Orientation representations and conversions used on the host: unit
// quaternion, direction cosine matrix (DCM) and the seed's Euler angles.
// Convention (seed eq. 3.1-3.4): R = Rz(yaw) * Ry(pitch) * Rx(roll), R maps
// sensor-frame vectors to the reference (earth) frame.
#pragma once

#include <array>

namespace bsn::host {

struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// Radians. Ranges of seed eq. 3.32: roll and yaw in (-pi, pi], pitch in
// [-pi/2, pi/2].
struct EulerAngles {
  double roll = 0.0;   // phi, about x
  double pitch = 0.0;  // theta, about y
  double yaw = 0.0;    // psi, about z
};

// Row-major: m[0] = R11, m[1] = R12, ... m[8] = R33.
using Dcm = std::array<double, 9>;

constexpr Dcm kIdentityDcm = {1, 0, 0, 0, 1, 0, 0, 0, 1};

Dcm QuaternionToDcm(const Quaternion& aQ);  // normalises aQ first
Dcm UnitQuaternionToDcm(const Quaternion& aQ);  // aQ already unit: skips the normalisation (hot path)
Quaternion DcmToQuaternion(const Dcm& aR);  // w >= 0
// Seed eq. 3.5-3.7: roll = atan2(R32, R33), pitch = asin(-R31), yaw = atan2(R21, R11).
EulerAngles DcmToEuler(const Dcm& aR);
// DcmToEuler(UnitQuaternionToDcm(aQ)), from the five DCM elements it reads.
EulerAngles QuaternionToEuler(const Quaternion& aQ);
Dcm EulerToDcm(const EulerAngles& aE);  // Rz(yaw) Ry(pitch) Rx(roll)
Quaternion NormaliseQuaternion(const Quaternion& aQ);

Dcm Multiply(const Dcm& aA, const Dcm& aB);
Dcm Transpose(const Dcm& aR);
// The rotation matrix nearest to aM (Frobenius norm), via SVD: U * V^T with
// the sign fixed so the determinant is +1.
Dcm Orthonormalise(const Dcm& aM);

// Orientation of aDistal relative to aProximal: R_p^T * R_d. Its Euler angles
// are the joint angles (e.g. knee from thigh = proximal and shank = distal).
Dcm RelativeOrientation(const Dcm& aProximal, const Dcm& aDistal);

inline constexpr double kRadToDeg = 57.29577951308232;

}  // namespace bsn::host
