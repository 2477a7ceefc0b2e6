// MacSecurityHook: the MAC's security step mapped onto MacSecurity.
#include "bsn/mac/security/mac_security_hook.hpp"

namespace bsn::mac {

static_assert(static_cast<uint8_t>(Status::kCounterError) == static_cast<uint8_t>(SecurityStatus::kCounterError));
static_assert(static_cast<uint8_t>(Status::kImproperSecurityLevel) ==
              static_cast<uint8_t>(SecurityStatus::kImproperSecurityLevel));
static_assert(static_cast<uint8_t>(Status::kUnsupportedSecurity) ==
              static_cast<uint8_t>(SecurityStatus::kUnsupportedSecurity));
static_assert(static_cast<uint8_t>(Status::kSecurityError) == static_cast<uint8_t>(SecurityStatus::kSecurityError));
static_assert(static_cast<uint8_t>(Status::kUnavailableKey) == static_cast<uint8_t>(SecurityStatus::kUnavailableKey));

Status MacSecurityHook::SecureFrame(Frame& aFrame, const McpsSecurity& aSecurity, ExtendedAddress aOwnExtAddress,
                                    MutableByteView aPsdu, size_t& aLength) {
  return ToMacStatus(mSecurity.SecureOutgoingFrame(aFrame, ToOutgoingSecurity(aSecurity), aOwnExtAddress, aPsdu, aLength));
}

Status MacSecurityHook::UnsecureFrame(MutableByteView aPsdu, Frame& aFrame) {
  return ToMacStatus(mSecurity.UnsecureIncomingFrame(aPsdu, aFrame));
}

}  // namespace bsn::mac
