// MacFrameSecurity over MacSecurity: what a device composition passes to
// Mac::SetFrameSecurity so the MAC state machine runs the 7.5.8.2
// procedures with this device's tables, frame counter and AES engine.
#pragma once

#include "bsn/mac/mac_frame_security.hpp"
#include "bsn/mac/security/mac_security.hpp"

namespace bsn::mac {

class MacSecurityHook final : public MacFrameSecurity {
 public:
  explicit MacSecurityHook(MacSecurity& aSecurity) : mSecurity(aSecurity) {}

  Status SecureFrame(Frame& aFrame, const McpsSecurity& aSecurity, ExtendedAddress aOwnExtAddress,
                     MutableByteView aPsdu, size_t& aLength) override;
  Status UnsecureFrame(MutableByteView aPsdu, Frame& aFrame) override;

  MacSecurity& Security() { return mSecurity; }

 private:
  MacSecurity& mSecurity;
};

// The MCPS-DATA security parameters as the outgoing procedure's request.
inline OutgoingSecurity ToOutgoingSecurity(const McpsSecurity& aSecurity) {
  OutgoingSecurity request;
  request.level = aSecurity.level;
  request.keyIdMode = aSecurity.keyIdMode;
  request.keySource = aSecurity.keySource;
  request.keyIndex = aSecurity.keyIndex;
  return request;
}

// SecurityStatus and Status share the values of Table 78.
constexpr Status ToMacStatus(SecurityStatus aStatus) { return static_cast<Status>(aStatus); }

}  // namespace bsn::mac
