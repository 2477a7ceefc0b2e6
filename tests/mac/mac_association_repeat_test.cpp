// A device that asks to associate again before it polled for the first
// answer: once one answer is delivered the coordinator drops the others
// still waiting, so no stale copy expires later and reports the device as
// never answered (the NWK layer would then free the address of a device
// that holds it: Ota.TwentyFourDevicesJoin).
#include <gtest/gtest.h>

#include "mac_sim_util.hpp"

namespace bsn::mac::test {
namespace {

TEST(MacAssociation, DeliveredAnswerDropsTheStaleOnesForTheSameDevice) {
  Star star(1);
  Node& coordinator = *star.coordinator;
  Node& device = *star.devices[0];
  coordinator.upper.nextAddress = 0x4242;
  const ExtendedAddress eui = device.mac.GetExtendedAddress();
  // Two answers as to two requests whose first poll never came.
  ASSERT_EQ(coordinator.mac.MlmeAssociateResponse(eui, 0x4242, AssociationStatus::kSuccess), Status::kSuccess);
  ASSERT_EQ(coordinator.mac.MlmeAssociateResponse(eui, 0x4242, AssociationStatus::kSuccess), Status::kSuccess);
  EXPECT_EQ(coordinator.mac.PendingTransactions(), 2u);

  // The device's next attempt gets a third answer queued; its poll gets the oldest.
  CapabilityInfo capability;
  capability.allocateAddress = true;
  ASSERT_EQ(device.mac.MlmeAssociateRequest(kChannel, kPan, MacAddress::Short(0x0000), capability), Status::kSuccess);
  star.scheduler.RunFor(Seconds(2));
  ASSERT_EQ(device.upper.associateConfirms.size(), 1u);
  EXPECT_EQ(device.upper.associateConfirms[0].second, Status::kSuccess);
  EXPECT_EQ(device.mac.Pib().shortAddress, 0x4242);

  // Past macTransactionPersistenceTime (7.68 s): one delivery, nothing expired.
  star.scheduler.RunFor(Seconds(10));
  ASSERT_EQ(coordinator.upper.commStatus.size(), 1u);
  EXPECT_EQ(coordinator.upper.commStatus[0].second, Status::kSuccess);
  EXPECT_EQ(coordinator.mac.PendingTransactions(), 0u);
}

}  // namespace
}  // namespace bsn::mac::test
