# Three-point accelerometer sensor: a static library for tests and benchmarks, and the plugin the
# program loads.
add_library(mbobs_sensor_accelerometer_3pt STATIC accelerometer_3pt.cpp)
target_include_directories(mbobs_sensor_accelerometer_3pt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_sensor_accelerometer_3pt PUBLIC mbobs_core mbobs_sensor_planar
                      PRIVATE mbobs_warnings)
set_target_properties(mbobs_sensor_accelerometer_3pt PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mbobs_add_plugin(mbobs_accelerometer_3pt SOURCES plugin.cpp LIBRARIES mbobs_sensor_accelerometer_3pt)
