# tests/coordinator/: the coordinator application in virtual time over the
# simulated medium (CoordinatorDevice + TestNodes on SimRadios).
bsn_add_test(coordinator_test
  SOURCES coordinator_test.cpp
  LIBS bsn_coordinator bsn_stack_sim)

# Install code CRC and link key (published example), APS Transport-Key layout.
bsn_add_test(key_transport_test
  SOURCES key_transport_test.cpp
  LIBS bsn_coordinator)

# Key rotation frames: key-transport key, APS-secured Transport-Key (values
# from python3-cryptography), Switch-Key.
bsn_add_test(key_rotation_frames_test
  SOURCES key_rotation_frames_test.cpp
  LIBS bsn_coordinator)

# Admission through a router: Update-Device, Remove-Device, Tunnel layouts.
bsn_add_test(trust_centre_frames_test
  SOURCES trust_centre_frames_test.cpp
  LIBS bsn_coordinator)

# Key rotation: a Transport-Key refused for a full queue waits for room (bounded).
bsn_add_test(key_rotation_room_test
  SOURCES key_rotation_room_test.cpp
  LIBS bsn_coordinator)
