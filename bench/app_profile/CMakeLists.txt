# bench/app_profile: the frame budget table, the orientation encodings
# compared, and the host-link throughput table (docs/app-profile.md,
# docs/host-link.md quote its output).
add_executable(app_profile_budget_bench budget_bench.cpp)
target_link_libraries(app_profile_budget_bench PRIVATE bsn_app_profile bsn_stack bsn_warnings)

# Octets per sample: raw, quaternion and delta-coded quaternion streams of the
# node application on a walking body, 25-200 Hz (docs/app-profile.md).
add_executable(app_profile_delta_size_bench delta_size_bench.cpp)
target_link_libraries(app_profile_delta_size_bench PRIVATE bsn_node_app bsn_sim bsn_stack_sim bsn_warnings)
