// Annex E O-QPSK BER and the PER that follows from independent bit errors.
#include "bsn/phy/error_model.hpp"

#include <cmath>

namespace bsn::phy {

namespace {
// C(16, k) for k = 0..16.
constexpr double kBinomial16[17] = {1,     16,    120,   560,  1820, 4368, 8008, 11440, 12870,
                                    11440, 8008,  4368,  1820, 560,  120,  16,   1};
}  // namespace

double OqpskBitErrorRate(double aSinrLinear) {
  if (!(aSinrLinear >= 0.0)) aSinrLinear = 0.0;  // also catches NaN
  // The largest term is exp(-10 SINR); above SINR 75 (18.8 dB) it and every
  // other term underflow to exactly 0, so the sum is 0: skip the 15 exp
  // calls (most receptions in a simulation are far above this).
  if (aSinrLinear >= kOqpskErrorFreeSinr) return 0.0;
  // 802.15.4-2006 E.4.1.8: the sum alternates; its terms are at most
  // 12870 in size, so double keeps ~12 significant digits of the result.
  double sum = 0.0;
  for (int k = 2; k <= 16; ++k) {
    const double sign = (k % 2 == 0) ? 1.0 : -1.0;
    sum += sign * kBinomial16[k] * std::exp(20.0 * aSinrLinear * (1.0 / k - 1.0));
  }
  double ber = (8.0 / 15.0) * (1.0 / 16.0) * sum;
  if (ber < 0.0) ber = 0.0;
  if (ber > 0.5) ber = 0.5;
  return ber;
}

double OqpskBitErrorRateDb(double aSinrDb) { return OqpskBitErrorRate(DbToRatio(aSinrDb)); }

double PacketErrorRate(double aSinrDb, uint16_t aPsduLength) {
  const double ber = OqpskBitErrorRateDb(aSinrDb);
  const double bits = 8.0 * aPsduLength;
  // 1 - (1 - p)^n without cancellation for tiny p.
  return -std::expm1(bits * std::log1p(-ber));
}

double DbmToMw(double aDbm) { return std::pow(10.0, aDbm / 10.0); }
double MwToDbm(double aMw) { return aMw > 0.0 ? 10.0 * std::log10(aMw) : -INFINITY; }
double DbToRatio(double aDb) { return std::pow(10.0, aDb / 10.0); }
double RatioToDb(double aRatio) { return aRatio > 0.0 ? 10.0 * std::log10(aRatio) : -INFINITY; }

double ThermalNoiseDbm(double aBandwidthHz, double aNoiseFigureDb) {
  // kT at 290 K is -174 dBm/Hz (more precisely -173.98).
  constexpr double kThermalDbmPerHz = -174.0;
  return kThermalDbmPerHz + 10.0 * std::log10(aBandwidthHz) + aNoiseFigureDb;
}

}  // namespace bsn::phy
