# tests/faults: the fault suite (issue 10 item 5).
# The host side: host-link noise, and a recording process killed with SIGKILL.
bsn_add_test(faults_test
  SOURCES host_link_noise_test.cpp recording_kill_test.cpp
  LIBS bsn_host)

# The network side, in virtual time: node reboot, coordinator restart,
# interference burst. The harness (fault_network.*) is the bsn_fault_network
# library of bench/soak/CMakeLists.txt (the soak runs it too).
if(TARGET bsn_fault_network)
  bsn_add_test(faults_network_test
    SOURCES node_reboot_test.cpp coordinator_restart_test.cpp interference_burst_test.cpp router_loss_test.cpp router_admission_test.cpp
    LIBS bsn_fault_network)

  # The soak program for 30 virtual seconds: it runs, prints its table and
  # stays inside its memory bound (the hour is `bsn bench soak`).
  add_test(NAME soak_smoke_test COMMAND bench_soak --nodes 4 --seconds 30 --warmup 10 --report 10)
  set_tests_properties(soak_smoke_test PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "heap .* KB .*: ok")
endif()
