# A variant of errorEKF (filters/errorEKF) with its transition fixed: no code of its own.
add_library(mbobs_filter_errorEKF_EJ INTERFACE)
target_include_directories(mbobs_filter_errorEKF_EJ INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_filter_errorEKF_EJ INTERFACE mbobs_filter_errorEKF)
mbobs_add_plugin(mbobs_errorEKF_EJ SOURCES plugin.cpp LIBRARIES mbobs_filter_errorEKF_EJ)
