# Shared by the bench_filters and bench_scaling fragments: link what exists of the models,
# sensors and filters, and say so to the source with HAVE_<LIBRARY> definitions.
foreach(lib mbobs_model_fourbar mbobs_model_fivebar mbobs_model_nbar_chain mbobs_model_pendulum_chain
            mbobs_model_planar
            mbobs_sensor_gyroscope mbobs_sensor_encoder
            mbobs_filter_errorEKF mbobs_filter_errorEKF_FE mbobs_filter_CEKF mbobs_filter_DEKF
            mbobs_filter_UKF mbobs_filter_SSUKF mbobs_filter_SCKF mbobs_filter_DIEKFpm
            mbobs_filter_errorEKF_EJ mbobs_filter_Direct_eEKF_FJ mbobs_filter_Direct_eEKF_FE
            mbobs_filter_AerrorEKF mbobs_filter_errorEKF_shaping
            mbobs_filter_DEKFprojections mbobs_filter_CEKF_TR mbobs_filter_DIEKFacc)
  if(TARGET ${lib})
    target_link_libraries(${MBOBS_BENCH_TARGET} PRIVATE ${lib})
    string(TOUPPER ${lib} upper)
    target_compile_definitions(${MBOBS_BENCH_TARGET} PRIVATE HAVE_${upper}=1)
  endif()
endforeach()
target_include_directories(${MBOBS_BENCH_TARGET} PRIVATE ${CMAKE_CURRENT_LIST_DIR})
# The vehicle cases read configs/vehicle-parking-lot.json with the runner's experiment reader.
target_link_libraries(${MBOBS_BENCH_TARGET} PRIVATE mbobs_runner)
# The vehicle case loads its model and sensors as plugins and reads its maneuver from the sources.
target_compile_definitions(${MBOBS_BENCH_TARGET} PRIVATE MBOBS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(plugin mbobs_vehicle mbobs_gps mbobs_wheel_encoder mbobs_imu)
  if(TARGET ${plugin})
    add_dependencies(${MBOBS_BENCH_TARGET} ${plugin})
  endif()
endforeach()
