# fuzz/coordinator/: host-link input into a formed coordinator. Run e.g.
#   build/fuzz/fuzz/coordinator/coordinator_host_input_fuzz fuzz/coordinator/corpus/coordinator_host_input_fuzz -max_total_time=60
add_executable(coordinator_host_input_fuzz coordinator_host_input_fuzz.cpp)
target_link_libraries(coordinator_host_input_fuzz PRIVATE bsn_coordinator bsn_stack_sim bsn_warnings)
target_link_options(coordinator_host_input_fuzz PRIVATE -fsanitize=fuzzer)

# The trust-centre commands of a router's children (Update-Device, Remove-
# Device, Tunnel, Switch-Key, Transport-Key) and the receivers that parse them.
#   build/fuzz/fuzz/coordinator/trust_centre_frames_fuzz fuzz/coordinator/corpus/trust_centre_frames_fuzz -max_total_time=60
add_executable(trust_centre_frames_fuzz trust_centre_frames_fuzz.cpp)
target_link_libraries(trust_centre_frames_fuzz PRIVATE bsn_coordinator bsn_stack_sim bsn_warnings)
target_link_options(trust_centre_frames_fuzz PRIVATE -fsanitize=fuzzer)
