# Filters are tested through their static libraries (the plugin path has its own tests).
foreach(lib mbobs_model_fourbar mbobs_model_fivebar mbobs_model_planar
            mbobs_sensor_gyroscope mbobs_sensor_encoder mbobs_sensor_accelerometer
            mbobs_sensor_velocity mbobs_sensor_angle
            mbobs_filter_errorEKF mbobs_filter_errorEKF_FE mbobs_filter_DEKF mbobs_filter_UKF mbobs_filter_SSUKF
            mbobs_filter_CEKF mbobs_filter_SCKF mbobs_filter_DIEKFpm
            mbobs_filter_errorEKF_EJ mbobs_filter_Direct_eEKF_FJ mbobs_filter_Direct_eEKF_FE
            mbobs_filter_AerrorEKF mbobs_filter_errorEKF_shaping
            mbobs_filter_DEKFprojections mbobs_filter_DIEKFacc mbobs_filter_CEKF_TR
            mbobs_filter_BatchMRF)
  if(TARGET ${lib})
    target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE ${lib})
    string(TOUPPER ${lib} upper)
    target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE HAVE_${upper})
  endif()
endforeach()
