# host_sdk/: the library third-party applications link (bsn_host, ordinary
# host C++17) and its Python module (python/). See docs/host-sdk.md.
find_package(Threads REQUIRED)

add_library(bsn_host STATIC
  src/loss_tracker.cpp
  src/node_stats.cpp
  src/clock_mapper.cpp
  src/orientation.cpp
  src/reference_frame.cpp
  src/uri.cpp
  src/recording.cpp
  src/transport_registry.cpp
  src/serial_transport.cpp
  src/tcp_transport.cpp
  src/file_transport.cpp
  src/node_stream.cpp
  src/fast_parse.cpp
  src/decoder.cpp
  src/link_encoder.cpp
  src/node_command.cpp
  src/synthetic_stream.cpp
  src/stream.cpp
  src/stream_merger.cpp
  src/merged_stream.cpp
  src/replay.cpp
  src/export.cpp
  src/stats_json.cpp
)
target_include_directories(bsn_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bsn_host
  PUBLIC bsn_stack bsn_app_profile
  PRIVATE bsn_warnings Eigen3::Eigen Boost::boost Threads::Threads)
# bsn_host is linked into a Python extension module.
set_target_properties(bsn_host PROPERTIES POSITION_INDEPENDENT_CODE ON)

add_subdirectory(python)

# The example of docs/host-sdk.md.
add_executable(bsn_host_example_print_stream examples/print_stream.cpp)
target_link_libraries(bsn_host_example_print_stream PRIVATE bsn_host bsn_warnings)

# The live view server (issue 11, host_sdk/view/; owned by view).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/view/CMakeLists.txt)  # until view's folder is committed
  add_subdirectory(view)
endif()
