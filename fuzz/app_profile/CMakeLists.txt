# fuzz/app_profile/: libFuzzer targets for the host-link deframer and for
# every message decoder (one target per message type, from one source).
# Run e.g.
#   build/fuzz/fuzz/app_profile/host_link_deframer_fuzz fuzz/app_profile/corpus/host_link_deframer_fuzz -max_total_time=60
# Seed corpora in corpus/<target>/ are the interop test vectors (tests/app_profile).
add_executable(host_link_deframer_fuzz host_link_deframer_fuzz.cpp)
target_link_libraries(host_link_deframer_fuzz PRIVATE bsn_app_profile bsn_warnings)
target_link_options(host_link_deframer_fuzz PRIVATE -fsanitize=fuzzer)

set(app_fuzz_messages
  OrientationBatch RawBatch CalibrationState NodeStatus NodeInfo Command CommandResponse TimeSync
  NodeFrame CoordinatorEvent CoordinatorStatus CommandAck HostCommand OrientationDeltaBatch)
foreach(message ${app_fuzz_messages})
  string(TOLOWER ${message} lower)
  set(target app_${lower}_fuzz)
  add_executable(${target} message_fuzz.cpp)
  target_compile_definitions(${target} PRIVATE BSN_FUZZ_MESSAGE=bsn_${message})
  target_link_libraries(${target} PRIVATE bsn_app_profile bsn_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
