# bench/soak (issue 10 item 6): 24 nodes for 1 simulated hour into the host
# SDK, memory at start and end. `bsn bench soak` runs the hour; bench_soak
# takes --seconds for shorter runs (tests/faults has the smoke test).
#
# The network is the fault-suite harness (tests/faults/fault_network.*),
# built as a library here because bench/ is configured before tests/ and
# also when tests are off.
add_library(bsn_fault_network STATIC ${PROJECT_SOURCE_DIR}/tests/faults/fault_network.cpp)
target_include_directories(bsn_fault_network PUBLIC ${PROJECT_SOURCE_DIR}/tests/faults)
target_link_libraries(bsn_fault_network PUBLIC bsn_sim_body PRIVATE bsn_warnings)

add_library(bsn_soak_bench STATIC soak_bench.cpp)
target_include_directories(bsn_soak_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_soak_bench PUBLIC bsn_fault_network PRIVATE bsn_warnings)

add_executable(bench_soak soak_main.cpp)
target_link_libraries(bench_soak PRIVATE bsn_soak_bench bsn_warnings)
