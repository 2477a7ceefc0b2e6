# node/: the MARG end device (portable core).
#   bsn_node  sensor models (ADXL345, ITG-3200, HMC5883L), truth to sensors,
#             fusion filters (seed DCM, Madgwick, robust), eCompass calibration
bsn_core_library(bsn_node
  src/sensors/sensor_types.cpp
  src/sensors/adxl345.cpp
  src/sensors/itg3200.cpp
  src/sensors/hmc5883l.cpp
  src/truth/truth_to_sensors.cpp
  src/truth/simulated_marg.cpp
  src/fusion/fusion_types.cpp
  src/fusion/euler.cpp
  src/fusion/tilt_compass.cpp
  src/fusion/dcm_filter.cpp
  src/fusion/madgwick_filter.cpp
  src/fusion/robust_filter.cpp
  src/fusion/filter_factory.cpp
  src/calib/mag_buffer.cpp
  src/calib/mag_solvers.cpp
  src/calib/mag_calibrator.cpp
)
# Fixed-size Eigen only: any dynamic allocation is a bug (EIGEN_NO_MALLOC
# asserts on it in debug builds); no SIMD alignment games on the ARM7.
target_compile_definitions(bsn_node PRIVATE EIGEN_NO_MALLOC)
target_compile_definitions(bsn_node PUBLIC EIGEN_DONT_VECTORIZE EIGEN_DISABLE_UNALIGNED_ARRAY_ASSERT EIGEN_MAX_STATIC_ALIGN_BYTES=0)
target_link_libraries(bsn_node PUBLIC bsn_stack Eigen3::Eigen)

# ---------------------------------------------------------------------------
# bsn_node_app (engineer nodeapp): the MARG node application - sampling,
# batching into the app profile's messages, reports, commands, polling -
# over the SensorSource / Uplink / NetworkClock / NodeBoard interfaces, the
# simulated sensor source, the APS uplink and the battery model.
bsn_core_library(bsn_node_app
  src/app/simulated_sensor_source.cpp
  src/app/node_app.cpp
  src/app/node_app_reports.cpp
  src/app/node_app_commands.cpp
  src/app/aps_uplink.cpp
  src/app/mac_link_status.cpp
  src/app/mac_poll_hook.cpp
  src/app/battery_model.cpp
  src/app/slot_batch_source.cpp
  src/app/slot_stream_link.cpp
  src/app/slot_stream_client.cpp
)
target_compile_definitions(bsn_node_app PRIVATE EIGEN_NO_MALLOC)
target_link_libraries(bsn_node_app PUBLIC bsn_node bsn_app_profile bsn_nwk bsn_mac bsn_mac_beacon)
