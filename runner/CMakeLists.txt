# The experiment runner: a JSON study (model, model errors, sensor sets, filters, Monte Carlo
# repetitions) expanded into runs, executed on a thread pool, and written as results.json,
# results.csv, report.md, plots and manifest.json. It knows no concrete plugin: everything is
# created through mbobs::PluginRegistry by name. Linked by the CLI (run, validate, merge).
file(GLOB MBOBS_RUNNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mbobs_runner STATIC ${MBOBS_RUNNER_SOURCES})
target_include_directories(mbobs_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
find_package(Threads REQUIRED)
# `mbobs tune` searches with NLopt (Debian: libnlopt-cxx-dev, whose config names the library
# NLopt::nlopt_cxx; a plain NLopt build names it NLopt::nlopt). Only its C API and the header
# nlopt.hpp are used, which both provide.
find_package(NLopt 2.7 CONFIG REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(MBOBS_NLOPT_TARGET NLopt::nlopt_cxx)
else()
  set(MBOBS_NLOPT_TARGET NLopt::nlopt)
endif()
target_link_libraries(mbobs_runner PUBLIC mbobs_core Threads::Threads PRIVATE mbobs_warnings ${MBOBS_NLOPT_TARGET})

# What the manifest records about the build: the compiler's flags for this build type, the
# commit at configure time (the program asks git again at run time, from the source folder).
string(TOUPPER "${CMAKE_BUILD_TYPE}" mbobs_build_type_upper)
set(MBOBS_RUNNER_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${mbobs_build_type_upper}}")
string(STRIP "${MBOBS_RUNNER_FLAGS}" MBOBS_RUNNER_FLAGS)
find_package(Git QUIET)
set(MBOBS_CONFIGURE_COMMIT "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse HEAD
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    OUTPUT_VARIABLE mbobs_commit OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE mbobs_git_result ERROR_QUIET)
  if(mbobs_git_result EQUAL 0 AND mbobs_commit)
    set(MBOBS_CONFIGURE_COMMIT "${mbobs_commit}")
  endif()
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/manifest.cpp PROPERTIES
  COMPILE_DEFINITIONS
  "MBOBS_RUNNER_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";MBOBS_RUNNER_CXX_FLAGS=\"${MBOBS_RUNNER_FLAGS}\";MBOBS_RUNNER_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";MBOBS_RUNNER_CONFIGURE_COMMIT=\"${MBOBS_CONFIGURE_COMMIT}\";MBOBS_RUNNER_VERSION=\"${PROJECT_VERSION}\"")
