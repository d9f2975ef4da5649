# Encoder sensor: a static library for tests and benchmarks, and the plugin the program loads.
add_library(mbobs_sensor_encoder STATIC encoder.cpp)
target_include_directories(mbobs_sensor_encoder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_sensor_encoder PUBLIC mbobs_core PRIVATE mbobs_sensor_planar
                      mbobs_warnings)
set_target_properties(mbobs_sensor_encoder PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
mbobs_add_plugin(mbobs_encoder SOURCES plugin.cpp LIBRARIES mbobs_sensor_encoder)
