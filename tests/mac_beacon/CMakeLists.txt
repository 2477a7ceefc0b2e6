# tests/mac_beacon: beacon-enabled superframe, slotted CSMA-CA, beacon
# tracking and network time, in virtual time over the simulated Medium.
bsn_add_test(mac_beacon_test
  SOURCES superframe_test.cpp beacon_air_test.cpp network_time_test.cpp gts_test.cpp tshark_beacon_test.cpp
  LIBS bsn_mac_beacon bsn_stack_sim)

# `bsn bench sync --json` end to end (issue 9 acceptance keys and target).
add_test(NAME mac_beacon_bench_sync_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bench_sync_cli_test.py $<TARGET_FILE:bsn>)
set_tests_properties(mac_beacon_bench_sync_cli PROPERTIES LABELS interop TIMEOUT 300)

# bsn::mac::Mac in a beacon-enabled PAN (MLME-START with BO/SO, MLME-SYNC,
# SYNC-LOSS, slotted CSMA-CA in the CAP with the Mac's ACKs and retries),
# and the BSN schedule's slots through the Mac.
bsn_add_test(mac_beacon_mode_test
  SOURCES mac_beacon_mode_test.cpp mac_bsn_schedule_test.cpp mac_gts_test.cpp
  LIBS bsn_mac_beacon bsn_stack_sim)
