# An out-of-tree filter plugin, built against an installed mbobs:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<mbobs prefix> && cmake --build build
#   mbobs plugins --plugins build        # lists exampleKF
cmake_minimum_required(VERSION 3.20)
project(mbobs_example_filter LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mbobs 0.1 CONFIG REQUIRED)
mbobs_add_plugin(mbobs_exampleKF SOURCES linear_kf.cpp)
