# The N-bar closed chain (one DOF): a static library for tests and benchmarks, and the plugin the
# program loads.
add_library(mbobs_model_nbar_chain STATIC nbar_chain.cpp)
target_include_directories(mbobs_model_nbar_chain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_model_nbar_chain PUBLIC mbobs_core PRIVATE mbobs_warnings)
set_target_properties(mbobs_model_nbar_chain PROPERTIES CXX_VISIBILITY_PRESET hidden)
mbobs_add_plugin(mbobs_nbar_chain SOURCES plugin.cpp LIBRARIES mbobs_model_nbar_chain)
