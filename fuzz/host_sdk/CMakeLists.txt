# fuzz/host_sdk/: the whole host decoding pipeline under libFuzzer. Run e.g.
#   build/fuzz/fuzz/host_sdk/host_decoder_fuzz fuzz/host_sdk/corpus/host_decoder_fuzz -max_total_time=60
# The seed corpus holds synthetic coordinator streams (host-link bytes).
add_executable(host_decoder_fuzz host_decoder_fuzz.cpp)
target_link_libraries(host_decoder_fuzz PRIVATE bsn_host bsn_warnings)
target_link_options(host_decoder_fuzz PRIVATE -fsanitize=fuzzer)

# The .bsnrec reader and the replay over it (arbitrary file contents).
#   build/fuzz/fuzz/host_sdk/recording_reader_fuzz fuzz/host_sdk/corpus/recording_reader_fuzz -max_total_time=60
add_executable(recording_reader_fuzz recording_reader_fuzz.cpp)
target_link_libraries(recording_reader_fuzz PRIVATE bsn_host bsn_warnings)
target_link_options(recording_reader_fuzz PRIVATE -fsanitize=fuzzer)
