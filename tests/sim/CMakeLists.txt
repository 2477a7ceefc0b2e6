# tests/sim: scenario parsing, the star network, rangetest.
bsn_add_test(sim_test
  SOURCES scenario_test.cpp star_network_test.cpp range_test_test.cpp body_model_test.cpp
    body_scenario_test.cpp motion_script_test.cpp crystal_clock_test.cpp join_retry_test.cpp
  LIBS bsn_sim)

# The command line: a bad key exits 2 naming the key; --json is valid JSON
# with the documented structure; rangetest --json has the issue's keys.
add_test(NAME sim_cli_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim_cli_test.py $<TARGET_FILE:bsn>)
set_tests_properties(sim_cli_test PROPERTIES LABELS unit)

# lower-body-7 walking through coordinator, nodes and the host SDK.
bsn_add_test(sim_body_test SOURCES body_network_test.cpp LIBS bsn_sim_body)

# Real-time serving: TCP clients, the pty, the sim: URI (at most ~2 s wall each).
bsn_add_test(sim_serve_test SOURCES realtime_serve_test.cpp LIBS bsn_sim_serve)

# Body-scenario features: crystal errors, [channel_model], formation on the
# quietest channel of a mask under Wi-Fi.
bsn_add_test(sim_body_features_test SOURCES body_features_test.cpp LIBS bsn_sim_body)

# The body presets end to end (a few virtual seconds each).
bsn_add_test(sim_body_presets_test SOURCES body_presets_test.cpp LIBS bsn_sim_body)
add_test(NAME sim_serve_cli_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim_serve_cli_test.py $<TARGET_FILE:bsn>)
set_tests_properties(sim_serve_cli_test PROPERTIES LABELS unit)

# lower-body-7 with mac_mode bsn: beacon-enabled PAN, samples in BSN slots.
bsn_add_test(sim_body_bsn_test SOURCES body_bsn_test.cpp LIBS bsn_sim_body)
