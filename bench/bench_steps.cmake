# bench_steps: a fixed number of steps of one bench_filters case, for callgrind instruction counts.
include(${CMAKE_CURRENT_LIST_DIR}/bench_common.cmake)
