# tests/streaming: the BSN streaming schedule (issue 9 item 2): beacon
# payload layout, admission, slots on air, group ACK and retransmission,
# resynchronisation, frame error injection, tshark, capacity smoke.
bsn_add_test(streaming_test
  SOURCES bsn_schedule_test.cpp bsn_stream_air_test.cpp bsn_secured_air_test.cpp frame_error_test.cpp tshark_stream_test.cpp
  LIBS bsn_mac_beacon bsn_stack_sim)

# Slot-frame batches rebuilt into the app profile's OrientationDeltaBatch.
bsn_add_test(streaming_slot_batch_test
  SOURCES bsn_slot_batch_test.cpp
  LIBS bsn_mac_beacon bsn_app_profile)

# One point of `bsn bench capacity` (the bench itself is bench/streaming/).
bsn_add_test(streaming_capacity_smoke_test
  SOURCES capacity_smoke_test.cpp batch_size_trace_test.cpp
  LIBS bsn_streaming_bench)
