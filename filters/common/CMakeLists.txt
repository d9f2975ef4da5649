# Shared by the filter plugins: noise parameters with the reference defaults, the Kalman
# measurement update, DOF names in parameters. Linked statically into each plugin.
add_library(mbobs_filter_common STATIC noise_parameters.cpp kalman_update.cpp dof_names.cpp)
target_include_directories(mbobs_filter_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_filter_common PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_filter_common PROPERTIES CXX_VISIBILITY_PRESET hidden)
