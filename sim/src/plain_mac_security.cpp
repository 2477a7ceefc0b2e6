#include "bsn/sim/plain_mac_security.hpp"


#include "bsn/mac/security/network_security.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::sim {

namespace {

using mac::SecurityLevel;

struct NamedLevel {
  const char* name;
  SecurityLevel level;
};

constexpr NamedLevel kLevels[] = {
    {"none", SecurityLevel::kNone},           {"mic-32", SecurityLevel::kMic32},
    {"mic-64", SecurityLevel::kMic64},        {"mic-128", SecurityLevel::kMic128},
    {"enc-mic-32", SecurityLevel::kEncMic32}, {"enc-mic-64", SecurityLevel::kEncMic64},
    {"enc-mic-128", SecurityLevel::kEncMic128},
};


// 127-octet PSDU less MHR (FC 2, DSN 1, PAN 2, dst 2, src 2) and FCS 2.
constexpr int kMaxClearPayload = 116;

}  // namespace

// "BSN plain-MAC k1" in ASCII: recognisable in a capture's key field of
// Wireshark's 802.15.4 preferences (hex 42534e20706c61696e2d4d4143206b31).
const uint8_t kPlainMacScenarioKey[crypto::kAesKeySize] = {'B', 'S', 'N', ' ', 'p', 'l', 'a', 'i',
                                                           'n', '-', 'M', 'A', 'C', ' ', 'k', '1'};

std::vector<std::string> SecurityLevelNames() {
  std::vector<std::string> names;
  for (const NamedLevel& entry : kLevels) names.push_back(entry.name);
  return names;
}

bool ParseSecurityLevelName(const std::string& aName, SecurityLevel& aLevel) {
  for (const NamedLevel& entry : kLevels) {
    if (aName == entry.name) {
      aLevel = entry.level;
      return true;
    }
  }
  return false;
}

const char* SecurityLevelName(SecurityLevel aLevel) {
  for (const NamedLevel& entry : kLevels) {
    if (entry.level == aLevel) return entry.name;
  }
  return "enc";
}

int SecurityOverheadOctets(SecurityLevel aLevel) { return mac::SecurityOverhead(aLevel, mac::KeyIdMode::kIndex); }

int MaxPlainMacPayload(SecurityLevel aLevel) { return kMaxClearPayload - SecurityOverheadOctets(aLevel); }

PlainMacSecurity::PlainMacSecurity(SecurityLevel aLevel) : mLevel(aLevel) {
  if (mLevel == SecurityLevel::kNone) return;
  // Fresh tables with room for the key and the level policy: cannot fail.
  IgnoreError(mac::InstallNetworkSecurity(mSecurity, kPlainMacScenarioKey, mac::kNetworkKeyIndex, mLevel));
  // No frame counter store: a plain-MAC run never reboots with the same
  // tables (a rebooting device keeps its MacSecurity in RAM here).
  IgnoreError(mSecurity.Restore());
}

void PlainMacSecurity::Attach(mac::Mac& aMac) {
  if (mLevel == SecurityLevel::kNone) return;
  aMac.SetFrameSecurity(&mHook, RequestSecurity());
}

void PlainMacSecurity::AddPeer(mac::ExtendedAddress aExtAddress, mac::ShortAddress aShort, mac::PanId aPanId) {
  if (mLevel == SecurityLevel::kNone) return;
  // kNoBufs past macDeviceTableEntries: the scenario parser refuses more
  // secured nodes than that, so this cannot fail here.
  IgnoreError(mac::AddNetworkPeer(mSecurity, aExtAddress, aShort, aPanId));
}

mac::McpsSecurity PlainMacSecurity::RequestSecurity() const {
  mac::McpsSecurity security;
  security.level = mLevel;
  security.keyIdMode = mac::KeyIdMode::kIndex;
  security.keyIndex = mac::kNetworkKeyIndex;
  return security;
}

}  // namespace bsn::sim
