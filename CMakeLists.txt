cmake_minimum_required(VERSION 3.22)
project(hfdib-vdb VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(HFDIB_BUILD_TESTS "Build the test suite" ON)
option(HFDIB_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(cmake/Dependencies.cmake)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3 -march=x86-64-v2)
endif()

add_subdirectory(engine)
add_subdirectory(geometry)
add_subdirectory(solvers)
add_subdirectory(apps)

if(HFDIB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HFDIB_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
