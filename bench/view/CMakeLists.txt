# bench/view: issue 11 benchmarks (tables), standalone and in `bsn bench`
# (view-server, view-page).
add_library(bsn_view_bench STATIC view_bench.cpp)
target_include_directories(bsn_view_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsn_view_bench PUBLIC bsn_view PRIVATE bsn_warnings Boost::boost)
target_compile_definitions(bsn_view_bench PRIVATE
  BSN_VIEW_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}" BSN_VIEW_WEB_DIR="${PROJECT_SOURCE_DIR}/web")

add_executable(bench_view_server view_bench_main.cpp)
target_link_libraries(bench_view_server PRIVATE bsn_view_bench bsn_warnings)
