# Shared by the filter plugins: noise parameters with their defaults per mechanism (the shipped
# tuning table, configs/tuning/reference-demo.json, built in as data), the Kalman measurement
# update, DOF names in parameters. Linked statically into each plugin.
set(MBOBS_TUNING_FILE configs/tuning/reference-demo.json)
file(READ ${PROJECT_SOURCE_DIR}/${MBOBS_TUNING_FILE} MBOBS_TUNING_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${MBOBS_TUNING_FILE})
configure_file(shipped_tuning.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_tuning.cpp @ONLY)
add_library(mbobs_filter_common STATIC noise_parameters.cpp demo_tuning.cpp kalman_update.cpp dof_names.cpp
            full_state_noise.cpp full_state_options.cpp full_jacobian_transition.cpp fixed_options.cpp
            noise_declarations.cpp small_cholesky.cpp constraint_residuals.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/shipped_tuning.cpp)
target_include_directories(mbobs_filter_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_filter_common PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_filter_common PROPERTIES CXX_VISIBILITY_PRESET hidden)
