# bench/host_sdk/: decode throughput, memory per node stream, tshark ratio.
add_executable(bsn_host_decode_bench host_decode_bench.cpp)
target_link_libraries(bsn_host_decode_bench PRIVATE bsn_host bsn_warnings)

# bsn bench multichannel (issue 9): coordinators merged into one host time base.
add_library(bsn_multichannel_bench STATIC multichannel_bench.cpp)
target_include_directories(bsn_multichannel_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_multichannel_bench PUBLIC bsn_host PRIVATE bsn_warnings)
set_target_properties(bsn_multichannel_bench PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_executable(bsn_multichannel_bench_main multichannel_bench_main.cpp)
set_target_properties(bsn_multichannel_bench_main PROPERTIES OUTPUT_NAME bsn_multichannel_bench)
target_link_libraries(bsn_multichannel_bench_main PRIVATE bsn_multichannel_bench bsn_warnings)
