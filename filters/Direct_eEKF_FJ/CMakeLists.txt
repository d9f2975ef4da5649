# A variant of errorEKF (filters/errorEKF): its transition fixed and the absolute state kept.
add_library(mbobs_filter_Direct_eEKF_FJ INTERFACE)
target_include_directories(mbobs_filter_Direct_eEKF_FJ INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_filter_Direct_eEKF_FJ INTERFACE mbobs_filter_errorEKF mbobs_filter_errorEKF_EJ)
mbobs_add_plugin(mbobs_Direct_eEKF_FJ SOURCES plugin.cpp LIBRARIES mbobs_filter_Direct_eEKF_FJ)
