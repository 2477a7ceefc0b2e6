// Wireshark's 802.15.4 dissector (not ours) reads the beacon-enabled
// traffic: superframe specification, GTS fields and the GTS request
// command as we meant them, no malformed packets. Skipped without tshark.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "beacon_harness.hpp"
#include "bsn/phy/pcap_sniffer.hpp"
#include "tshark_fields.hpp"

namespace bsn::mac::test {
namespace {


TEST(TsharkBeacon, DissectorReadsSuperframeAndGtsFields) {
  if (std::system("tshark -v > /dev/null 2>&1") != 0) GTEST_SKIP() << "tshark not installed (tools/setup.sh)";
  const std::string path = testing::TempDir() + "/bsn_beacon_gts.pcap";
  {
    BeaconStar star(1, 4);
    phy::PcapSniffer sniffer(star.medium, path);
    ASSERT_TRUE(sniffer.Ok());
    GtsManager manager(SuperframeTiming(3, 2));
    star.coordinator->gts = &manager;
    star.coordinator->beacons.SetBeaconContent(&manager);
    const DriftingClock networkClock(0, 123456);  // beacons carry the 6-octet timestamp
    star.coordinator->beacons.SetTimeSource(&networkClock);
    BeaconStartParams params;
    params.panId = kPan;
    params.beaconOrder = 3;
    params.superframeOrder = 2;
    params.battLifeExt = true;
    params.associationPermit = true;
    params.firstBeaconTime = 10000;
    ASSERT_EQ(star.coordinator->beacons.Start(params), Error::kNone);
    DeviceNode& device = *star.devices[0];
    device.shortAddress = 0x0042;
    device.tracker.Start(kPan, 0x0000);
    star.scheduler.RunUntil(20000);
    GtsCharacteristics request;
    request.length = 3;
    request.allocation = true;
    ASSERT_EQ(device.gts.Request(request, kPan, device.shortAddress, 9, device.csma, device.tracker.Sync()),
              Error::kNone);
    star.scheduler.RunUntil(10000 + 7 * 122880 + 5000);
    ASSERT_EQ(device.gtsConfirms, std::vector<Status>{Status::kSuccess});
    sniffer.Flush();
  }
  const std::string fields =
      " -e wpan.frame_type -e wpan.beacon_order -e wpan.superframe_order -e wpan.cap -e wpan.battery_ext"
      " -e wpan.bcn_coord -e wpan.assoc_permit -e wpan.gts.permit -e wpan.gts.count -e wpan.gts.address"
      " -e wpan.gtsreq.length -e wpan.gtsreq.type -e _ws.malformed";
  const auto rows = Rows(RunCapture("tshark -r '" + path + "' -T fields -E occurrence=f" + fields + " 2>/dev/null"));
  ASSERT_GE(rows.size(), 5u);  // 4 beacons and the command
  int beacons = 0, withDescriptor = 0, commands = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 13u) << "unexpected tshark output";
    EXPECT_TRUE(row[12].empty()) << "malformed packet";
    if (row[0] == "0x0000" || row[0] == "0") {
      ++beacons;
      EXPECT_EQ(std::stoi(row[1], nullptr, 0), 3);
      EXPECT_EQ(std::stoi(row[2], nullptr, 0), 2);
      const int cap = std::stoi(row[3], nullptr, 0);
      EXPECT_TRUE(cap == 15 || cap == 12) << cap;  // before and after the 3-slot GTS
      EXPECT_TRUE(IsSet(row[4])) << "battery life extension: " << row[4];
      EXPECT_TRUE(IsSet(row[5])) << "PAN coordinator: " << row[5];
      EXPECT_TRUE(IsSet(row[6])) << "association permit: " << row[6];
      EXPECT_TRUE(IsSet(row[7])) << "GTS permit: " << row[7];
      if (std::stoi(row[8], nullptr, 0) == 1) {
        ++withDescriptor;
        EXPECT_EQ(std::stoi(row[9], nullptr, 0), 0x0042);
        EXPECT_EQ(cap, 12);
      }
    } else if (row[0] == "0x0003" || row[0] == "3") {
      ++commands;
      EXPECT_EQ(std::stoi(row[10], nullptr, 0), 3);
      EXPECT_TRUE(IsSet(row[11])) << "allocation: " << row[11];
    }
  }
  EXPECT_GE(beacons, 4);
  EXPECT_EQ(commands, 1);
  EXPECT_EQ(beacons, 8);
  EXPECT_EQ(withDescriptor, 4);  // aGTSDescPersistenceTime beacons
}

}  // namespace
}  // namespace bsn::mac::test
