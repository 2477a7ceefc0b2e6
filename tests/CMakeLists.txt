# tests/: one subfolder per layer, each adding GoogleTest executables with
# bsn_add_test(NAME SOURCES... LIBS ...).
include(GoogleTest)

# One precompiled gtest.h for every test executable. REUSE_FROM needs the
# same compiler flags, which every test has (the project's, bsn_warnings,
# and -fPIE: so the anchor is an executable too, not a -fPIC library).
option(BSN_TEST_PCH "Precompile GoogleTest's header once for all tests" ON)
if(BSN_TEST_PCH)
  add_executable(bsn_test_pch test_pch_anchor.cpp)
  target_link_libraries(bsn_test_pch PRIVATE GTest::gtest GTest::gtest_main bsn_warnings)
  target_precompile_headers(bsn_test_pch PRIVATE <gtest/gtest.h>)
endif()

function(bsn_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main bsn_warnings)
  if(BSN_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM bsn_test_pch)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

add_subdirectory(stack)
add_subdirectory(mac)
add_subdirectory(host_sdk)
add_subdirectory(nwk)
add_subdirectory(crypto)  # crypto_test and mac_security_test (sources in tests/mac_security/)
add_subdirectory(mac_security_ota)  # the MAC state machine with frame security
add_subdirectory(phy)
add_subdirectory(node)
add_subdirectory(app_profile)
add_subdirectory(coordinator)
add_subdirectory(node_app)
add_subdirectory(sim)
add_subdirectory(mac_beacon)
add_subdirectory(view)  # the live view: server and browser test
add_subdirectory(faults)  # fault suite: reboots, restarts, interference, host-link noise, killed recorder
add_subdirectory(security_attacks)  # issue 10: spoofing, replay, tampering, floods, jamming, revocation
add_subdirectory(streaming)  # issue 9: the BSN streaming schedule
