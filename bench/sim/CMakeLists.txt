# bench/sim: simulation speed of whole networks (prints a table; not a test),
# standalone and in `bsn bench sim`.
add_library(bsn_sim_bench STATIC sim_speed_bench.cpp)
target_include_directories(bsn_sim_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_sim_bench PUBLIC bsn_sim_body PRIVATE bsn_warnings)

add_executable(bench_sim_speed sim_speed_main.cpp)
target_link_libraries(bench_sim_speed PRIVATE bsn_sim_bench bsn_warnings)
