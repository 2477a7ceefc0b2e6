# fuzz/sim/: the scenario reader (TOML text and --set overrides). Run e.g.
#   build/fuzz/fuzz/sim/scenario_fuzz fuzz/sim/corpus/scenario_fuzz -max_total_time=60
# Seeds: the embedded presets, a file with every table kind, a file of type errors.
add_executable(scenario_fuzz scenario_fuzz.cpp)
target_link_libraries(scenario_fuzz PRIVATE bsn_sim bsn_warnings)
target_link_options(scenario_fuzz PRIVATE -fsanitize=fuzzer)
