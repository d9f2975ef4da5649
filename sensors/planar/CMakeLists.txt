# Code shared by the sensor plugins: planar points and segments, the rotation-rate formula,
# and the common parameter handling. Static, hidden visibility: linked into each plugin.
add_library(mbobs_sensor_planar STATIC sensor_support.cpp)
target_include_directories(mbobs_sensor_planar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_sensor_planar PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_sensor_planar PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
