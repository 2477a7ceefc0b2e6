# bench_security: security overhead per level in a 127-octet frame and the
# CCM* cost per frame (docs/security.md quotes its output).
add_executable(bench_security bench_security.cpp)
target_link_libraries(bench_security PRIVATE bsn_mac_security bsn_crypto_mbedtls bsn_warnings)

# bench_secure_network: a secured network of sim::NodeDevices vs the same in
# clear (frame octets, frames/s, delivery, channel use).
add_executable(bench_secure_network bench_secure_network.cpp)
target_include_directories(bench_secure_network PRIVATE ${PROJECT_SOURCE_DIR}/sim/include)
target_link_libraries(bench_secure_network PRIVATE bsn_coordinator bsn_node_app bsn_host bsn_stack_sim bsn_warnings)
