// The MAC PIB (802.15.4-2006 7.4.2, Table 86): attributes with their
// defaults and legal ranges, read and written through MLME-GET/SET style
// calls that answer INVALID_PARAMETER, READ_ONLY or UNSUPPORTED_ATTRIBUTE.
#pragma once

#include <cstdint>

#include "bsn/mac/mac_address.hpp"
#include "bsn/mac/mac_constants.hpp"
#include "bsn/mac/mac_status.hpp"
#include "bsn/stack/bytes.hpp"

namespace bsn::mac {

// Attribute identifiers (Table 86).
enum class PibAttribute : uint8_t {
  kAckWaitDuration = 0x40,          // read-only, symbols
  kAssociationPermit = 0x41,
  kAutoRequest = 0x42,
  kBattLifeExt = 0x43,
  kBeaconPayloadLength = 0x46,      // set the payload with Mac::SetBeaconPayload
  kBeaconOrder = 0x47,              // read-only here: nonbeacon PAN (15)
  kBsn = 0x49,
  kCoordExtendedAddress = 0x4a,     // low 32 bits through the uint32 API; use MacPib directly
  kCoordShortAddress = 0x4b,
  kDsn = 0x4c,
  kMaxCsmaBackoffs = 0x4e,
  kMinBe = 0x4f,
  kPanId = 0x50,
  kPromiscuousMode = 0x51,
  kRxOnWhenIdle = 0x52,
  kShortAddress = 0x53,
  kSuperframeOrder = 0x54,          // read-only here: 15
  kTransactionPersistenceTime = 0x55,
  kAssociatedPanCoord = 0x56,
  kMaxBe = 0x57,
  kMaxFrameTotalWaitTime = 0x58,
  kMaxFrameRetries = 0x59,
  kResponseWaitTime = 0x5a,
};

struct MacPib {
  bool associationPermit = false;
  bool autoRequest = true;
  bool battLifeExt = false;
  uint8_t beaconPayload[kMaxBeaconPayloadLength] = {};
  uint8_t beaconPayloadLength = 0;
  uint8_t beaconOrder = 15;       // nonbeacon-enabled
  uint8_t superframeOrder = 15;
  uint8_t bsn = 0;                // random at reset
  ExtendedAddress coordExtendedAddress = 0;
  ShortAddress coordShortAddress = 0xffff;
  uint8_t dsn = 0;                // random at reset
  uint8_t maxCsmaBackoffs = 4;    // 0..5
  uint8_t minBe = 3;              // 0..macMaxBE
  uint8_t maxBe = 5;              // 3..8
  PanId panId = 0xffff;
  bool promiscuousMode = false;
  bool rxOnWhenIdle = false;
  ShortAddress shortAddress = 0xffff;
  uint16_t transactionPersistenceTime = 0x01f4;  // unit periods of aBaseSuperframeDuration
  bool associatedPanCoord = false;
  uint8_t maxFrameRetries = 3;    // 0..7
  uint8_t responseWaitTime = 32;  // 2..64, aBaseSuperframeDuration units
  // Not in the PIB: this device is the PAN coordinator (MLME-START).
  bool panCoordinator = false;
  // Not in the PIB: this device is a coordinator (MLME-START, the PAN
  // coordinator or a router): it answers beacon requests and association
  // requests and keeps an indirect queue for its devices (7.5.2.1.2, 7.5.3.1).
  bool coordinator = false;

  // macMaxFrameTotalWaitTime (7.4.2, Table 86) in symbols, from the
  // current CSMA parameters.
  uint32_t MaxFrameTotalWaitSymbols() const;
  TimeUs MaxFrameTotalWaitUs() const { return static_cast<TimeUs>(MaxFrameTotalWaitSymbols()) * kSymbolUs; }
  TimeUs ResponseWaitUs() const { return static_cast<TimeUs>(responseWaitTime) * kBaseSuperframeUs; }
  TimeUs TransactionPersistenceUs() const { return static_cast<TimeUs>(transactionPersistenceTime) * kBaseSuperframeUs; }

  // MLME-GET / MLME-SET with the ranges of Table 86.
  Status Get(PibAttribute aAttribute, uint32_t& aValue) const;
  Status Set(PibAttribute aAttribute, uint32_t aValue);
};

}  // namespace bsn::mac
