// Linear SINR-to-LQI mapping (see lqi_mapping.hpp for the two points).
#include "bsn/phy/lqi_mapping.hpp"

#include <cmath>

namespace bsn::phy {

uint8_t LqiFromSinrDb(double aSinrDb) {
  if (!(aSinrDb > kLqiZeroSinrDb)) return 0;  // also NaN
  if (aSinrDb >= kLqiFullSinrDb) return 255;
  const double scaled = 255.0 * (aSinrDb - kLqiZeroSinrDb) / (kLqiFullSinrDb - kLqiZeroSinrDb);
  // std::lround of a value in (0, 255), without the libm call.
  const int whole = static_cast<int>(scaled);
  return static_cast<uint8_t>(scaled - whole >= 0.5 ? whole + 1 : whole);
}

}  // namespace bsn::phy
