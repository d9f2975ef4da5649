# bench_filters: one step of every filter on every model, the models, sensors and filters linked
# in directly from their static libraries (no plugin loading). Filters still being written by
# others join when their library exists (HAVE_<LIBRARY> guards in the source).
include(${CMAKE_CURRENT_LIST_DIR}/bench_common.cmake)
