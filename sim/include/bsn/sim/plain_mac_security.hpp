// MAC security for the plain-MAC runs (star scenario, rangetest): the
// scenario's `security` level by name, the payload it leaves, and one
// device's security material (software AES, MacSecurity with the network
// key of network_security.hpp, the hook the Mac calls). Both ends of these
// runs are preconfigured with one fixed scenario key (no joining in a
// plain-MAC run), so the peers are added up front.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/mac.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/mac/security/mac_security_hook.hpp"

namespace bsn::sim {

// The names the `security` key and `--security` accept, strongest last:
// none, mic-32, mic-64, mic-128, enc-mic-32, enc-mic-64, enc-mic-128
// (802.15.4-2006 Table 95; level 4, encryption without MIC, is left out:
// it gives no integrity). The default of both runs is enc-mic-32.
constexpr const char* kDefaultSecurityName = "enc-mic-32";
std::vector<std::string> SecurityLevelNames();
// False if aName is not one of them.
bool ParseSecurityLevelName(const std::string& aName, mac::SecurityLevel& aLevel);
const char* SecurityLevelName(mac::SecurityLevel aLevel);

// Octets a secured data frame adds with key id mode 1 (auxiliary header 6
// + MIC 0/4/8/16, 7.6.2); 0 for none.
int SecurityOverheadOctets(mac::SecurityLevel aLevel);
// aMaxMACPayloadSize for a short-addressed data frame with PAN ID
// compression, 127 - 11 octets of header and FCS (7.2.2.2), less the
// security overhead: 116 in clear, 106 at ENC-MIC-32.
int MaxPlainMacPayload(mac::SecurityLevel aLevel);

// The fixed key of the plain-MAC scenarios (documented in docs/security.md;
// a simulation key, never a deployment key).
extern const uint8_t kPlainMacScenarioKey[crypto::kAesKeySize];

// One device's security: declare it before the Mac it secures and call
// Attach(mac) in the constructor. With level none nothing is installed and
// the Mac sends and accepts frames in clear.
class PlainMacSecurity {
 public:
  explicit PlainMacSecurity(mac::SecurityLevel aLevel);
  PlainMacSecurity(const PlainMacSecurity&) = delete;
  PlainMacSecurity& operator=(const PlainMacSecurity&) = delete;

  void Attach(mac::Mac& aMac);
  // Accept the network key from aExtAddress (short aShort in aPanId).
  void AddPeer(mac::ExtendedAddress aExtAddress, mac::ShortAddress aShort, mac::PanId aPanId);
  // The parameters an MCPS-DATA.request carries for this level.
  mac::McpsSecurity RequestSecurity() const;

  mac::SecurityLevel Level() const { return mLevel; }
  const mac::SecurityCounters& Counters() const { return mSecurity.Counters(); }

 private:
  mac::SecurityLevel mLevel;
  crypto::SoftwareAesEngine mAes;
  mac::MacSecurity mSecurity{mAes};
  mac::MacSecurityHook mHook{mSecurity};
};

}  // namespace bsn::sim
