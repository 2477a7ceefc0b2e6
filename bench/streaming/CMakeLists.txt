# bench/streaming: issue 9 benchmarks (tables), standalone and in `bsn bench`.
add_library(bsn_streaming_bench STATIC sync_bench.cpp capacity_bench.cpp)
target_include_directories(bsn_streaming_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_streaming_bench PUBLIC bsn_mac_beacon bsn_stack_sim PRIVATE bsn_app_profile bsn_warnings)

add_executable(bench_streaming_sync sync_bench_main.cpp)
target_link_libraries(bench_streaming_sync PRIVATE bsn_streaming_bench bsn_warnings)

add_executable(bench_streaming_capacity capacity_bench_main.cpp)
target_link_libraries(bench_streaming_capacity PRIVATE bsn_streaming_bench bsn_warnings)
