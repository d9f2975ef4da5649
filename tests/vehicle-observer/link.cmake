# errorEKF on the vehicle through the runner's factory (the experiment file's model, sensors and
# filter, created by name from the build tree's plugins, which are built first).
# The acceleration sensitivity is tested through errorEKF's static library.
target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_runner mbobs_filter_errorEKF)
foreach(plugin mbobs_vehicle mbobs_errorEKF mbobs_errorEKF_FE mbobs_gps mbobs_imu mbobs_wheel_encoder)
  add_dependencies(${MBOBS_TEST_TARGET} ${plugin})
endforeach()
target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE MBOBS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The filters with their own constraint problems on the steered car (driving_filters_test.cpp).
foreach(plugin mbobs_CEKF mbobs_SCKF mbobs_DIEKFpm mbobs_DEKFprojections)
  add_dependencies(${MBOBS_TEST_TARGET} ${plugin})
endforeach()
# errorEKF_EJ and its direct twin on the car (exact_transition_test.cpp).
foreach(plugin mbobs_errorEKF_EJ mbobs_Direct_eEKF_FJ)
  add_dependencies(${MBOBS_TEST_TARGET} ${plugin})
endforeach()
