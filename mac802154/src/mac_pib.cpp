// MAC PIB access with the ranges of 802.15.4-2006 Table 86.
#include "bsn/mac/mac_pib.hpp"

namespace bsn::mac {

uint32_t MacPib::MaxFrameTotalWaitSymbols() const {
  // sum_{k=0}^{m-1} 2^(macMinBE+k) + (2^macMaxBE - 1) * (macMaxCSMABackoffs - m),
  // m = min(macMaxBE - macMinBE, macMaxCSMABackoffs), in unit backoff
  // periods, plus phyMaxFrameDuration.
  const uint32_t m = (maxBe - minBe) < maxCsmaBackoffs ? static_cast<uint32_t>(maxBe - minBe) : maxCsmaBackoffs;
  uint32_t periods = 0;
  for (uint32_t k = 0; k < m; ++k) periods += 1u << (minBe + k);
  periods += ((1u << maxBe) - 1) * (maxCsmaBackoffs - m);
  return periods * kUnitBackoffSymbols + kMaxFrameDurationSymbols;
}

Status MacPib::Get(PibAttribute aAttribute, uint32_t& aValue) const {
  switch (aAttribute) {
    case PibAttribute::kAckWaitDuration: aValue = kAckWaitSymbols; break;
    case PibAttribute::kAssociationPermit: aValue = associationPermit; break;
    case PibAttribute::kAutoRequest: aValue = autoRequest; break;
    case PibAttribute::kBattLifeExt: aValue = battLifeExt; break;
    case PibAttribute::kBeaconPayloadLength: aValue = beaconPayloadLength; break;
    case PibAttribute::kBeaconOrder: aValue = beaconOrder; break;
    case PibAttribute::kBsn: aValue = bsn; break;
    case PibAttribute::kCoordExtendedAddress: aValue = static_cast<uint32_t>(coordExtendedAddress); break;
    case PibAttribute::kCoordShortAddress: aValue = coordShortAddress; break;
    case PibAttribute::kDsn: aValue = dsn; break;
    case PibAttribute::kMaxCsmaBackoffs: aValue = maxCsmaBackoffs; break;
    case PibAttribute::kMinBe: aValue = minBe; break;
    case PibAttribute::kPanId: aValue = panId; break;
    case PibAttribute::kPromiscuousMode: aValue = promiscuousMode; break;
    case PibAttribute::kRxOnWhenIdle: aValue = rxOnWhenIdle; break;
    case PibAttribute::kShortAddress: aValue = shortAddress; break;
    case PibAttribute::kSuperframeOrder: aValue = superframeOrder; break;
    case PibAttribute::kTransactionPersistenceTime: aValue = transactionPersistenceTime; break;
    case PibAttribute::kAssociatedPanCoord: aValue = associatedPanCoord; break;
    case PibAttribute::kMaxBe: aValue = maxBe; break;
    case PibAttribute::kMaxFrameTotalWaitTime: aValue = MaxFrameTotalWaitSymbols(); break;
    case PibAttribute::kMaxFrameRetries: aValue = maxFrameRetries; break;
    case PibAttribute::kResponseWaitTime: aValue = responseWaitTime; break;
    default: return Status::kUnsupportedAttribute;
  }
  return Status::kSuccess;
}

Status MacPib::Set(PibAttribute aAttribute, uint32_t aValue) {
  auto boolean = [&](bool& aField) {
    if (aValue > 1) return Status::kInvalidParameter;
    aField = aValue != 0;
    return Status::kSuccess;
  };
  auto ranged = [&](uint8_t& aField, uint32_t aMin, uint32_t aMax) {
    if (aValue < aMin || aValue > aMax) return Status::kInvalidParameter;
    aField = static_cast<uint8_t>(aValue);
    return Status::kSuccess;
  };
  switch (aAttribute) {
    case PibAttribute::kAckWaitDuration:
    case PibAttribute::kMaxFrameTotalWaitTime:  // derived here from the CSMA parameters
    case PibAttribute::kBeaconPayloadLength:
    case PibAttribute::kCoordExtendedAddress: return Status::kReadOnly;
    // 0..15 (Table 86). MLME-START and tracked beacons set them; a device
    // that leaves a beacon-enabled PAN sets macBeaconOrder back to 15.
    case PibAttribute::kBeaconOrder: return ranged(beaconOrder, 0, 15);
    case PibAttribute::kSuperframeOrder: return ranged(superframeOrder, 0, 15);
    case PibAttribute::kAssociationPermit: return boolean(associationPermit);
    case PibAttribute::kAutoRequest: return boolean(autoRequest);
    case PibAttribute::kBattLifeExt: return boolean(battLifeExt);
    case PibAttribute::kBsn: return ranged(bsn, 0, 0xff);
    case PibAttribute::kDsn: return ranged(dsn, 0, 0xff);
    case PibAttribute::kCoordShortAddress:
      if (aValue > 0xffff) return Status::kInvalidParameter;
      coordShortAddress = static_cast<ShortAddress>(aValue);
      return Status::kSuccess;
    case PibAttribute::kMaxCsmaBackoffs: return ranged(maxCsmaBackoffs, 0, 5);
    case PibAttribute::kMinBe: return ranged(minBe, 0, maxBe);
    case PibAttribute::kMaxBe:
      if (aValue < 3 || aValue > 8 || aValue < minBe) return Status::kInvalidParameter;
      maxBe = static_cast<uint8_t>(aValue);
      return Status::kSuccess;
    case PibAttribute::kPanId:
      if (aValue > 0xffff) return Status::kInvalidParameter;
      panId = static_cast<PanId>(aValue);
      return Status::kSuccess;
    case PibAttribute::kPromiscuousMode: return boolean(promiscuousMode);
    case PibAttribute::kRxOnWhenIdle: return boolean(rxOnWhenIdle);
    case PibAttribute::kShortAddress:
      if (aValue > 0xffff) return Status::kInvalidParameter;
      shortAddress = static_cast<ShortAddress>(aValue);
      return Status::kSuccess;
    case PibAttribute::kTransactionPersistenceTime:
      if (aValue > 0xffff) return Status::kInvalidParameter;
      transactionPersistenceTime = static_cast<uint16_t>(aValue);
      return Status::kSuccess;
    case PibAttribute::kAssociatedPanCoord: return boolean(associatedPanCoord);
    case PibAttribute::kMaxFrameRetries: return ranged(maxFrameRetries, 0, 7);
    case PibAttribute::kResponseWaitTime: return ranged(responseWaitTime, 2, 64);
  }
  return Status::kUnsupportedAttribute;
}

}  // namespace bsn::mac
