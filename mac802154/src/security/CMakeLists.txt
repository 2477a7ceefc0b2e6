# mac802154/src/security/: MAC frame security of 802.15.4-2006 7.5.8 / 7.6
# (security tables, outgoing and incoming frame security procedures,
# persisted outgoing frame counter). Portable core.
bsn_core_library(bsn_mac_security
  security_status.cpp
  security_tables.cpp
  security_nonce.cpp
  frame_counter.cpp
  device_counter_persistence.cpp
  mac_security.cpp
  frame_ccm.cpp
  outgoing_frame_security.cpp
  incoming_frame_security.cpp
  mac_security_hook.cpp
  network_security.cpp
  network_security_hook.cpp
)
# bsn_core_library publishes ${CMAKE_CURRENT_SOURCE_DIR}/include, which does
# not exist here; the headers live with the rest of the MAC's.
target_include_directories(bsn_mac_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../../include)
target_link_libraries(bsn_mac_security PUBLIC bsn_mac bsn_crypto bsn_stack)
