// The Annex E BER/PER model against an independent evaluation (long double,
// binomials from lgamma, summed in the opposite order) and against values
// computed outside this code base.
#include <gtest/gtest.h>

#include <cmath>

#include "bsn/phy/error_model.hpp"
#include "bsn/phy/lqi_mapping.hpp"

namespace bsn::phy {
namespace {

// Independent evaluation of 802.15.4-2006 E.4.1.8, eq. E.2.
long double ReferenceBer(long double aSinrDb) {
  const long double sinr = std::pow(10.0L, aSinrDb / 10.0L);
  long double sum = 0.0L;
  for (int k = 16; k >= 2; --k) {
    const long double binomial = std::round(std::exp(std::lgamma(17.0L) - std::lgamma(k + 1.0L) -
                                                     std::lgamma(17.0L - k)));
    const long double term = binomial * std::exp(20.0L * sinr * (1.0L / k - 1.0L));
    sum += (k % 2 == 0) ? term : -term;
  }
  return sum / 30.0L;  // (8/15) * (1/16) = 1/30
}

long double ReferencePer(long double aSinrDb, int aOctets) {
  const long double ber = ReferenceBer(aSinrDb);
  // 1 - (1 - p)^n, written to keep its digits when p is tiny.
  return -std::expm1(8.0L * aOctets * std::log1p(-ber));
}

TEST(ErrorModelTest, BerMatchesIndependentEvaluationWithin1e9) {
  for (double db = -12.0; db <= 9.0; db += 0.25) {
    const long double expected = ReferenceBer(db);
    const double actual = OqpskBitErrorRateDb(db);
    ASSERT_GT(expected, 0.0L) << db;
    EXPECT_NEAR(actual / static_cast<double>(expected), 1.0, 1e-9) << "SINR " << db << " dB";
  }
}

TEST(ErrorModelTest, PerMatchesIndependentEvaluationWithin1e9) {
  for (int octets : {5, 20, 60, 127}) {
    for (double db = -6.0; db <= 6.0; db += 0.5) {
      const long double expected = ReferencePer(db, octets);
      const double actual = PacketErrorRate(db, static_cast<uint16_t>(octets));
      ASSERT_GT(expected, 0.0L);
      EXPECT_NEAR(actual / static_cast<double>(expected), 1.0, 1e-9) << octets << " octets at " << db << " dB";
    }
  }
}

// Computed with /usr/bin/python3: decimal.Decimal at 60 digits, math.comb for
// the binomials, the E.2 sum in natural order; PER over a 20-octet PSDU.
struct Reference {
  double sinrDb;
  double ber;
  double per20;
};
constexpr Reference kPythonReference[] = {
    {-10, 3.22050677845264021e-1, 1.00000000000000000e+0},
    {-5, 7.51715640896212575e-2, 9.99996286461410456e-1},
    {-2, 5.19699956740518268e-3, 5.65555967072775791e-1},
    {0, 1.61526687922947904e-4, 2.55151996721235720e-2},
    {1, 1.29118662648285996e-5, 2.06377941250977871e-3},
    {2, 5.13139208876916756e-7, 8.20989241841189464e-5},
    {3, 8.59719127469329028e-9, 1.37554966379455594e-6},
    {5, 7.38600941319505248e-14, 1.18176150610426924e-11},
    {8, 1.58464026672469137e-27, 2.53542442675950619e-25},
};

TEST(ErrorModelTest, MatchesPythonDecimalValues) {
  for (const Reference& ref : kPythonReference) {
    EXPECT_NEAR(OqpskBitErrorRateDb(ref.sinrDb) / ref.ber, 1.0, 1e-9) << ref.sinrDb;
    EXPECT_NEAR(PacketErrorRate(ref.sinrDb, 20) / ref.per20, 1.0, 1e-9) << ref.sinrDb;
  }
}

TEST(ErrorModelTest, BerIsHalfWithoutSignalAndFallsMonotonically) {
  EXPECT_NEAR(OqpskBitErrorRate(0.0), 0.5, 1e-12);
  double previous = 0.5 + 1e-12;
  for (double db = -30.0; db <= 10.0; db += 0.1) {
    const double ber = OqpskBitErrorRateDb(db);
    EXPECT_LE(ber, previous) << db;
    previous = ber;
  }
}

// The Medium skips the exact sum where this bound already rules an error
// out, so the bound must hold everywhere it is used, and be tight enough
// to be worth it (within a factor of 2.5 wherever the BER is not tiny).
TEST(ErrorModelTest, BerBoundHoldsFromSinr1AndIsTight) {
  for (int i = 0; i <= 200000; ++i) {
    const double sinr = kOqpskBerBoundMinSinr + (kOqpskErrorFreeSinr - kOqpskBerBoundMinSinr) * i / 200000.0;
    const double ber = OqpskBitErrorRate(sinr);
    const double bound = OqpskBitErrorRateBound(sinr);
    ASSERT_GE(bound, ber) << "SINR " << sinr;
    if (sinr <= kOqpskBerPositiveMaxSinr) {
      ASSERT_GT(ber, 0.0) << "SINR " << sinr;
    }
    if (sinr >= 2.0 && ber > 1e-290) {
      ASSERT_LE(bound, 2.5 * ber) << "SINR " << sinr;
    }
  }
}

TEST(ErrorModelTest, LongerFramesFailMoreOften) {
  EXPECT_LT(PacketErrorRate(0.0, 10), PacketErrorRate(0.0, 50));
  EXPECT_LT(PacketErrorRate(0.0, 50), PacketErrorRate(0.0, 127));
}

TEST(ErrorModelTest, ThermalNoiseOfA2MhzChannel) {
  // -174 dBm/Hz + 10 log10(2e6) = -110.99 dBm.
  EXPECT_NEAR(ThermalNoiseDbm(2e6, 0.0), -110.9897, 1e-3);
  EXPECT_NEAR(ThermalNoiseDbm(2e6, 10.0), -100.9897, 1e-3);
}

TEST(LqiMappingTest, MonotoneBetweenDocumentedPoints) {
  EXPECT_EQ(LqiFromSinrDb(kLqiZeroSinrDb), 0);
  EXPECT_EQ(LqiFromSinrDb(-20.0), 0);
  EXPECT_EQ(LqiFromSinrDb(kLqiFullSinrDb), 255);
  EXPECT_EQ(LqiFromSinrDb(40.0), 255);
  EXPECT_EQ(LqiFromSinrDb((kLqiZeroSinrDb + kLqiFullSinrDb) / 2.0), 128);
  uint8_t previous = 0;
  for (double db = -10.0; db <= 30.0; db += 0.05) {
    const uint8_t lqi = LqiFromSinrDb(db);
    EXPECT_GE(lqi, previous);
    previous = lqi;
  }
}

}  // namespace
}  // namespace bsn::phy
