cmake_minimum_required(VERSION 3.25)
project(mbobs VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "State observers (Kalman filters) built on multibody models")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MBOBS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(MBOBS_BUILD_TESTS "Build the Catch2 test suite" ON)
option(MBOBS_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MBOBS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test --sanitize)" OFF)
option(MBOBS_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; implies MBOBS_SANITIZE)" OFF)
option(MBOBS_UNITY_BUILD "Compile every library, plugin and program as unity batches (one-shot builds: CI)" OFF)
# A unity batch compiles up to 16 sources of one target as one file, so the headers they share
# (Eigen, nlohmann::json, the core interfaces) are parsed and instantiated once per batch instead
# of once per source. It is for builds made once from nothing (scripts/test and .ci/run turn it on):
# a developer's incremental build stays one object per source (the default), where changing a
# source recompiles that source only, and where a source that misses an include of its own still
# fails to compile. The test binaries are always unity batches (tests/CMakeLists.txt).
if(MBOBS_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Everything lands in build/bin and build/lib so that plugins sit in a known place
# relative to the executable (build/lib/mbobs/plugins).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(MBOBS_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/mbobs/plugins)
include(GNUInstallDirs)
set(MBOBS_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/mbobs/plugins)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(CLI11 REQUIRED)
# SuiteSparse 5.12 (Debian 12) ships no CMake config and no pkg-config file for its libraries:
# find them by hand and wrap each in an imported target. CHOLMOD factorizes ALI3-P's tangent
# matrix on the sparse path, KLU the dependent block of the constraint Jacobian.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)
if(NOT TARGET SuiteSparse::CHOLMOD)
  add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::CHOLMOD PROPERTIES
    IMPORTED_LOCATION ${CHOLMOD_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${CHOLMOD_INCLUDE_DIR})
endif()
if(NOT TARGET SuiteSparse::KLU)
  add_library(SuiteSparse::KLU UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::KLU PROPERTIES
    IMPORTED_LOCATION ${KLU_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${KLU_INCLUDE_DIR})
endif()

add_library(mbobs_warnings INTERFACE)
target_compile_options(mbobs_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(MBOBS_WARNINGS_AS_ERRORS)
  target_compile_options(mbobs_warnings INTERFACE -Werror)
endif()
# Sanitizers apply to everything built here (core, plugins, tests), so code that a plugin
# loaded with dlopen runs is instrumented like the rest. -fno-sanitize-recover=all makes any
# UBSan finding abort the process, so a finding fails its test instead of printing a warning.
if(MBOBS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "MBOBS_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation for libFuzzer everywhere; only the fuzz targets link its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(MBOBS_SANITIZE OR MBOBS_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(plugins/cmake/mbobsPlugin.cmake)

add_subdirectory(core)

# Every concrete model, sensor and filter is a plugin in its own folder.
foreach(kind models sensors filters)
  file(GLOB kind_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${kind}/*)
  foreach(dir ${kind_dirs})
    if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endforeach()

add_subdirectory(runner)
add_subdirectory(cli)

if(MBOBS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MBOBS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
