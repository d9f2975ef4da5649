# The sensor tests link the sensors' static libraries and the linkage models they run on.
target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE
  mbobs_sensor_gyroscope mbobs_sensor_accelerometer mbobs_sensor_accelerometer_3pt mbobs_sensor_encoder
  mbobs_sensor_velocity mbobs_sensor_angle mbobs_sensor_planar mbobs_model_fourbar)
if(TARGET mbobs_model_fivebar)
  target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_model_fivebar)
  target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE MBOBS_TEST_HAVE_FIVEBAR=1)
endif()
# allocation_test.cpp counts heap allocations: route malloc calls from the objects linked into
# the test binary (the sensors' code and its inlined Eigen code) through a counter.
target_link_options(${MBOBS_TEST_TARGET} PRIVATE -Wl,--wrap=malloc)
