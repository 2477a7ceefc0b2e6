# tests/mac: the MAC frame codec and the nonbeacon MAC.
bsn_add_test(mac_frame_test
  SOURCES frame_codec_test.cpp frame_examples.cpp
  LIBS bsn_mac)

# Interop with Wireshark's dissector (tshark -T json on a pcap we write).
bsn_add_test(mac_tshark_interop_test
  SOURCES tshark_interop_test.cpp frame_examples.cpp
  LIBS bsn_frame_tools)

# Frames written by another implementation (scapy) decode identically
# through `bsn frame decode --pcap --json`.
add_test(NAME mac_scapy_interop
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scapy_interop.py $<TARGET_FILE:bsn>)
set_tests_properties(mac_scapy_interop PROPERTIES LABELS interop TIMEOUT 120)

# Seed corpus writer for fuzz/mac (not a test).
add_executable(mac_write_fuzz_corpus write_fuzz_corpus.cpp frame_examples.cpp)
target_link_libraries(mac_write_fuzz_corpus PRIVATE bsn_mac bsn_warnings)

# The nonbeacon MAC: unit tests on a fake radio, scenarios in virtual time
# over the simulated Medium.
bsn_add_test(mac_test
  SOURCES mac_scenario_test.cpp mac_unit_test.cpp mac_rx_prefilter_test.cpp mac_association_repeat_test.cpp frame_examples.cpp
  LIBS bsn_mac bsn_stack_sim)

# `bsn frame` end to end: decode | encode round trip, malformed input, wrong arguments.
add_test(NAME mac_frame_cli
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/frame_cli_test.py $<TARGET_FILE:bsn>)
set_tests_properties(mac_frame_cli PROPERTIES LABELS interop TIMEOUT 120)
