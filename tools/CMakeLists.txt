# tools/: the bsn command line. Each subcommand lives in its own file under
# bsn/ and registers itself in commands.cpp; add its source here.
find_package(CLI11 REQUIRED CONFIG)

# Frame JSON and pcap helpers of `bsn frame`, also linked by the MAC interop
# tests and extendable by the NWK/APS decoders.
add_library(bsn_frame_tools STATIC
  bsn/frame_json_value.cpp
  bsn/frame_json.cpp
  bsn/frame_pcap.cpp
  bsn/frame_security_json.cpp
)
target_include_directories(bsn_frame_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_frame_tools PUBLIC bsn_mac PRIVATE bsn_warnings)
target_link_libraries(bsn_frame_tools PUBLIC bsn_nwk_json)  # NWK/APS layers of data frames
target_link_libraries(bsn_frame_tools PUBLIC bsn_mac_security bsn_crypto_mbedtls)  # decode/encode --key

add_executable(bsn
  bsn/main.cpp
  bsn/commands.cpp
  bsn/frame_command.cpp
  bsn/phy_demo_command.cpp
  bsn/monitor_command.cpp
  bsn/record_command.cpp
  bsn/replay_command.cpp
  bsn/export_command.cpp
  bsn/node_command.cpp
  bsn/fusion_command.cpp
  bsn/calib_command.cpp
  bsn/bench_command.cpp
  bsn/sim_command.cpp
  bsn/sim_serve.cpp
  bsn/rangetest_command.cpp
  bsn/view_command.cpp
)
target_include_directories(bsn PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn PRIVATE CLI11::CLI11 bsn_warnings)
target_link_libraries(bsn PRIVATE bsn_frame_tools)
target_link_libraries(bsn PRIVATE bsn_stack_sim)  # phy-demo
target_link_libraries(bsn PRIVATE bsn_host)  # monitor, record, replay, export, node
target_link_libraries(bsn PRIVATE bsn_node_bench)  # fusion, calib, bench (bench/node/)
target_link_libraries(bsn PRIVATE bsn_streaming_bench)  # bench sync (bench/streaming/)
target_link_libraries(bsn PRIVATE bsn_soak_bench)  # bench soak (bench/soak/)
target_link_libraries(bsn PRIVATE bsn_sim_bench)  # bench sim (bench/sim/)
target_link_libraries(bsn PRIVATE bsn_multichannel_bench)  # bench multichannel (bench/host_sdk/)
target_link_libraries(bsn PRIVATE bsn_sim)  # sim, rangetest
target_link_libraries(bsn PRIVATE bsn_sim_body)  # sim lower-body-7
target_link_libraries(bsn PRIVATE bsn_sim_serve)  # sim --realtime --serve/--pty, sim: URIs
target_link_libraries(bsn PRIVATE bsn_view)  # view (host_sdk/view/)
target_link_libraries(bsn PRIVATE bsn_view_bench)  # bench view-server, view-page (bench/view/)

# Every subcommand includes CLI11, a header-only library whose inline code
# is compiled again in each file (about 10 s a file): building the files in
# batches of 8 (a unity build) compiles it a few times instead of once per
# file. A name at file scope must therefore be unique across tools/bsn/.
set_target_properties(bsn PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
