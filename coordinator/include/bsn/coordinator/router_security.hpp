// A router's part in admitting the devices that join through it
// (docs/security.md "Children of a router"), ZigBee-style with the
// coordinator as trust centre:
//  1. association indication (PrepareChild): the joiner becomes a peer of
//     the network key at the MAC (its frames under the key are accepted
//     once it holds it) and an unsecured peer of the hook, exempt from the
//     minimum for data requests only, so its association poll (it has no
//     key in common with us) is answered;
//  2. association response delivered: Update-Device (unsecured join, IEEE
//     and short address) to the trust centre, under the network key;
//  3. the trust centre's Tunnel command (from 0x0000, under the network
//     key): the inner frame, the Transport-Key APS-secured under the
//     child's own key-transport key, goes to the child unsecured at the
//     MAC. We cannot read it; the child can, and nobody else can forge it;
//  4. the child's first network-key frame ends its unsecured phase (the
//     hook); a Remove-Device from the trust centre makes us tell the child
//     to leave instead;
//  5. key rotation: the trust centre's Switch-Key broadcast (radius 1)
//     goes to each child of ours in a unicast copy queued before we switch
//     ourselves, so it is still secured under the key they hold (their
//     next key reached them through us, APS-secured for each).
// Sits between the NWK and the router's own JoinerSecurity (NldeObserver).
// Portable core: fixed tables, no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bsn/coordinator/joiner_security.hpp"
#include "bsn/nwk/nlde.hpp"
#include "bsn/nwk/nlme.hpp"

namespace bsn::coordinator {

struct RouterSecurityCounters {
  uint32_t childrenPrepared = 0;   // Association indications let through.
  uint32_t prepareFailures = 0;    // A security table was full: the association is refused.
  uint32_t updatesSent = 0;        // Update-Device commands handed to the NWK.
  uint32_t updateSendFailures = 0;
  uint32_t keysRelayed = 0;        // Tunneled frames passed on to a child.
  uint32_t tunnelsRefused = 0;     // Tunnel commands not from the trust centre under the network key, or for no child of ours.
  uint32_t removals = 0;           // Remove-Device commands obeyed.
  uint32_t removalsRefused = 0;    // Remove-Device commands not from the trust centre, or for no child of ours.
  uint32_t switchKeysRelayed = 0;  // Switch-Key copies handed to the NWK for our children.
};

class RouterSecurity final : public nwk::NldeObserver {
 public:
  // aOwn: the router's own security (its MAC tables and hook); aNwk sends;
  // aNlme knows the children (and tells them to leave).
  RouterSecurity(JoinerSecurity& aOwn, nwk::NldeDataSink& aNwk, nwk::Nlme& aNlme)
      : mOwn(aOwn), mNwk(aNwk), mNlme(aNlme) {}
  RouterSecurity(const RouterSecurity&) = delete;
  RouterSecurity& operator=(const RouterSecurity&) = delete;

  // Boot, after aOwn's Init: exempt devices may send unsecured data
  // requests (the only frame a joining child sends us).
  [[nodiscard]] Error Init();
  // Where everything that is not ours goes (the router's JoinerSecurity).
  void Bind(nwk::NldeObserver& aNext) { mNext = &aNext; }

  // Step 1. kInvalidState: we do not hold the network key; kNoBufs: full.
  [[nodiscard]] Error PrepareChild(uint64_t aIeee);
  // Step 2 (MLME-COMM-STATUS of the association response).
  void HandleAssociationResponseSent(uint64_t aIeee, bool aDelivered);
  // The NLME dropped the child (left, told to leave).
  void HandleChildLeft(uint16_t aShortAddress);

  const RouterSecurityCounters& Counters() const { return mCounters; }

  // nwk::NldeObserver.
  void HandleNwkData(uint16_t aSrc, uint16_t aDst, ByteView aNsdu, uint8_t aLqi) override;

 private:
  bool FromTrustCentre(uint16_t aSrc) const;
  const nwk::Neighbor* FindChild(uint64_t aIeee) const;
  void HandleTunnel(uint16_t aSrc, ByteView aNsdu);
  void HandleRemoveDevice(uint16_t aSrc, ByteView aNsdu);
  void RelaySwitchKey(ByteView aNsdu);

  JoinerSecurity& mOwn;
  nwk::NldeDataSink& mNwk;
  nwk::Nlme& mNlme;
  nwk::NldeObserver* mNext = nullptr;
  uint8_t mApsCounter = 0;
  RouterSecurityCounters mCounters;
};

}  // namespace bsn::coordinator
