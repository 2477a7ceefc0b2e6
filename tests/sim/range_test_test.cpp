// rangetest: the measured first-attempt PER through the full MAC agrees
// with the Annex E analytical PER within the binomial confidence interval,
// and retries turn a lossy link into a delivering one.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "bsn/phy/error_model.hpp"
#include "bsn/sim/range_test.hpp"

namespace bsn::sim {
namespace {

// SNR(d) on the star channel at 0 dBm: 107 - 46.68 - 30 log10 d dB.
double SnrAt(double aDistanceM) { return 107.0 - 46.68 - 30.0 * std::log10(aDistanceM); }

TEST(RangeTestTest, MeasuredPerWithinBinomialIntervalOfAnalytical) {
  RangeTestConfig config;
  config.frames = 3000;
  // Detection down to -2 dB SINR (below the star preset's -106.58 dBm
  // sensitivity) so the points probe the BER curve rather than the cliff.
  config.channel.sensitivityDbm = -115.0;
  for (const double d : {100.0, 106.0, 110.0, 113.0}) {
    const RangePoint point = RunRangePoint(config, d);
    EXPECT_NEAR(point.snrDb, SnrAt(d), 1e-6);
    const double p = point.analyticalPer;
    const double n = static_cast<double>(point.firstAttempts);
    ASSERT_GE(n, config.frames);
    // 99.9 % two-sided normal interval (z = 3.29), plus one frame.
    const double halfWidth = 3.29 * std::sqrt(p * (1.0 - p) / n) + 1.0 / n;
    EXPECT_NEAR(point.perFirstAttempt, p, halfWidth) << "d = " << d << " SNR " << point.snrDb;
  }
}

TEST(RangeTestTest, AnalyticalPerIsTheAnnexECurveAboveDetection) {
  // 31-octet PSDU at 0 dB: 1 - (1 - 1.6e-4)^248 (BER from Annex E eq. E.2).
  const double ber = phy::OqpskBitErrorRateDb(0.0);
  EXPECT_NEAR(AnalyticalPer(-107.0, 0.0, 31, -110.0, -2.0), 1.0 - std::pow(1.0 - ber, 248), 1e-12);
  EXPECT_DOUBLE_EQ(AnalyticalPer(-107.0, 0.0, 31, -106.58, -2.0), 1.0);  // below sensitivity
  EXPECT_DOUBLE_EQ(AnalyticalPer(-110.0, -3.0, 31, -120.0, -2.0), 1.0);  // SHR not detected
}

TEST(RangeTestTest, RetriesRecoverALossyLinkAndNothingFarAway) {
  RangeTestConfig config;
  config.frames = 500;
  config.channel.sensitivityDbm = -115.0;
  const RangePoint near = RunRangePoint(config, 10.0);
  EXPECT_DOUBLE_EQ(near.perFirstAttempt, 0.0);
  EXPECT_DOUBLE_EQ(near.deliveryAfterRetries, 1.0);
  EXPECT_DOUBLE_EQ(near.meanRetries, 0.0);
  EXPECT_NEAR(near.rssiDbm, 0.0 - 46.68 - 30.0, 1.0);

  const RangePoint lossy = RunRangePoint(config, 110.0);  // PER about 0.5
  EXPECT_GT(lossy.perFirstAttempt, 0.2);
  // Four attempts (macMaxFrameRetries = 3): loss is about PER^4, plus lost ACKs.
  EXPECT_GT(lossy.deliveryAfterRetries, 1.0 - std::pow(lossy.perFirstAttempt, 4) - 0.05);
  EXPECT_GT(lossy.meanRetries, 0.3);

  const RangePoint far = RunRangePoint(config, 400.0);
  EXPECT_DOUBLE_EQ(far.deliveryAfterRetries, 0.0);
  EXPECT_DOUBLE_EQ(far.analyticalPer, 1.0);
  EXPECT_TRUE(std::isnan(far.rssiDbm));
  EXPECT_EQ(FormatRangeText({far}).find("nan"), std::string::npos);
  EXPECT_NE(FormatRangeJson({far}).find("\"rssi_dbm\":null"), std::string::npos);
}

TEST(RangeTestTest, SecuredFramesAreLongerAndLoseMoreThanClearOnes) {
  // ENC-MIC-32 adds 6 octets of auxiliary header and a 4-octet MIC: a
  // 20-octet payload goes out as a 41-octet PSDU instead of 31, so at the
  // same SNR the secured link's PER is 1 - (1 - BER)^328 against ^248.
  RangeTestConfig config;
  config.frames = 2000;
  config.channel.sensitivityDbm = -115.0;
  const RangePoint secured = RunRangePoint(config, 110.0);
  config.security = mac::SecurityLevel::kNone;
  const RangePoint clear = RunRangePoint(config, 110.0);
  EXPECT_EQ(secured.psduBytes, 41);
  EXPECT_EQ(clear.psduBytes, 31);
  EXPECT_EQ(secured.security, "enc-mic-32");
  EXPECT_EQ(clear.security, "none");
  const double ber = phy::OqpskBitErrorRateDb(secured.snrDb);
  EXPECT_NEAR(secured.analyticalPer, 1.0 - std::pow(1.0 - ber, 8 * 41), 1e-9);
  EXPECT_NEAR(clear.analyticalPer, 1.0 - std::pow(1.0 - ber, 8 * 31), 1e-9);
  for (const RangePoint* point : {&secured, &clear}) {
    const double p = point->analyticalPer;
    const double n = static_cast<double>(point->firstAttempts);
    EXPECT_NEAR(point->perFirstAttempt, p, 3.29 * std::sqrt(p * (1.0 - p) / n) + 1.0 / n) << point->security;
  }
  EXPECT_GT(secured.perFirstAttempt, clear.perFirstAttempt + 0.05);
  // Frames with bit errors fail the FCS before security sees them: no
  // MIC failure and no rejection on a link with only noise.
  EXPECT_EQ(secured.micFailures, 0u);
  EXPECT_EQ(secured.securityRejected, 0u);
  // A retransmission after a lost ACK repeats its frame counter: refused
  // as COUNTER_ERROR, and the sample is not lost (it arrived the first time).
  EXPECT_GT(secured.counterRejected, 0u);
  EXPECT_GT(secured.deliveryAfterRetries, 0.8);
}

TEST(RangeTestTest, PayloadMustFitTheSecuredFrame) {
  RangeTestConfig config;
  config.frames = 5;
  config.payload = 107;  // 116 - 10 = 106 at ENC-MIC-32
  EXPECT_THROW(RunRangePoint(config, 10.0), std::invalid_argument);
  config.payload = 106;
  const RangePoint fits = RunRangePoint(config, 10.0);
  EXPECT_EQ(fits.psduBytes, 127);
  EXPECT_DOUBLE_EQ(fits.deliveryAfterRetries, 1.0);
  config.payload = 116;
  config.security = mac::SecurityLevel::kNone;
  EXPECT_DOUBLE_EQ(RunRangePoint(config, 10.0).deliveryAfterRetries, 1.0);
}

TEST(RangeTestTest, DistanceRangeParsing) {
  EXPECT_EQ(ParseDistanceRange("10:30:10"), (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(ParseDistanceRange("5"), (std::vector<double>{5}));
  EXPECT_THROW(ParseDistanceRange("30:10:5"), std::invalid_argument);
  EXPECT_THROW(ParseDistanceRange("a:b"), std::invalid_argument);
  EXPECT_THROW(ParseDistanceRange("1:2:0"), std::invalid_argument);
}

TEST(RangeTestTest, JsonHasTheIssueKeys) {
  RangeTestConfig config;
  config.frames = 10;
  const std::string json = FormatRangeJson({RunRangePoint(config, 20.0)});
  for (const char* key : {"distance_m", "tx_power_dbm", "payload_bytes", "frames", "rssi_dbm", "snr_db", "lqi",
                          "per_first_attempt", "delivery_after_retries", "mean_retries", "analytical_per", "psdu_bytes",
                          "security", "security_rejected", "mic_failures", "counter_rejected"}) {
    EXPECT_NE(json.find(std::string("\"") + key + "\":"), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace bsn::sim
