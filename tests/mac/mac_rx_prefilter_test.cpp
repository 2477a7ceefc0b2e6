// The receive pre-filter (Mac::PreFilterRx): frames not for this device are
// dropped from their header octets alone, and every frame still lands in
// the counter the full decode gives it (FCS first, then structure, then
// filtering), whether the radio checked the FCS or left it to the MAC.
#include <gtest/gtest.h>

#include "bsn/mac/mac.hpp"
#include "bsn/stack/crc16.hpp"
#include "bsn/stack/virtual_scheduler.hpp"
#include "fake_radio.hpp"
#include "frame_test_util.hpp"
#include "mac_sim_util.hpp"

namespace bsn::mac::test {
namespace {

constexpr PanId kOurPan = 0xabcd;

struct PrefilterFixture {
  PrefilterFixture() : scheduler(3), radio(scheduler), mac(scheduler, radio, scheduler.CreateRng(5), 0x00124b00000000aaULL, upper) {
    upper.scheduler = &scheduler;
    EXPECT_EQ(mac.MlmeSet(PibAttribute::kPanId, kOurPan), Status::kSuccess);
    EXPECT_EQ(mac.MlmeSet(PibAttribute::kShortAddress, 0x0001), Status::kSuccess);
    EXPECT_EQ(mac.MlmeSet(PibAttribute::kRxOnWhenIdle, 1), Status::kSuccess);
  }
  // Hands the MAC a frame as a radio would, with or without its own FCS check.
  void Receive(const std::vector<uint8_t>& aPsdu, phy::RxFcs aFcs = phy::RxFcs::kUnknown) {
    phy::RxFrame frame{aPsdu.data(), static_cast<uint8_t>(aPsdu.size()), -50, 200, scheduler.Now(), 11};
    frame.fcs = aFcs;
    mac.HandleRxDone(frame);
  }
  VirtualScheduler scheduler;
  FakeRadio radio;
  Recorder upper;
  Mac mac;
};

std::vector<uint8_t> WithFcs(std::vector<uint8_t> aBody) {
  const uint16_t fcs = Crc16Itu(aBody.data(), aBody.size());
  aBody.push_back(static_cast<uint8_t>(fcs));
  aBody.push_back(static_cast<uint8_t>(fcs >> 8));
  return aBody;
}

// A 2006 data frame, PAN ID compression, short addresses (FCF 0x9869 with
// security), to device 0x0009 of our PAN from 0x0005, ENC-MIC-32 with key id
// mode 1 (security control 0x0d, frame counter 7, key index 1), then
// aContent octets of payload and MIC.
std::vector<uint8_t> SecuredDataToOther(size_t aContent) {
  std::vector<uint8_t> body = Hex("69 98 01 cd ab 09 00 05 00 0d 07 00 00 00 01");
  body.resize(body.size() + aContent, 0x5a);
  return WithFcs(body);
}

TEST(MacRxPrefilter, SecuredFrameForAnotherDeviceIsFilteredUnlessItsMicIsCut) {
  PrefilterFixture f;
  f.Receive(SecuredDataToOther(8));  // 4 payload octets and the 4-octet MIC
  EXPECT_EQ(f.mac.Counters().rxFiltered, 1u);
  f.Receive(SecuredDataToOther(3));  // shorter than its MIC: the decoder's fault, not a filter drop
  EXPECT_EQ(f.mac.Counters().rxMalformed, 1u);
  EXPECT_EQ(f.mac.Counters().rxFiltered, 1u);
  std::vector<uint8_t> corrupt = SecuredDataToOther(8);
  corrupt[12] ^= 0x04;
  f.Receive(corrupt);
  EXPECT_EQ(f.mac.Counters().rxFcsErrors, 1u);
  EXPECT_EQ(f.mac.Counters().rxFiltered, 1u);
  EXPECT_TRUE(f.upper.received.empty());
}

TEST(MacRxPrefilter, AcksAreCountedAsTheDecoderCountsThem) {
  PrefilterFixture f;
  f.Receive(WithFcs(Hex("02 00 17")));  // a well-formed ACK nobody waits for
  EXPECT_EQ(f.mac.Counters().rxAcks, 1u);
  std::vector<uint8_t> corrupt = WithFcs(Hex("02 00 18"));
  corrupt[2] ^= 0x01;
  f.Receive(corrupt);
  EXPECT_EQ(f.mac.Counters().rxFcsErrors, 1u);
  f.Receive(WithFcs(Hex("42 00 19")));  // PAN ID compression without addresses (7.2.1.1.5)
  EXPECT_EQ(f.mac.Counters().rxMalformed, 1u);
  f.Receive(WithFcs(Hex("02 00 1a 00")));  // an octet after the MHR
  EXPECT_EQ(f.mac.Counters().rxMalformed, 2u);
  EXPECT_EQ(f.mac.Counters().rxAcks, 1u);
}

TEST(MacRxPrefilter, RadioFcsVerdictDecidesForEveryFrame) {
  PrefilterFixture f;
  // To us (0x0001), open, good CRC: delivered whether or not the radio checked.
  const std::vector<uint8_t> toUs = WithFcs(Hex("41 88 21 cd ab 01 00 05 00 aa bb"));
  f.Receive(toUs, phy::RxFcs::kValid);
  f.scheduler.RunFor(Milliseconds(5));
  f.Receive(WithFcs(Hex("41 88 22 cd ab 01 00 05 00 aa bb")), phy::RxFcs::kUnknown);
  f.scheduler.RunFor(Milliseconds(5));
  EXPECT_EQ(f.upper.received.size(), 2u);
  // A radio that flags the FCS bad is believed, for us or not.
  f.Receive(WithFcs(Hex("41 88 23 cd ab 01 00 05 00 aa bb")), phy::RxFcs::kInvalid);
  f.Receive(WithFcs(Hex("41 88 24 cd ab 09 00 05 00 aa bb")), phy::RxFcs::kInvalid);
  EXPECT_EQ(f.mac.Counters().rxFcsErrors, 2u);
  EXPECT_EQ(f.mac.Counters().rxFiltered, 0u);
  EXPECT_EQ(f.upper.received.size(), 2u);
  // Another PAN's frame, and one to another EUI-64 (FCF 0x8c41: extended destination).
  f.Receive(WithFcs(Hex("41 88 25 11 11 01 00 05 00")), phy::RxFcs::kValid);
  f.Receive(WithFcs(Hex("41 8c 26 cd ab 22 11 00 00 00 4b 12 00 05 00")), phy::RxFcs::kValid);
  EXPECT_EQ(f.mac.Counters().rxFiltered, 2u);
  // Our EUI-64 (00:12:4b:00:00:00:00:aa, least significant octet first) gets through.
  f.Receive(WithFcs(Hex("41 8c 27 cd ab aa 00 00 00 00 4b 12 00 05 00")), phy::RxFcs::kValid);
  f.scheduler.RunFor(Milliseconds(5));
  EXPECT_EQ(f.upper.received.size(), 3u);
}

}  // namespace
}  // namespace bsn::mac::test
