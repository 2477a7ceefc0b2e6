// PcapSniffer: a Medium observer that writes every 802.15.4 frame put on
// the air to a pcap file, stamped with the virtual time of its SHR start.
// Link types: LINKTYPE_IEEE802_15_4_WITHFCS (195), or LINKTYPE_IEEE802_15_4_TAP
// (283) whose TLVs carry the FCS type and the channel. Host only (uses
// stdio); a write failure is remembered and reported by Ok().
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "bsn/phy/medium.hpp"

namespace bsn::phy {

enum class PcapLinkType : uint32_t {
  kIeee802154WithFcs = 195,
  kIeee802154Tap = 283,
};

class PcapSniffer final : public MediumObserver {
 public:
  // Opens (truncates) aPath and registers with aMedium. Check Ok().
  PcapSniffer(Medium& aMedium, const std::string& aPath,
              PcapLinkType aLinkType = PcapLinkType::kIeee802154WithFcs);
  ~PcapSniffer() override;
  PcapSniffer(const PcapSniffer&) = delete;
  PcapSniffer& operator=(const PcapSniffer&) = delete;

  bool Ok() const { return mFile != nullptr && !mFailed; }
  uint64_t FramesWritten() const { return mFrames; }
  void Flush();

  void HandleTxStart(const TxTrace& aTx) override;
  bool ObservesRxOutcomes() const override { return false; }

 private:
  void Write(const void* aData, size_t aLength);

  Medium& mMedium;
  std::FILE* mFile = nullptr;
  PcapLinkType mLinkType;
  bool mFailed = false;
  uint64_t mFrames = 0;
};

// Builds the pcap global header (24 octets, microsecond timestamps,
// little-endian) into aOut.
void WritePcapGlobalHeader(uint8_t aOut[24], PcapLinkType aLinkType);

}  // namespace bsn::phy
