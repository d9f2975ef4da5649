# A variant of errorEKF_FE (filters/errorEKF_FE) that keeps the absolute state: no code of its own.
add_library(mbobs_filter_Direct_eEKF_FE INTERFACE)
target_include_directories(mbobs_filter_Direct_eEKF_FE INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mbobs_filter_Direct_eEKF_FE INTERFACE mbobs_filter_errorEKF_FE)
mbobs_add_plugin(mbobs_Direct_eEKF_FE SOURCES plugin.cpp LIBRARIES mbobs_filter_Direct_eEKF_FE)
