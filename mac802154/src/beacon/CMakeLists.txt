# Beacon-enabled MAC pieces (802.15.4-2006 7.5.1): superframe timing,
# beacons on schedule, beacon tracking, slotted CSMA-CA; network time.
# Superframe timing, slotted CSMA-CA, beacon transmitter and tracker, and
# the GTS manager and device are compiled into bsn_mac (the Mac drives them).
bsn_core_library(bsn_mac_beacon
  network_clock.cpp
  bsn_schedule_payload.cpp
  bsn_admission.cpp
  bsn_stream_coordinator.cpp
  bsn_stream_device.cpp
  bsn_slot_batch.cpp
)
target_link_libraries(bsn_mac_beacon PUBLIC bsn_mac bsn_mac_security bsn_crypto)
