// MacFrameSecurity for a device of the BSN network (docs/security.md
// "Admission"): frames go out under the network key (key id mode 1) except
// to and from a device that does not hold the network key yet, whose frames
// use that device's link key (derived from its install code). The link key
// is identified by key id mode 3 with the joiner's EUI-64 as key source and
// kLinkKeyIndex, so both ends find it before any short address exists and
// without address-based (implicit) lookup.
//  * Coordinator: AddLinkKeyPeer(nodeExt) when it admits a node by install
//    code; the peer ends when the node's first frame under the network key
//    is accepted (it has installed the key the coordinator sent it).
//  * Node: SetJoining(true) until it has the network key; its own secured
//    frames then use its link key, but only toward the trust centre (the
//    coordinator, short address 0x0000): a router parent holds neither its
//    link key nor (for it) a key the node has, so frames to a router go
//    unsecured and the router accepts them only as an exempt device's
//    (802.15.4-2006 Table 92 Exempt, Table 93 DeviceOverrideSecurityMinimum).
//  * Router: AddUnsecuredPeer(childExt) for a child joining through it;
//    frames to it go unsecured (the network key it relays is APS-secured
//    under the child's own key) until the child's first network-key frame.
// The hook also remembers how the last accepted frame was secured, so the
// layer above can insist that a key transport came under a link key.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/mac/mac_frame_security.hpp"
#include "bsn/mac/security/mac_security.hpp"
#include "bsn/mac/security/network_security.hpp"

namespace bsn::mac {

// Key index of a link key under key id mode 3 (the key source is the
// joiner's EUI-64). Any index other than the network key's; 0xf1 is the
// "first link key" of this project.
constexpr uint8_t kLinkKeyIndex = 0xf1;
// Link-key frames carry the network key: ENC-MIC-64, the strongest level
// that still leaves a key-transport frame well inside 127 octets.
constexpr SecurityLevel kLinkKeySecurityLevel = SecurityLevel::kEncMic64;
// Devices admitted at the same time (between association and their first
// network-key frame): the key table's entries but the network key's.
constexpr size_t kMaxLinkKeyPeers = kMaxKeyDescriptors - 1;
// The trust centre's short address: the ZigBee coordinator (05-3474 3.6.1.1).
constexpr ShortAddress kTrustCentreShortAddress = 0x0000;

// How the last accepted incoming frame was secured.
struct AcceptedFrameSecurity {
  bool secured = false;
  bool linkKey = false;  // Key id mode 3 with kLinkKeyIndex.
  MacAddress source;
  uint64_t keySource = 0;
};

struct LinkKeyCounters {
  uint32_t txLinkKey = 0;          // Frames sent under a link key instead of the network key.
  uint32_t rxLinkKey = 0;          // Frames accepted under a link key.
  uint32_t peersCompleted = 0;     // Link-key peers that then used the network key.
  uint32_t peersTableFull = 0;     // AddLinkKeyPeer / AddUnsecuredPeer with no free entry.
  uint32_t txUnsecuredJoining = 0; // Frames sent unsecured to or from a device joining through a router.
};

// Told of every frame the incoming procedure refused (the MAC drops it).
class FrameRejectionObserver {
 protected:
  ~FrameRejectionObserver() = default;  // never deleted through the interface: no heap in the core

 public:
  virtual void HandleFrameRejected(const MacAddress& aSource, Status aStatus) = 0;
};

class NetworkSecurityHook final : public MacFrameSecurity {
 public:
  explicit NetworkSecurityHook(MacSecurity& aSecurity) : mSecurity(aSecurity) {}

  // Coordinator side: frames to aExt (or to aShort, once assigned) that
  // would use the network key use the link key with key source aExt.
  // Called again it updates the short address. kNoBufs: table full.
  [[nodiscard]] Error AddLinkKeyPeer(ExtendedAddress aExt, ShortAddress aShort = kShortAddressUseExtended);
  void RemoveLinkKeyPeer(ExtendedAddress aExt);
  bool IsLinkKeyPeer(ExtendedAddress aExt) const {
    const Peer* peer = FindPeer(aExt);
    return peer != nullptr && !peer->unsecured;
  }

