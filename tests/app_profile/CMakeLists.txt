# tests/app_profile: messages, samples, frame budget, host-link framing, and
# interop with the standard protobuf library (python3-protobuf).

bsn_add_test(app_profile_messages_test
  SOURCES messages_test.cpp samples_test.cpp budget_test.cpp delta_batch_test.cpp
  LIBS bsn_app_profile)

bsn_add_test(app_profile_host_link_test
  SOURCES cobs_test.cpp host_link_frame_test.cpp host_link_stream_test.cpp
  LIBS bsn_app_profile)
# cobs.hpp is internal to app_profile.
target_include_directories(app_profile_host_link_test PRIVATE ${PROJECT_SOURCE_DIR}/app_profile/src)

# Python modules from the same .proto files, generated at build time.
find_program(BSN_PROTOC protoc REQUIRED)  # Debian protobuf-compiler
set(app_py_dir ${CMAKE_CURRENT_BINARY_DIR}/python)
set(app_py_outputs)
set(app_proto_files)
foreach(name ${BSN_APP_PROTOS})
  list(APPEND app_py_outputs ${app_py_dir}/${name}_pb2.py)
  list(APPEND app_proto_files ${BSN_APP_PROTO_DIR}/${name}.proto)
endforeach()
add_custom_command(
  OUTPUT ${app_py_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${app_py_dir}
  COMMAND ${BSN_PROTOC} -I ${BSN_APP_PROTO_DIR} --python_out=${app_py_dir} ${app_proto_files}
  DEPENDS ${app_proto_files}
  COMMENT "protoc --python_out: BSN profile"
  VERBATIM)
add_custom_target(app_profile_python_protos DEPENDS ${app_py_outputs})

add_executable(app_profile_interop_tool interop_tool.cpp interop_cases.cpp)
target_link_libraries(app_profile_interop_tool PRIVATE bsn_app_profile bsn_warnings)
add_dependencies(app_profile_interop_tool app_profile_python_protos)

# One ctest per case; the list matches interop_cases.cpp and interop_test.py.
set(app_interop_cases
  orientation_quaternion orientation_dcm raw_batch calibration_state node_status node_info
  command_set_rate command_set_label command_reboot command_response time_sync
  node_frame coordinator_event_formed coordinator_event_left coordinator_status command_ack
  host_command_forward host_command_permit_join)
foreach(case ${app_interop_cases})
  add_test(NAME app_profile_interop.${case}
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interop_test.py
            --tool $<TARGET_FILE:app_profile_interop_tool> --python-dir ${app_py_dir}
            --work-dir ${CMAKE_CURRENT_BINARY_DIR}/interop --case ${case})
  set_tests_properties(app_profile_interop.${case} PROPERTIES LABELS "unit;interop")
endforeach()

# The host-link framing against an independent reference (python binascii
# CRC-16/CCITT-FALSE, protobuf decoding of every record body).
add_executable(app_profile_host_link_stream_tool host_link_stream_tool.cpp)
target_link_libraries(app_profile_host_link_stream_tool PRIVATE bsn_app_profile bsn_warnings)
add_dependencies(app_profile_host_link_stream_tool app_profile_python_protos)
add_test(NAME app_profile_interop.host_link_stream
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/host_link_interop_test.py
          --tool $<TARGET_FILE:app_profile_host_link_stream_tool> --python-dir ${app_py_dir}
          --work-dir ${CMAKE_CURRENT_BINARY_DIR}/interop)
set_tests_properties(app_profile_interop.host_link_stream PROPERTIES LABELS "unit;interop")

# OrientationDeltaBatch from the node's encoder (nanopb) decoded by python
# protobuf and rebuilt from the documented layout.
add_executable(app_profile_delta_interop_tool delta_interop_tool.cpp)
target_link_libraries(app_profile_delta_interop_tool PRIVATE bsn_app_profile bsn_warnings)
add_dependencies(app_profile_delta_interop_tool app_profile_python_protos)
add_test(NAME app_profile_interop.delta_batch
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/delta_interop_test.py
          --tool $<TARGET_FILE:app_profile_delta_interop_tool> --python-dir ${app_py_dir})
set_tests_properties(app_profile_interop.delta_batch PROPERTIES LABELS "unit;interop")
