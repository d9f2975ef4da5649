# The four-bar model: a static library for tests and benchmarks, and the plugin the program loads.
add_library(mbobs_model_fourbar STATIC fourbar.cpp)
target_include_directories(mbobs_model_fourbar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_model_fourbar PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_model_fourbar PROPERTIES CXX_VISIBILITY_PRESET hidden)
mbobs_add_plugin(mbobs_fourbar SOURCES plugin.cpp LIBRARIES mbobs_model_fourbar)
