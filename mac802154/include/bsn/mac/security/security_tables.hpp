// The MAC security material of 802.15.4-2006 7.6.1 (Tables 88-94): key
// table, device table and security-level table, in fixed-capacity arrays,
// with the lookup procedures of 7.5.8.2.5-7.5.8.2.9 that the frame security
// procedures (mac_security.hpp) are built from.
#pragma once

#include <cstdint>

#include "bsn/crypto/aes_engine.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/security/security_config.hpp"
#include "bsn/mac/security_header.hpp"
#include "bsn/stack/error.hpp"

namespace bsn::mac {

// KeyIdLookupDescriptor (Table 94). LookupDataSize is kept as an octet
// count, 5 or 9 (the standard's code 0 or 1).
struct KeyIdLookupDescriptor {
  static constexpr uint8_t kShortSize = 5;
  static constexpr uint8_t kLongSize = 9;
  uint8_t lookupData[kLongSize] = {};
  uint8_t lookupDataSize = 0;

  bool Matches(const KeyIdLookupDescriptor& aOther) const;
};

// KeyDeviceDescriptor (Table 90).
struct KeyDeviceDescriptor {
  uint8_t deviceDescriptorHandle = 0;  // Index into the device table.
  bool uniqueDevice = false;           // The key is this device's alone (a link key).
  bool blacklisted = false;            // Frames from this device under this key are refused.
};

// KeyUsageDescriptor (Table 91): frame type, and for commands the id.
struct KeyUsageDescriptor {
  FrameType frameType = FrameType::kData;
  CommandId commandFrameIdentifier = CommandId::kDataRequest;
};

// KeyDescriptor (Table 89).
struct KeyDescriptor {
  KeyIdLookupDescriptor keyIdLookupList[kMaxKeyIdLookups];
  uint8_t keyIdLookupListEntries = 0;
  KeyDeviceDescriptor keyDeviceList[kMaxKeyDevices];
  uint8_t keyDeviceListEntries = 0;
  KeyUsageDescriptor keyUsageList[kMaxKeyUsages];
  uint8_t keyUsageListEntries = 0;
  uint8_t key[crypto::kAesKeySize] = {};

  // Builders; kNoBufs when the list is full.
  [[nodiscard]] Error AddLookup(const KeyIdLookupDescriptor& aLookup);
  [[nodiscard]] Error AddDevice(uint8_t aDeviceHandle, bool aUniqueDevice);
  [[nodiscard]] Error AddUsage(FrameType aFrameType, CommandId aCommandId = CommandId::kDataRequest);
  // Usage for beacons, data frames and the MAC commands a BSN exchanges
  // (association request/response, disassociation, data request, beacon
  // request, coordinator realignment): a convenience for network keys.
  [[nodiscard]] Error AddAllUsages();
};

// DeviceDescriptor (Table 92), plus per-device rejection counters (not in
// the standard) so the coordinator can tell which node is under attack.
struct DeviceDescriptor {
  PanId panId = 0;
  ShortAddress shortAddress = kShortAddressUseExtended;  // 0xfffe: none assigned
  ExtendedAddress extAddress = 0;
  uint32_t frameCounter = 0;  // The lowest frame counter still acceptable from it.
  bool exempt = false;        // May send frames below the minimum (DeviceOverrideSecurityMinimum).
  uint32_t micFailures = 0;   // SECURITY_ERROR frames attributed to this device.
  uint32_t replays = 0;       // COUNTER_ERROR frames attributed to this device.
  // Incoming counter persistence bookkeeping (MacSecurity): the value in
  // the store, valid when hasPersistedCounter.
  uint32_t persistedCounter = 0;
  bool hasPersistedCounter = false;
};

// SecurityLevelDescriptor (Table 93).
struct SecurityLevelDescriptor {
  FrameType frameType = FrameType::kData;
  CommandId commandFrameIdentifier = CommandId::kDataRequest;  // Used when frameType is kCommand.
  SecurityLevel securityMinimum = SecurityLevel::kNone;
  bool deviceOverrideSecurityMinimum = false;
};

// "a is at least as strong as b" (802.15.4-2006 7.6.2.2.1, Table 95):
// encryption no weaker and MIC no shorter. ENC (4) and MIC-32 (1) are not
// comparable either way.
constexpr bool SecurityLevelAtLeast(SecurityLevel aA, SecurityLevel aB) {
  const uint8_t a = static_cast<uint8_t>(aA);
  const uint8_t b = static_cast<uint8_t>(aB);
  return (a & 4u) >= (b & 4u) && (a & 3u) >= (b & 3u);
}

// Key lookup data of 7.5.8.2.2 (outgoing) and 7.5.8.2.4 (incoming).
// aPeer: the destination of an outgoing frame, the source of an incoming
// one; aPeerPanId its PAN. Implicit mode (0) identifies the key by the
// peer: PAN ID || short address || 0x00 (5 octets) or extended address ||
// 0x00 (9); a frame without peer address means the PAN coordinator.
// Modes 1-3: key source || key index (mode 1 takes macDefaultKeySource).
struct KeyLookupInputs {
  const SecurityHeader* header;
  MacAddress peer;
  PanId peerPanId;
  uint64_t defaultKeySource;
  ShortAddress panCoordShortAddress;
  ExtendedAddress panCoordExtendedAddress;
};
KeyIdLookupDescriptor BuildKeyLookupData(const KeyLookupInputs& aInputs);

// Lookup descriptors for installing keys (the same octets as the frames
// produce): implicit by short or extended address, or by key source/index.
KeyIdLookupDescriptor MakeImplicitLookup(PanId aPanId, ShortAddress aShortAddress);
KeyIdLookupDescriptor MakeImplicitLookup(ExtendedAddress aExtAddress);
KeyIdLookupDescriptor MakeIndexLookup(KeyIdMode aMode, uint64_t aKeySource, uint8_t aKeyIndex);

// The BSN network's security-level policy (docs/security.md): data frames
// and the MAC commands of a joined node need at least aMinimum (ENC-MIC-32
// by default; ENC alone or MIC alone is refused); beacons and the join
// commands (beacon request, association request/response, orphan
// notification, coordinator realignment) have no minimum, since they come
// before the node has a key. kNoBufs: the table lacks room for 5 entries.
class SecurityTables;
[[nodiscard]] Error InstallDefaultSecurityLevels(SecurityTables& aTables,
                                                 SecurityLevel aMinimum = SecurityLevel::kEncMic32);

// The three tables. Handles are indices; entries are never moved, so a
// KeyDeviceDescriptor's handle stays valid.
class SecurityTables {
 public:
  // kNoBufs when full. aHandle receives the new entry's index.
  [[nodiscard]] Error AddKey(const KeyDescriptor& aKey, uint8_t& aHandle);
  [[nodiscard]] Error AddDevice(const DeviceDescriptor& aDevice, uint8_t& aHandle);
  [[nodiscard]] Error AddSecurityLevel(const SecurityLevelDescriptor& aLevel);
  void Clear();

