# fuzz/mac: the 802.15.4 frame parser. Run:
#   build/fuzz/fuzz/mac/mac_frame_fuzz fuzz/mac/corpus -max_total_time=60
# The corpus holds every example frame of tests/mac (one file each).
add_executable(mac_frame_fuzz frame_fuzz.cpp)
target_link_libraries(mac_frame_fuzz PRIVATE bsn_mac bsn_stack bsn_warnings)
target_link_options(mac_frame_fuzz PRIVATE -fsanitize=fuzzer)

# The MAC receive path: a PAN coordinator fed a sequence of frames.
#   build/fuzz/fuzz/mac/mac_rx_fuzz fuzz/mac/corpus -max_total_time=60
add_executable(mac_rx_fuzz mac_rx_fuzz.cpp)
target_link_libraries(mac_rx_fuzz PRIVATE bsn_mac bsn_stack_sim bsn_warnings)
target_link_options(mac_rx_fuzz PRIVATE -fsanitize=fuzzer)

# The coordinator's slot-batch restorer (BSN schedule slot frames).
#   build/fuzz/fuzz/mac/mac_slot_batch_fuzz fuzz/mac/slot_batch_corpus -max_total_time=60
add_executable(mac_slot_batch_fuzz slot_batch_fuzz.cpp)
target_link_libraries(mac_slot_batch_fuzz PRIVATE bsn_mac_beacon bsn_app_profile bsn_warnings)
target_link_options(mac_slot_batch_fuzz PRIVATE -fsanitize=fuzzer)
