// The analytical O-QPSK error model of IEEE 802.15.4-2006 Annex E (E.4.1.8):
// bit error rate as a function of SINR, and the packet error rate that
// follows from independent bit errors. The Medium samples bit errors from
// the same BER, so measured and analytical PER agree by construction; the
// free functions let tests, benches and `bsn phy-demo` print the curves.
#pragma once

#include <cmath>
#include <cstdint>

namespace bsn::phy {

// BER for a linear SINR (power ratio, not dB), 2.4 GHz O-QPSK with DSSS:
//   BER = (8/15) (1/16) sum_{k=2..16} (-1)^k C(16,k) exp(20 SINR (1/k - 1))
// (802.15.4-2006 E.4.1.8, eq. E.2). Result is clamped to [0, 0.5].
double OqpskBitErrorRate(double aSinrLinear);
// From this linear SINR (18.75 dB) up, every term of the sum underflows and
// the BER is exactly 0.
constexpr double kOqpskErrorFreeSinr = 75.0;

// A cheap upper bound of OqpskBitErrorRate (one exp instead of fifteen)
// from SINR 1 (0 dB) up: there the sum's terms fall in size from k = 2 on,
// so the alternating sum is at most its first term, 120 exp(-10 SINR), and
// BER <= 4 exp(-10 SINR); the bound doubles that to stay above the
// computed BER's rounding. The Medium uses it to see that a chunk is surely
// error-free before it evaluates the sum.
constexpr double kOqpskBerBoundMinSinr = 1.0;
inline double OqpskBitErrorRateBound(double aSinrLinear) { return 8.0 * std::exp(-10.0 * aSinrLinear); }
// Up to here (18.5 dB) the computed BER is surely > 0 (its first term is
// normal, the others far smaller); from kOqpskErrorFreeSinr on it is 0.
constexpr double kOqpskBerPositiveMaxSinr = 70.0;

// Same, with the SINR in dB.
double OqpskBitErrorRateDb(double aSinrDb);

// Probability that a PSDU of aPsduLength octets has at least one bit error:
//   PER = 1 - (1 - BER)^(8 * aPsduLength).
// The SHR and PHR are not included: the Medium's detection rule decides
// whether they were heard (see docs/channel-model.md).
double PacketErrorRate(double aSinrDb, uint16_t aPsduLength);

// dB and milliwatt helpers used across the PHY model.
double DbmToMw(double aDbm);
double MwToDbm(double aMw);
double DbToRatio(double aDb);
double RatioToDb(double aRatio);

// Thermal noise power kTB at 290 K over aBandwidthHz plus a receiver noise
// figure: -174 dBm/Hz + 10 log10(B) + NF. For B = 2 MHz and NF = 0 this is
// -111.0 dBm.
double ThermalNoiseDbm(double aBandwidthHz, double aNoiseFigureDb);

}  // namespace bsn::phy
