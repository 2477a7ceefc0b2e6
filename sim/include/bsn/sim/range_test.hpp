// Range test: one end device at a distance from the coordinator sends N
// data frames with ACK request, one after the other, through the full MAC
// (CSMA-CA, ACK wait, macMaxFrameRetries retransmissions). Per point it
// measures the first-attempt PER at the receiver, the delivery after
// retries and the mean retries, beside the analytical PER of the Annex E
// error model at the link's SNR.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bsn/mac/security_header.hpp"
#include "bsn/sim/scenario.hpp"

namespace bsn::sim {

struct RangeTestConfig {
  ChannelModelConfig channel;  // default: the star preset's channel
  int txPowerDbm = 0;
  int payload = 20;  // MAC payload octets (PSDU = payload + 11 + security overhead)
  // Secure by default; kNone sends in clear (plain_mac_security.hpp).
  mac::SecurityLevel security = mac::SecurityLevel::kEncMic32;
  int frames = 1000;
  int radioChannel = 11;
  uint64_t seed = 1;
};

struct RangePoint {
  double distanceM = 0.0;
  int txPowerDbm = 0;
  int payloadBytes = 0;
  int psduBytes = 0;      // payload + MHR/FCS + auxiliary header/MIC: what the analytical PER uses
  std::string security;   // level name
  uint64_t securityRejected = 0;  // frames the coordinator's incoming security procedure refused,
  uint64_t micFailures = 0;       // (among them) and counter errors aside:
  uint64_t counterRejected = 0;   // retransmissions of frames already accepted (lost ACK)
  int frames = 0;
  double rssiDbm = 0.0;   // mean RSSI of the frames the coordinator decoded (NaN if none)
  double snrDb = 0.0;     // tx power - path loss - noise floor
  double lqi = 0.0;       // mean LQI of those frames (NaN if none)
  double perFirstAttempt = 0.0;
  double deliveryAfterRetries = 0.0;
  double meanRetries = 0.0;
  double analyticalPer = 0.0;
  uint64_t firstAttempts = 0;  // first transmissions seen on the air
};

// Throws std::invalid_argument if aConfig.payload does not fit a frame at
// aConfig.security.
RangePoint RunRangePoint(const RangeTestConfig& aConfig, double aDistanceM);

// The PSDU of one data frame of the run: aPayload + 11 octets of MHR and
// FCS + the auxiliary security header and MIC of aLevel.
int RangePsduLength(int aPayload, mac::SecurityLevel aLevel);

// The analytical PER of a frame of aPsduLength octets at aSnrDb with the
// receiver's detection rule: 1 if the signal is below sensitivity or the
// SNR below the SHR detection threshold, else 1 - (1 - BER)^(8 L).
double AnalyticalPer(double aRxPowerDbm, double aSnrDb, int aPsduLength, double aSensitivityDbm,
                     double aMinShrSinrDb);

// "A:B:STEP" (metres) -> the distances A, A+STEP, ... <= B.
std::vector<double> ParseDistanceRange(const std::string& aText);

std::string FormatRangeJson(const std::vector<RangePoint>& aPoints);
std::string FormatRangeCsv(const std::vector<RangePoint>& aPoints);
std::string FormatRangeText(const std::vector<RangePoint>& aPoints);

}  // namespace bsn::sim
