# tests/host_sdk/: the host SDK (loss, clock, orientation, recording,
# transports, decoding, export, CLI) and the Python module.
bsn_add_test(host_sdk_loss_test SOURCES loss_tracker_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_clock_test SOURCES clock_mapper_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_orientation_test SOURCES orientation_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_recording_test SOURCES recording_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_transport_test SOURCES transport_test.cpp LIBS bsn_host util)
bsn_add_test(host_sdk_decoder_test SOURCES decoder_test.cpp node_restart_test.cpp node_identity_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_export_test SOURCES export_test.cpp LIBS bsn_host)
bsn_add_test(host_sdk_stream_test SOURCES stream_test.cpp LIBS bsn_host)

# Python module and CLI tests (pytest under Debian's /usr/bin/python3).
add_test(NAME host_sdk_python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(host_sdk_python PROPERTIES
  ENVIRONMENT "PYTHONPATH=${BSN_PYTHON_MODULE_DIR};BSN_CLI=$<TARGET_FILE:bsn>;MPLBACKEND=Agg"
  LABELS python TIMEOUT 300)
bsn_add_test(host_sdk_command_test SOURCES command_test.cpp LIBS bsn_host)
# The decoder's fast parsers (internal header) against nanopb.
bsn_add_test(host_sdk_fast_parse_test SOURCES fast_parse_test.cpp LIBS bsn_host)
target_include_directories(host_sdk_fast_parse_test PRIVATE ${PROJECT_SOURCE_DIR}/host_sdk/src)
# A node in the compact (delta) orientation mode decoded by the host.
bsn_add_test(host_sdk_node_delta_test SOURCES node_delta_stream_test.cpp LIBS bsn_host bsn_node_app bsn_stack_sim)
# Several coordinators merged into one host time base (bench/host_sdk's multichannel core).
bsn_add_test(host_sdk_merge_test SOURCES stream_merger_test.cpp LIBS bsn_host bsn_multichannel_bench)
