// A rotation's Transport-Key that finds the NWK/MAC queue full (in a
// beacon-enabled PAN it drains only through the CAP) waits for room: the
// coordinator is told to send that copy again later (kBusy), a bounded
// number of times per rotation, and only then is a refused copy a failure.
// Other refusals stay failures at once. docs/security.md "Key rotation".
#include <gtest/gtest.h>

#include "bsn/coordinator/coordinator_security.hpp"
#include "bsn/crypto/software_aes_engine.hpp"

namespace bsn::coordinator::test {
namespace {

constexpr uint64_t kCoordinatorIeee = 0x00124b0000c0ffeeULL;
constexpr uint64_t kNodeIeee = 0x00124b0000a10001ULL;
constexpr uint16_t kNodeShort = 0x0235;
// The published example install code (key_transport_test.cpp), CRC included.
constexpr uint8_t kInstallCode[kInstallCodeLength] = {0x83, 0xfe, 0xd3, 0x40, 0x7a, 0x93, 0x97, 0x23, 0xa5,
                                                      0xc6, 0x39, 0xb2, 0x69, 0x16, 0xd5, 0x05, 0xc3, 0xb5};

// The NWK as the rotation sees it: takes a frame or refuses it with aAnswer.
struct QueueSink final : nwk::NldeDataSink {
  Error SendNwkData(uint16_t aDst, ByteView, uint8_t) override {
    ++offered;
    lastDst = aDst;
    if (answer == Error::kNone) ++taken;
    return answer;
  }
  Error answer = Error::kNone;
  uint32_t offered = 0;
  uint32_t taken = 0;
  uint16_t lastDst = 0;
};

struct CountingKeys final : NetworkKeySource {
  void GenerateNetworkKey(uint8_t aKey[crypto::kAesKeySize]) override {
    for (size_t i = 0; i < crypto::kAesKeySize; ++i) aKey[i] = static_cast<uint8_t>(draws + 1 + i);
    ++draws;
  }
  uint8_t draws = 0;
};

class KeyRotationRoomTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const uint8_t networkKey[crypto::kAesKeySize] = {0xaa};
    ASSERT_EQ(mSecurity.Init(networkKey, kCoordinatorIeee), Error::kNone);
    ASSERT_EQ(mSecurity.CommissionNode(kNodeIeee, ByteView(kInstallCode, sizeof(kInstallCode))), Error::kNone);
    mSecurity.SetKeySource(&mKeys);
    ASSERT_EQ(mSecurity.BeginKeyRotation(), Error::kNone);
  }
  Error Send() { return mSecurity.SendNextKey(kNodeIeee, kNodeShort, mSink); }

  crypto::SoftwareAesEngine mAes;
  CoordinatorSecurity mSecurity{mAes, nullptr};
  CountingKeys mKeys;
  QueueSink mSink;
};

TEST_F(KeyRotationRoomTest, AFullQueueMakesTheCopyWaitAndItIsSentOnceThereIsRoom) {
  mSink.answer = Error::kNoBufs;
  EXPECT_EQ(Send(), Error::kBusy);
  EXPECT_EQ(Send(), Error::kBusy);
  mSink.answer = Error::kNone;  // frames drained in the CAP
  EXPECT_EQ(Send(), Error::kNone);
  const CoordinatorSecurityCounters& counters = mSecurity.Counters();
  EXPECT_EQ(counters.nextKeySendsDeferred, 2u);
  EXPECT_EQ(counters.nextKeySendFailures, 0u);
  EXPECT_EQ(counters.nextKeysSent, 1u);
  EXPECT_EQ(mSink.taken, 1u);
  EXPECT_EQ(mSink.lastDst, kNodeShort);
}

TEST_F(KeyRotationRoomTest, TheWaitsOfARotationAreBoundedThenARefusedCopyIsAFailure) {
  mSink.answer = Error::kNoBufs;
  for (uint16_t i = 0; i < kMaxNextKeyRoomWaits; ++i) ASSERT_EQ(Send(), Error::kBusy) << i;
  EXPECT_EQ(Send(), Error::kNoBufs);  // a channel that lets nothing out: the rotation moves on
  EXPECT_EQ(Send(), Error::kNoBufs);
  EXPECT_EQ(mSecurity.Counters().nextKeySendsDeferred, kMaxNextKeyRoomWaits);
  EXPECT_EQ(mSecurity.Counters().nextKeySendFailures, 2u);
  // The next rotation may wait again.
  ASSERT_EQ(mSecurity.BeginKeyRotation(), Error::kNone);
  EXPECT_EQ(Send(), Error::kBusy);
}

TEST_F(KeyRotationRoomTest, OtherRefusalsAreFailuresAtOnce) {
  mSink.answer = Error::kInvalidState;
  EXPECT_EQ(Send(), Error::kInvalidState);
  EXPECT_EQ(mSecurity.SendNextKey(kNodeIeee + 1, 0x0300, mSink), Error::kNotFound);  // not commissioned here
  EXPECT_EQ(mSecurity.Counters().nextKeySendFailures, 2u);
  EXPECT_EQ(mSecurity.Counters().nextKeySendsDeferred, 0u);
}

}  // namespace
}  // namespace bsn::coordinator::test
