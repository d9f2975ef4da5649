find_package(Catch2 2 REQUIRED)
include(Catch)

# One Catch2 main compiled once and shared by every test binary.
add_library(mbobs_test_main STATIC test_main.cpp)
target_link_libraries(mbobs_test_main PUBLIC Catch2::Catch2)
if(MBOBS_SANITIZE OR MBOBS_FUZZ)
  # Catch2's own session code, still instrumented, but not optimized: at -O1 with the sanitizers
  # it was the costliest file of the sanitizer build (81 s of CPU, 50 s at -O0, gcc 12).
  target_compile_options(mbobs_test_main PRIVATE -O0)
endif()

# tests/<area>/*.cpp form one test binary per area: test_core, test_models, ...
# An area's binary links what its CMakeLists.txt fragment says (tests/<area>/link.cmake).
file(GLOB test_areas LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area_dir ${test_areas})
  if(IS_DIRECTORY ${area_dir} AND EXISTS ${area_dir}/link.cmake)
    get_filename_component(area ${area_dir} NAME)
    file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/*.cpp)
    if(NOT area_sources)
      continue()
    endif()
    add_executable(test_${area} ${area_sources})
    target_link_libraries(test_${area} PRIVATE mbobs_test_main mbobs_core mbobs_warnings)
    target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # Unity batches of up to 16 sources: the headers every test includes (Catch2, Eigen, the
    # core interfaces) are compiled once per batch, about half the CPU of one object per source
    # (a cold Release build: test_runner 24 against 56 CPU s, test_vehicle 23 against 55).
    # Changing a test source recompiles its batch, at most its area's binary. So names
    # local to a test source (anonymous namespace) must differ between the sources of one area.
    set_target_properties(test_${area} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
    set(MBOBS_TEST_TARGET test_${area})
    include(${area_dir}/link.cmake)
    # --warn NoTests: a ctest entry whose name matches no test case fails instead of passing
    # empty (a ';' in a test name splits it into two such entries).
    catch_discover_tests(test_${area} TEST_PREFIX "${area}: " EXTRA_ARGS --warn NoTests
      PROPERTIES ENVIRONMENT "MBOBS_SOURCE_DIR=${PROJECT_SOURCE_DIR};MBOBS_BUILD_DIR=${PROJECT_BINARY_DIR}")
  endif()
endforeach()

# The out-of-tree example plugin builds against the installed package and runs.
add_test(NAME "install: example plugin builds against the installed package"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/example_plugin_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("install: example plugin builds against the installed package"
  PROPERTIES TIMEOUT 600)

# scripts/identify-tyres recovers the tyres of a simulated car of known parameters (Python 3 with
# NumPy and SciPy, Debian's python3-numpy and python3-scipy).
add_test(NAME "identification: identify-tyres recovers the tyres of a simulated car"
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/identification/identify_tyres_test.py
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("identification: identify-tyres recovers the tyres of a simulated car"
  PROPERTIES TIMEOUT 600)
# No tracked file refers the reader to a document outside the repository.
add_test(NAME "repository: no file refers to a document outside it"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/repository/stands_alone_test.sh ${PROJECT_SOURCE_DIR})

# Every shipped config is valid under `mbobs schema` (python3-jsonschema), which refuses planted mistakes.
add_test(NAME "repository: every shipped config is valid under mbobs schema"
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repository/schema_test.py
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
# docs/filters.md documents every parameter the filter plugins declare, and no other.
add_test(NAME "repository: docs/filters.md documents every declared filter parameter"
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/repository/filter_docs_test.py
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# The recipes of docs/cluster.md (GNU parallel, a Slurm job array on a one-node Slurm the test
# starts), run as written; about 30 s. Needs root, parallel, slurm-wlm, munge and jq (scripts/test
# installs them); without them it is reported skipped. Label "cluster": ctest -LE cluster leaves
# it out (the sanitizer suite does).
add_test(NAME "cluster: the recipes of docs/cluster.md run as written"
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/cluster_recipe_test.sh
          ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties("cluster: the recipes of docs/cluster.md run as written"
  PROPERTIES LABELS cluster SKIP_RETURN_CODE 77 TIMEOUT 600)
