# The five-bar model: a static library for tests and benchmarks, and the plugin the program loads.
add_library(mbobs_model_fivebar STATIC fivebar.cpp)
target_include_directories(mbobs_model_fivebar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_model_fivebar PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_model_fivebar PROPERTIES CXX_VISIBILITY_PRESET hidden)
mbobs_add_plugin(mbobs_fivebar SOURCES plugin.cpp LIBRARIES mbobs_model_fivebar)
