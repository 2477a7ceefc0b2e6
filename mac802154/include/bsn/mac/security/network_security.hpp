// The BSN network's security configuration in one place, for the device
// compositions (coordinator, router, sensor node): one network key
// identified by key id mode 1 (macDefaultKeySource || key index), the
// ENC-MIC-32 level policy (InstallDefaultSecurityLevels), and the peers the
// key is accepted from. docs/security.md "Composing a secured device" says
// which composition calls what.
#pragma once

#include <cstdint>

#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/security/mac_security.hpp"

namespace bsn::mac {

// macDefaultKeySource of the network (any fixed value both ends share;
// the ASCII of "BSN-NWK1", least significant octet first).
constexpr uint64_t kNetworkKeySource = 0x314b574e2d4e5342ULL;
constexpr uint8_t kNetworkKeyIndex = 1;

// Security on (macSecurityEnabled), macDefaultKeySource = kNetworkKeySource,
// the key under index aKeyIndex with every usage a BSN frame needs, and the
// level policy with minimum aMinimum. The outgoing frame counter still
// needs MacSecurity::Restore() (once, at boot). kNoBufs: a table is full.
[[nodiscard]] Error InstallNetworkSecurity(MacSecurity& aSecurity, const uint8_t aKey[crypto::kAesKeySize],
                                           uint8_t aKeyIndex = kNetworkKeyIndex,
                                           SecurityLevel aMinimum = SecurityLevel::kEncMic32);

// Only the key of InstallNetworkSecurity (a node that receives the network
// key after joining; the policy is already installed). Installing the key
// it already holds under aKeyIndex is kNone and changes nothing; another
// key under that index replaces it (devices and counters kept). kNoBufs:
// the key table is full.
[[nodiscard]] Error InstallNetworkKey(MacSecurity& aSecurity, const uint8_t aKey[crypto::kAesKeySize],
                                      uint8_t aKeyIndex = kNetworkKeyIndex);
bool HasNetworkKey(MacSecurity& aSecurity, uint8_t aKeyIndex = kNetworkKeyIndex);

// Security on, macDefaultKeySource and the level policy, no key yet (a node
// before it is given the network key). kNoBufs: the level table is full.
[[nodiscard]] Error PrepareNetworkSecurity(MacSecurity& aSecurity, SecurityLevel aMinimum = SecurityLevel::kEncMic32);

// Accept the network key from aExtAddress (short address aShort in aPanId,
// 0xfffe when it has none yet): a device-table entry (frame counter 0) and
// a KeyDeviceDescriptor of the network key. Called again for a known
// device it updates the short address and PAN (after association) and
// lifts a revocation; its frame counter is kept (no replay window opens).
// kNotFound: no network key installed; kNoBufs: a table is full.
[[nodiscard]] Error AddNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress, ShortAddress aShort,
                                   PanId aPanId, uint8_t aKeyIndex = kNetworkKeyIndex);

// True if aExtAddress is a (possibly revoked) peer of the network key.
bool IsNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress, uint8_t aKeyIndex = kNetworkKeyIndex);

// Revoke: frames from aExtAddress under the network key are refused from
// now on (UNAVAILABLE_KEY, 7.5.8.2.6 blacklist). kNotFound: not a peer.
[[nodiscard]] Error RevokeNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress,
                                      uint8_t aKeyIndex = kNetworkKeyIndex);

}  // namespace bsn::mac
