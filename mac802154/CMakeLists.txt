# mac802154/: the IEEE 802.15.4-2006 MAC (portable core).
#   bsn_mac  frame codec and the MAC (nonbeacon and beacon-enabled PANs)
bsn_core_library(bsn_mac
  src/frame_fault.cpp
  src/pan_id_compression.cpp
  src/security_header.cpp
  src/beacon.cpp
  src/mac_command.cpp
  src/frame_parser.cpp
  src/frame_writer.cpp
  src/mac_status.cpp
  src/mac_pib.cpp
  src/csma_ca.cpp
  src/indirect_queue.cpp
  src/duplicate_filter.cpp
  src/mac.cpp
  src/mac_tx.cpp
  src/mac_rx.cpp
  src/mac_data.cpp
  src/mac_scan.cpp
  src/mac_association.cpp
  src/mac_indirect.cpp
  src/mac_security_step.cpp
  src/mac_beacon_mode.cpp
  # The beacon-enabled pieces the Mac itself drives (the rest of the
  # superframe work is bsn_mac_beacon below).
  src/beacon/superframe_timing.cpp
  src/beacon/slotted_csma_ca.cpp
  src/beacon/beacon_transmitter.cpp
  src/beacon/beacon_tracker.cpp
  src/beacon/gts_manager.cpp
  src/beacon/gts_device.cpp
  src/mac_gts.cpp
)
target_link_libraries(bsn_mac PUBLIC bsn_stack)

# --- MAC frame security (7.5.8, 7.6): bsn_mac_security, owned by the security work.
add_subdirectory(src/security)

# --- Beacon-enabled superframe (7.5.1): bsn_mac_beacon, owned by the streaming work.
add_subdirectory(src/beacon)
