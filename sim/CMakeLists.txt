# sim/: see DESIGN.md. Targets are added as the layer is built.

# bsn_sim_realtime: the Scheduler on the wall clock (Boost.Asio), host only.
add_library(bsn_sim_realtime STATIC realtime/src/realtime_scheduler.cpp)
target_include_directories(bsn_sim_realtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/realtime/include)
target_link_libraries(bsn_sim_realtime PUBLIC bsn_stack PRIVATE Boost::boost bsn_warnings)

# bsn_sim: scenarios (TOML, presets), the star network run, rangetest; host only.
find_package(tomlplusplus REQUIRED)
add_library(bsn_sim STATIC
  src/scenario.cpp
  src/presets.cpp
  src/channel_setup.cpp
  src/run_summary.cpp
  src/star_network.cpp
  src/range_test.cpp
  src/plain_mac_security.cpp
  src/body/gait_profile.cpp
  src/body/body_model.cpp
  src/body/motion_script.cpp
  src/body/motion_plan.cpp
  src/body/body_scenario.cpp
)
target_include_directories(bsn_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bsn_sim PUBLIC bsn_mac bsn_mac_security bsn_stack_sim bsn_node PRIVATE tomlplusplus::tomlplusplus bsn_warnings)

# bsn_sim_body: the whole body network (coordinator + MARG nodes on the
# walking body model, decoded by host_sdk); host only.
add_library(bsn_sim_body STATIC src/body_network.cpp src/body_network_format.cpp)
target_include_directories(bsn_sim_body PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(bsn_sim_body PUBLIC bsn_sim bsn_coordinator bsn_node_app bsn_host PRIVATE bsn_warnings)

# bsn_sim_serve: a body network paced to the wall clock, its host link served
# on TCP or a pseudo-terminal, and the sim: stream scheme; host only.
add_library(bsn_sim_serve STATIC
  src/serve/paced_run.cpp
  src/serve/tcp_host_link_server.cpp
  src/serve/pty_host_link.cpp
  src/serve/sim_transport.cpp
)
target_include_directories(bsn_sim_serve PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
find_package(Threads REQUIRED)
target_link_libraries(bsn_sim_serve PUBLIC bsn_sim_body bsn_host Threads::Threads PRIVATE Boost::boost util bsn_warnings)
