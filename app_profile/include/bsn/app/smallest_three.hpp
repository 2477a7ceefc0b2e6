// The smallest-three quaternion of an OrientationBatch sample
// (bsn_profile.proto): three components scaled by kQuaternionScale, the
// left-out one (the largest, sent positive) restored as sqrt(1 - the sum of
// the squares of the others). One template for both readers: the portable
// app_profile in float (the ARM7TDMI has no FPU; soft doubles cost twice)
// and the host SDK in double.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace bsn {
namespace app {

// Writes w, x, y, z into aQuaternion from the three sent components aSent
// (each times aInverseScale = 1 / kQuaternionScale: a multiply, not a
// divide) and the index (0-3) of the left-out one. Returns false when
// rounding put the sum of the sent squares at or past 1: the left-out
// component is then 0 and the result not unit (a reader that needs it unit
// normalises it).
template <typename T>
bool RestoreSmallestThree(const int16_t* aSent, uint32_t aDropped, T aInverseScale, T (&aQuaternion)[4]) {
  T sumOfSquares = 0;
  size_t next = 0;
  for (uint32_t i = 0; i < 4; ++i) {
    if (i != aDropped) {
      aQuaternion[i] = static_cast<T>(aSent[next++]) * aInverseScale;
      sumOfSquares += aQuaternion[i] * aQuaternion[i];
    }
  }
  if (!(sumOfSquares < T(1))) {
    aQuaternion[aDropped] = T(0);
    return false;
  }
  aQuaternion[aDropped] = std::sqrt(T(1) - sumOfSquares);
  return true;
}

}  // namespace app
}  // namespace bsn
