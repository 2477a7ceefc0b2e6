// A MAC for fuzz targets that drive the NWK (or what sits on it) with no
// air: every MLME request succeeds at once and does nothing; MCPS data
// is counted and checked against the NWK's frame budget.
#pragma once

#include <cstdint>
#include <cstdlib>

#include "bsn/nwk/nwk_data_service.hpp"

namespace bsn::fuzz {

struct NullMac final : nwk::MlmeSap, nwk::McpsDataSink {
  uint64_t ExtendedAddress() const override { return 0x00124b0000000001; }
  Error StartEdScan(uint32_t) override { return Error::kNone; }
  Error StartActiveScan(uint32_t) override { return Error::kNone; }
  Error StartNetwork(uint16_t, uint8_t, bool) override { return Error::kNone; }
  Error Associate(uint8_t, uint16_t, uint16_t, uint8_t) override { return Error::kNone; }
  Error RespondAssociation(uint64_t, uint16_t, uint8_t) override { return Error::kNone; }
  void SetShortAddress(uint16_t) override {}
  void SetPanId(uint16_t) override {}
  void SetChannel(uint8_t) override {}
  void SetAssociationPermit(bool) override {}
  void SetBeaconPayload(ByteView) override {}
  void Reset() override {}
  Error SendMacData(uint16_t, ByteView aMsdu) override {
    if (aMsdu.size > nwk::kMaxNwkFrameLength) std::abort();
    ++sent;
    return Error::kNone;
  }
  uint64_t sent = 0;
};

}  // namespace bsn::fuzz