  uint8_t KeyCount() const { return mKeyCount; }
  uint8_t DeviceCount() const { return mDeviceCount; }
  uint8_t SecurityLevelCount() const { return mLevelCount; }
  KeyDescriptor* GetKey(uint8_t aHandle) { return aHandle < mKeyCount ? &mKeys[aHandle] : nullptr; }
  DeviceDescriptor* GetDevice(uint8_t aHandle) { return aHandle < mDeviceCount ? &mDevices[aHandle] : nullptr; }
  const DeviceDescriptor* GetDevice(uint8_t aHandle) const {
    return aHandle < mDeviceCount ? &mDevices[aHandle] : nullptr;
  }
  SecurityLevelDescriptor* GetSecurityLevel(uint8_t aIndex) { return aIndex < mLevelCount ? &mLevels[aIndex] : nullptr; }

  // KeyDescriptor lookup procedure (7.5.8.2.5); nullptr: failed.
  KeyDescriptor* LookupKey(const KeyIdLookupDescriptor& aLookup);

  // Blacklist checking (7.5.8.2.6) with the DeviceDescriptor lookup
  // (7.5.8.2.7): the first non-blacklisted device of aKey that is unique to
  // the key or matches aSource (aSourcePanId its PAN; a source of mode none
  // means the PAN coordinator, given by aPanCoord*). nullptr: failed.
  struct DeviceMatch {
    DeviceDescriptor* device;
    KeyDeviceDescriptor* keyDevice;
  };
  DeviceMatch LookupKeyDevice(KeyDescriptor& aKey, const MacAddress& aSource, PanId aSourcePanId,
                              ShortAddress aPanCoordShort, ExtendedAddress aPanCoordExt);

  // A device by its address alone (for unsecured frames from exempt devices).
  DeviceDescriptor* FindDevice(const MacAddress& aSource, PanId aSourcePanId);

  // Incoming security level checking (7.5.8.2.8).
  enum class LevelCheck : uint8_t { kFailed, kPassed, kConditionallyPassed };
  LevelCheck CheckSecurityLevel(SecurityLevel aLevel, FrameType aFrameType, CommandId aCommandId) const;

  // Incoming key usage policy checking (7.5.8.2.9).
  static bool CheckKeyUsage(const KeyDescriptor& aKey, FrameType aFrameType, CommandId aCommandId);

 private:
  KeyDescriptor mKeys[kMaxKeyDescriptors];
  DeviceDescriptor mDevices[kMaxDeviceDescriptors];
  SecurityLevelDescriptor mLevels[kMaxSecurityLevelDescriptors];
  uint8_t mKeyCount = 0;
  uint8_t mDeviceCount = 0;
  uint8_t mLevelCount = 0;
};

}  // namespace bsn::mac
