# Accelerometer sensor: a static library for tests and benchmarks, and the plugin the program
# loads.
add_library(mbobs_sensor_accelerometer STATIC accelerometer.cpp)
target_include_directories(mbobs_sensor_accelerometer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_sensor_accelerometer PUBLIC mbobs_core mbobs_sensor_planar
                      PRIVATE mbobs_warnings)
set_target_properties(mbobs_sensor_accelerometer PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mbobs_add_plugin(mbobs_accelerometer SOURCES plugin.cpp LIBRARIES mbobs_sensor_accelerometer)
