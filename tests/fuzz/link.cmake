# The fuzz targets (targets/*.cpp, declared in fuzz_targets.hpp) are built three ways:
#  - into this area's Catch2 binary test_fuzz, which replays every input of corpus/ and
#    regressions/ with its expected outcome: the normal suite, any compiler;
#  - as plain programs fuzz_<target> (driver/entry.cpp + driver/replay_main.cpp) that replay the
#    files or folders named on their command line, registered as tests on corpus and regressions;
#  - with -DMBOBS_FUZZ=ON (clang only) as libFuzzer programs fuzz_<target> instead
#    (scripts/test --fuzz builds them into build-fuzz/ and runs each for a bounded time).
# The targets read from memory: they write no file and load no plugin.
file(GLOB mbobs_fuzz_target_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/targets/*.cpp)
add_library(mbobs_fuzz_targets STATIC ${mbobs_fuzz_target_sources})
target_include_directories(mbobs_fuzz_targets PUBLIC ${CMAKE_CURRENT_LIST_DIR})
if(MBOBS_FUZZ)
  # The libFuzzer programs link only the readers they fuzz, compiled here with the fuzzing
  # instrumentation, instead of the whole of mbobs_core and mbobs_runner: the engine, the
  # solvers and the study runner are never reached from a target, and compiling them cost most
  # of the fuzz build (scripts/test --fuzz).
  add_library(mbobs_fuzz_readers STATIC
    ${PROJECT_SOURCE_DIR}/core/src/csv_table.cpp ${PROJECT_SOURCE_DIR}/core/src/error.cpp
    ${PROJECT_SOURCE_DIR}/core/src/json_reader.cpp ${PROJECT_SOURCE_DIR}/core/src/json_text.cpp
    ${PROJECT_SOURCE_DIR}/core/src/model_errors.cpp ${PROJECT_SOURCE_DIR}/core/src/sensor_spec.cpp
    ${PROJECT_SOURCE_DIR}/core/src/text.cpp ${PROJECT_SOURCE_DIR}/core/src/time_series.cpp
    ${PROJECT_SOURCE_DIR}/core/src/parameters.cpp ${PROJECT_SOURCE_DIR}/core/src/regular_file.cpp
    ${PROJECT_SOURCE_DIR}/runner/src/experiment.cpp ${PROJECT_SOURCE_DIR}/runner/src/json_path.cpp
    ${PROJECT_SOURCE_DIR}/runner/src/json_values.cpp ${PROJECT_SOURCE_DIR}/runner/src/grid.cpp
    ${PROJECT_SOURCE_DIR}/runner/src/results.cpp ${PROJECT_SOURCE_DIR}/runner/src/shard_merge.cpp
    ${PROJECT_SOURCE_DIR}/models/planar/mechanism.cpp ${PROJECT_SOURCE_DIR}/models/planar/mechanism_reader.cpp
    ${PROJECT_SOURCE_DIR}/models/planar/mechanism_writer.cpp)
  target_include_directories(mbobs_fuzz_readers
    PUBLIC ${PROJECT_SOURCE_DIR}/core/include ${PROJECT_SOURCE_DIR}/runner/include ${PROJECT_SOURCE_DIR}/models/planar
    PRIVATE ${PROJECT_SOURCE_DIR}/runner/src)
  target_link_libraries(mbobs_fuzz_readers PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE mbobs_warnings)
  target_link_libraries(mbobs_fuzz_targets PUBLIC mbobs_fuzz_readers PRIVATE mbobs_warnings)
else()
  target_link_libraries(mbobs_fuzz_targets PUBLIC mbobs_core mbobs_runner mbobs_model_planar PRIVATE mbobs_warnings)
endif()
target_link_libraries(${MBOBS_TEST_TARGET} PRIVATE mbobs_fuzz_targets)
target_compile_definitions(${MBOBS_TEST_TARGET} PRIVATE MBOBS_FUZZ_DIR="${CMAKE_CURRENT_LIST_DIR}")

foreach(mbobs_fuzz_target experiment_reader csv_table sensor_spec mechanism_reader time_series results_folder)
  set(program fuzz_${mbobs_fuzz_target})
  add_executable(${program} ${CMAKE_CURRENT_LIST_DIR}/driver/entry.cpp)
  target_link_libraries(${program} PRIVATE mbobs_fuzz_targets mbobs_warnings)
  target_compile_definitions(${program} PRIVATE MBOBS_FUZZ_TARGET_NAME="${mbobs_fuzz_target}")
  if(MBOBS_FUZZ)
    target_link_options(${program} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${program} PRIVATE ${CMAKE_CURRENT_LIST_DIR}/driver/replay_main.cpp)
    add_test(NAME "fuzz: ${program} replays its corpus and regressions"
      COMMAND ${program} ${CMAKE_CURRENT_LIST_DIR}/corpus/${mbobs_fuzz_target}
              ${CMAKE_CURRENT_LIST_DIR}/regressions/${mbobs_fuzz_target})
  endif()
endforeach()
