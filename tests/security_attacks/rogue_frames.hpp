// Frames a rogue builds by hand (tests only): a BSN-profile orientation
// batch for the coordinator in a NWK frame from a spoofed source, and the
// MAC data frame that carries it, unsecured. Shared by the attack suite
// and the fault suite's router tests.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "bsn/app/profile_ids.hpp"
#include "bsn/crypto/software_aes_engine.hpp"
#include "bsn/mac/frame.hpp"
#include "bsn/mac/security/frame_ccm.hpp"
#include "bsn/mac/security/network_security.hpp"
#include "bsn/nwk/aps_frame.hpp"
#include "bsn/nwk/nwk_frame.hpp"

namespace bsn::rogue {

// NWK data to the coordinator (0x0000) "from" aSpoofedSource, carrying
// aMarker as an APS orientation batch to the coordinator's endpoint.
inline std::vector<uint8_t> NwkBatchToCoordinator(uint16_t aSpoofedSource, uint8_t aSequence, ByteView aMarker,
                                                  uint8_t aRadius = 1) {
  uint8_t aps[64] = {};
  ByteWriter apsWriter(aps, sizeof(aps));
  nwk::ApsHeader header;
  header.dstEndpoint = app::kCoordinatorEndpoint;
  header.cluster = static_cast<uint16_t>(app::ClusterId::kOrientationBatch);
  header.profile = app::kProfileId;
  header.srcEndpoint = app::kNodeEndpoint;
  header.counter = aSequence;
  EXPECT_EQ(nwk::WriteApsFrame(header, aMarker, apsWriter), Error::kNone);
  uint8_t nsdu[100] = {};
  ByteWriter writer(nsdu, sizeof(nsdu));
  nwk::NwkHeader nwkHeader;
  nwkHeader.dst = 0x0000;
  nwkHeader.src = aSpoofedSource;
  nwkHeader.radius = aRadius;
  nwkHeader.seq = aSequence;
  EXPECT_EQ(nwk::WriteNwkFrame(nwkHeader, apsWriter.Written(), writer), Error::kNone);
  return std::vector<uint8_t>(nsdu, nsdu + writer.Length());
}

// An unsecured MAC data frame aSource -> aMacDst in PAN aPan (acked, PAN ID compressed).
inline mac::Frame DataFrame(uint16_t aPan, uint16_t aSource, uint8_t aSequence, const std::vector<uint8_t>& aPayload,
                            uint16_t aMacDst = 0x0000) {
  mac::Frame frame;
  frame.type = static_cast<uint8_t>(mac::FrameType::kData);
  frame.ackRequest = true;
  frame.panIdCompression = true;
  frame.sequence = aSequence;
  frame.dstPanId = aPan;
  frame.dst = mac::MacAddress::Short(aMacDst);
  frame.srcPanId = aPan;
  frame.src = mac::MacAddress::Short(aSource);
  frame.payload = ByteView(aPayload.data(), aPayload.size());
  return frame;
}

// The PSDU of aFrame as written (FCS included).
inline std::vector<uint8_t> Written(const mac::Frame& aFrame) {
  std::vector<uint8_t> psdu(127);
  ByteWriter writer(psdu.data(), psdu.size());
  EXPECT_EQ(mac::WriteFrame(aFrame, writer), Error::kNone);
  psdu.resize(writer.Length());
  return psdu;
}

// aFrame secured as the network would (ENC-MIC-32, the network key's id)
// under aKey, as if sent by aSource with frame counter aCounter.
inline std::vector<uint8_t> SecuredAs(const uint8_t aKey[16], uint64_t aSource, uint32_t aCounter, mac::Frame aFrame) {
  crypto::SoftwareAesEngine aes;
  aFrame.securityEnabled = true;
  aFrame.security.level = mac::SecurityLevel::kEncMic32;
  aFrame.security.keyIdMode = mac::KeyIdMode::kIndex;
  aFrame.security.keyIndex = mac::kNetworkKeyIndex;
  aFrame.security.frameCounter = aCounter;
  std::vector<uint8_t> psdu(127);
  size_t length = 0;
  EXPECT_EQ(mac::WriteSecuredFrame(aes, aKey, aSource, aFrame, MutableByteView(psdu.data(), psdu.size()), length),
            Error::kNone);
  psdu.resize(length);
  return psdu;
}

}  // namespace bsn::rogue
