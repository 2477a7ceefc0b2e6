// InstallNetworkSecurity / AddNetworkPeer / RevokeNetworkPeer over the
// 7.6.1 tables.
#include "bsn/mac/security/network_security.hpp"

#include <cstring>

namespace bsn::mac {
namespace {

KeyDescriptor* FindNetworkKey(MacSecurity& aSecurity, uint8_t aKeyIndex) {
  return aSecurity.Tables().LookupKey(MakeIndexLookup(KeyIdMode::kIndex, aSecurity.GetDefaultKeySource(), aKeyIndex));
}

int FindDeviceHandle(const SecurityTables& aTables, ExtendedAddress aExtAddress) {
  for (uint8_t handle = 0; handle < aTables.DeviceCount(); ++handle) {
    if (aTables.GetDevice(handle)->extAddress == aExtAddress) return handle;
  }
  return -1;
}

KeyDeviceDescriptor* FindKeyDevice(KeyDescriptor& aKey, uint8_t aHandle) {
  for (uint8_t i = 0; i < aKey.keyDeviceListEntries; ++i) {
    if (aKey.keyDeviceList[i].deviceDescriptorHandle == aHandle) return &aKey.keyDeviceList[i];
  }
  return nullptr;
}

}  // namespace

Error InstallNetworkKey(MacSecurity& aSecurity, const uint8_t aKey[crypto::kAesKeySize], uint8_t aKeyIndex) {
  aSecurity.SetDefaultKeySource(kNetworkKeySource);
  if (KeyDescriptor* existing = FindNetworkKey(aSecurity, aKeyIndex)) {
    std::memcpy(existing->key, aKey, crypto::kAesKeySize);
    return Error::kNone;
  }
  KeyDescriptor key;
  std::memcpy(key.key, aKey, crypto::kAesKeySize);
  BSN_RETURN_IF_ERROR(key.AddLookup(MakeIndexLookup(KeyIdMode::kIndex, kNetworkKeySource, aKeyIndex)));
  BSN_RETURN_IF_ERROR(key.AddAllUsages());
  uint8_t handle = 0;
  return aSecurity.Tables().AddKey(key, handle);
}

bool HasNetworkKey(MacSecurity& aSecurity, uint8_t aKeyIndex) { return FindNetworkKey(aSecurity, aKeyIndex) != nullptr; }

Error PrepareNetworkSecurity(MacSecurity& aSecurity, SecurityLevel aMinimum) {
  aSecurity.SetSecurityEnabled(true);
  aSecurity.SetDefaultKeySource(kNetworkKeySource);
  return InstallDefaultSecurityLevels(aSecurity.Tables(), aMinimum);
}

Error InstallNetworkSecurity(MacSecurity& aSecurity, const uint8_t aKey[crypto::kAesKeySize], uint8_t aKeyIndex,
                             SecurityLevel aMinimum) {
  aSecurity.SetSecurityEnabled(true);
  aSecurity.SetDefaultKeySource(kNetworkKeySource);
  BSN_RETURN_IF_ERROR(InstallNetworkKey(aSecurity, aKey, aKeyIndex));
  return InstallDefaultSecurityLevels(aSecurity.Tables(), aMinimum);
}

Error AddNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress, ShortAddress aShort, PanId aPanId,
                     uint8_t aKeyIndex) {
  KeyDescriptor* key = FindNetworkKey(aSecurity, aKeyIndex);
  if (key == nullptr) return Error::kNotFound;
  SecurityTables& tables = aSecurity.Tables();
  const int existing = FindDeviceHandle(tables, aExtAddress);
  uint8_t handle = 0;
  if (existing >= 0) {
    handle = static_cast<uint8_t>(existing);
    DeviceDescriptor* device = tables.GetDevice(handle);
    device->shortAddress = aShort;
    device->panId = aPanId;
  } else {
    DeviceDescriptor device;
    device.extAddress = aExtAddress;
    device.shortAddress = aShort;
    device.panId = aPanId;
    BSN_RETURN_IF_ERROR(tables.AddDevice(device, handle));
  }
  if (KeyDeviceDescriptor* keyDevice = FindKeyDevice(*key, handle)) {
    keyDevice->blacklisted = false;
    return Error::kNone;
  }
  return key->AddDevice(handle, false);
}

bool IsNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress, uint8_t aKeyIndex) {
  KeyDescriptor* key = FindNetworkKey(aSecurity, aKeyIndex);
  const int handle = FindDeviceHandle(aSecurity.Tables(), aExtAddress);
  return key != nullptr && handle >= 0 && FindKeyDevice(*key, static_cast<uint8_t>(handle)) != nullptr;
}

Error RevokeNetworkPeer(MacSecurity& aSecurity, ExtendedAddress aExtAddress, uint8_t aKeyIndex) {
  KeyDescriptor* key = FindNetworkKey(aSecurity, aKeyIndex);
  const int handle = FindDeviceHandle(aSecurity.Tables(), aExtAddress);
  if (key == nullptr || handle < 0) return Error::kNotFound;
  KeyDeviceDescriptor* keyDevice = FindKeyDevice(*key, static_cast<uint8_t>(handle));
  if (keyDevice == nullptr) return Error::kNotFound;
  keyDevice->blacklisted = true;
  return Error::kNone;
}

}  // namespace bsn::mac
