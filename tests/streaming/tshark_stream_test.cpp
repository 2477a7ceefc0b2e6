// Wireshark's 802.15.4 dissector (not ours) reads the BSN schedule's air:
// the beacons are standard beacons (orders, final CAP slot, no GTS) with
// the timestamp + schedule as beacon payload, the slot frames are data
// frames without destination address from their nodes; nothing malformed.
// Skipped without tshark.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bsn/phy/pcap_sniffer.hpp"
#include "bsn_star.hpp"
#include "../mac_beacon/tshark_fields.hpp"

namespace bsn::mac::test {
namespace {

int Int(const std::string& aCell) { return aCell.empty() ? -1 : std::stoi(aCell, nullptr, 0); }

TEST(TsharkStream, BeaconsAndSlotFramesAreStandardFrames) {
  if (std::system("tshark -v > /dev/null 2>&1") != 0) GTEST_SKIP() << "tshark not installed (tools/setup.sh)";
  const std::string path = testing::TempDir() + "/bsn_stream.pcap";
  size_t scheduleOctets = 0;
  {
    StreamStar star(3, 100);
    phy::PcapSniffer sniffer(star.medium, path);
    ASSERT_TRUE(sniffer.Ok());
    ASSERT_EQ(star.Start(), Error::kNone);
    star.scheduler.RunUntil(10000 + 5 * 61440 + 1000);  // six beacons and their superframes
    scheduleOctets = star.coordinator->schedule.CurrentSchedule().EncodedLength();
    sniffer.Flush();
  }
  const std::string fields =
      " -e wpan.frame_type -e wpan.beacon_order -e wpan.superframe_order -e wpan.cap -e wpan.gts.count"
      " -e wpan.dst_addr_mode -e wpan.src16 -e frame.len -e _ws.malformed";
  // The slot frames' payload is filler here, which tshark's heuristic
  // Lightweight Mesh dissector would claim: keep it out of the way.
  const auto rows = Rows(RunCapture("tshark --disable-protocol lwm -r '" + path + "' -T fields -E occurrence=f" + fields +
                                 " 2>/dev/null"),
                         9);
  int beacons = 0, data = 0;
  for (const auto& row : rows) {
    EXPECT_TRUE(row[8].empty()) << "malformed packet";
    const int type = Int(row[0]);
    if (type == 0) {
      ++beacons;
      EXPECT_EQ(Int(row[1]), 2);
      EXPECT_EQ(Int(row[2]), 0);
      EXPECT_EQ(Int(row[3]), 7);  // final CAP slot: the slot area follows
      EXPECT_EQ(Int(row[4]), 0);  // no GTS descriptors
      // MHR 7 + superframe 2 + GTS 1 + pending 1 + timestamp 6 + schedule + FCS 2;
      // the first beacon has no previous superframe to acknowledge (no bitmap octet).
      EXPECT_EQ(Int(row[7]), static_cast<int>(19 + scheduleOctets - (beacons == 1 ? 1 : 0)));
    } else if (type == 1) {
      ++data;
      EXPECT_EQ(Int(row[5]), 0);  // no destination address: to the PAN coordinator
      const int src = Int(row[6]);
      EXPECT_TRUE(src >= 0x0100 && src <= 0x0102) << row[6];
    } else {
      ADD_FAILURE() << "unexpected frame type " << row[0];
    }
  }
  EXPECT_EQ(beacons, 6);
  EXPECT_GE(data, 3 * 5);
}

}  // namespace
}  // namespace bsn::mac::test
