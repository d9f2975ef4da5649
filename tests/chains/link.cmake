# The chain tests run every filter on the scalable chains (models, sensors and filters from their
# static libraries, each only if it exists). allocation_test.cpp interposes malloc in this
# executable to count heap allocations inside filter steps.
foreach(lib mbobs_model_nbar_chain mbobs_model_pendulum_chain mbobs_sensor_gyroscope mbobs_sensor_encoder
            mbobs_filter_errorEKF mbobs_filter_errorEKF_FE mbobs_filter_DEKF mbobs_filter_UKF
            mbobs_filter_CEKF mbobs_filter_SCKF mbobs_filter_DIEKFpm)
  if(TARGET ${lib})
    target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE ${lib})
    string(TOUPPER ${lib} upper)
    target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE HAVE_${upper})
  endif()
endforeach()
