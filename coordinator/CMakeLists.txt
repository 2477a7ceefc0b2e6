# coordinator/: the FFD PAN coordinator application (portable core).
#   bsn_coordinator  MAC/NWK adapter, node table, host-link output queue,
#                    the Coordinator application and CoordinatorDevice;
#                    MAC security and admission of both ends (install-code
#                    link keys, network key transport); the BSN streaming
#                    schedule of a beacon-enabled network
bsn_core_library(bsn_coordinator
  src/mac_nwk_adapter.cpp
  src/key_transport.cpp
  src/key_rotation_frames.cpp
  src/coordinator_security.cpp
  src/joiner_security.cpp
  src/router_security.cpp
  src/trust_centre_frames.cpp
  src/node_table.cpp
  src/host_link_output.cpp
  src/coordinator.cpp
  src/coordinator_bsn_streams.cpp
)
target_link_libraries(bsn_coordinator PUBLIC bsn_nwk bsn_mac bsn_mac_beacon bsn_mac_security bsn_crypto bsn_app_profile bsn_stack)