  // Router side: frames to aExt (aShort once assigned) that would use the
  // network key go unsecured, and aExt is made exempt in the device table
  // (so its unsecured data requests pass a minimum that allows exempt
  // devices). Both end with its first network-key frame. kNoBufs: full.
  [[nodiscard]] Error AddUnsecuredPeer(ExtendedAddress aExt, ShortAddress aShort = kShortAddressUseExtended);
  bool IsUnsecuredPeer(ExtendedAddress aExt) const {
    const Peer* peer = FindPeer(aExt);
    return peer != nullptr && peer->unsecured;
  }

  // Node side: while joining, frames that would use the network key use
  // the link key with key source aOwnExt.
  void SetJoining(bool aJoining, ExtendedAddress aOwnExt) {
    mJoining = aJoining;
    mOwnExt = aOwnExt;
  }
  bool IsJoining() const { return mJoining; }

  const AcceptedFrameSecurity& LastAccepted() const { return mLastAccepted; }
  void SetRejectionObserver(FrameRejectionObserver* aObserver) { mRejectionObserver = aObserver; }
  const LinkKeyCounters& Counters() const { return mCounters; }
  MacSecurity& Security() { return mSecurity; }

  // MacFrameSecurity.
  Status SecureFrame(Frame& aFrame, const McpsSecurity& aSecurity, ExtendedAddress aOwnExtAddress,
                     MutableByteView aPsdu, size_t& aLength) override;
  Status UnsecureFrame(MutableByteView aPsdu, Frame& aFrame) override;

 private:
  struct Peer {
    bool inUse = false;
    bool unsecured = false;  // Joining through us: no key in common yet.
    ExtendedAddress ext = 0;
    ShortAddress shortAddress = kShortAddressUseExtended;
  };
  const Peer* FindPeer(ExtendedAddress aExt) const;
  Peer* FindPeer(const MacAddress& aAddress);
  Error AddPeer(ExtendedAddress aExt, ShortAddress aShort, bool aUnsecured);

  MacSecurity& mSecurity;
  Peer mPeers[kMaxLinkKeyPeers];
  bool mJoining = false;
  ExtendedAddress mOwnExt = 0;
  AcceptedFrameSecurity mLastAccepted;
  FrameRejectionObserver* mRejectionObserver = nullptr;
  LinkKeyCounters mCounters;
};

// The link key of aJoinerExt in aSecurity's key table (key id mode 3, key
// source aJoinerExt, kLinkKeyIndex, every usage a BSN frame needs), with no
// device yet. Reuses a retired slot (RetireLinkKey) so admissions do not
// exhaust the key table; replaces the key if aJoinerExt has one. kNoBufs:
// the key table is full.
[[nodiscard]] Error InstallLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt,
                                   const uint8_t aKey[crypto::kAesKeySize]);
// The device the link key of aJoinerExt is accepted from: aPeerExt (the
// node for the coordinator, the coordinator for the node), short address
// aPeerShort in aPanId, added to the device table if it is not there (a
// known device keeps its frame counter) and unique to the key. kNotFound:
// no such link key; kNoBufs: a table is full.
[[nodiscard]] Error AddLinkKeyDevice(MacSecurity& aSecurity, ExtendedAddress aJoinerExt, ExtendedAddress aPeerExt,
                                     ShortAddress aPeerShort, PanId aPanId);
// Forgets the link key of aJoinerExt (its slot zeroed, free for reuse).
void RetireLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt);
bool HasLinkKey(MacSecurity& aSecurity, ExtendedAddress aJoinerExt);

// Exempt devices (802.15.4-2006 Table 92) may (aAllow) or may not send
// frames of aType (a command: aCommand) unsecured (Table 93
// DeviceOverrideSecurityMinimum on that descriptor); nobody else gains
// anything. kNotFound: no descriptor.
[[nodiscard]] Error AllowExemptDevices(MacSecurity& aSecurity, FrameType aType, CommandId aCommand,
                                       bool aAllow = true);
// Marks the device aExt exempt or not. kNotFound: not in the device table.
Error SetDeviceExempt(MacSecurity& aSecurity, ExtendedAddress aExt, bool aExempt);

}  // namespace bsn::mac
