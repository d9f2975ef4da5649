# bench_scaling: cost against the number of coordinates on the scalable chains, dense against
# sparse linear algebra.
include(${CMAKE_CURRENT_LIST_DIR}/bench_common.cmake)
