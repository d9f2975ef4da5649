# The runner tests: the library (grid, seeds, experiment parsing) linked directly, and the
# mbobs program run in temporary folders (run, validate, merge) with the build tree's plugins.
# A fixture filter that diverges or throws on request is built into lib/mbobs/runner-fixtures,
# a folder the registry never searches by itself; the tests pass it with --plugins.
target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_runner)
set(MBOBS_RUNNER_FIXTURE_DIR ${PROJECT_BINARY_DIR}/lib/mbobs/runner-fixtures)
add_library(mbobs_runner_fixture_scripted_filter MODULE ${CMAKE_CURRENT_LIST_DIR}/fixtures/scripted_filter.cpp)
target_link_libraries(mbobs_runner_fixture_scripted_filter PRIVATE mbobs_core mbobs_warnings Boost::headers)
target_include_directories(mbobs_runner_fixture_scripted_filter PRIVATE ${PROJECT_SOURCE_DIR}/plugins/include)
set_target_properties(mbobs_runner_fixture_scripted_filter PROPERTIES
  PREFIX "lib"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH "$ORIGIN/../.."
  LIBRARY_OUTPUT_DIRECTORY ${MBOBS_RUNNER_FIXTURE_DIR})
# A fixture model with outputs (the four-bar plus Model::outputs), in the same folder.
add_library(mbobs_runner_fixture_outputs_model MODULE ${CMAKE_CURRENT_LIST_DIR}/fixtures/outputs_model.cpp)
target_link_libraries(mbobs_runner_fixture_outputs_model PRIVATE mbobs_model_fourbar mbobs_core mbobs_warnings Boost::headers)
target_include_directories(mbobs_runner_fixture_outputs_model PRIVATE ${PROJECT_SOURCE_DIR}/plugins/include)
set_target_properties(mbobs_runner_fixture_outputs_model PROPERTIES
  PREFIX "lib"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH "$ORIGIN/../.."
  LIBRARY_OUTPUT_DIRECTORY ${MBOBS_RUNNER_FIXTURE_DIR})
add_dependencies(${MBOBS_TEST_TARGET} mbobs mbobs_runner_fixture_scripted_filter mbobs_runner_fixture_outputs_model)
foreach(plugin mbobs_fourbar mbobs_fivebar mbobs_pendulum_chain mbobs_planar mbobs_velocity mbobs_angle mbobs_gyroscope mbobs_encoder mbobs_accelerometer mbobs_errorEKF mbobs_CEKF
               mbobs_DEKF mbobs_UKF mbobs_SCKF mbobs_DIEKFpm mbobs_vehicle mbobs_gps mbobs_imu mbobs_wheel_encoder
               mbobs_nbar_chain mbobs_single_track mbobs_body_velocity mbobs_errorEKF_FE)
  if(TARGET ${plugin})
    add_dependencies(${MBOBS_TEST_TARGET} ${plugin})
  endif()
endforeach()
target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE
  MBOBS_TEST_PROGRAM="$<TARGET_FILE:mbobs>"
  MBOBS_RUNNER_FIXTURE_DIR="${MBOBS_RUNNER_FIXTURE_DIR}"
  MBOBS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
