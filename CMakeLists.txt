cmake_minimum_required(VERSION 3.22)
project(motioncue VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(MOTIONCUE_WERROR "Treat compiler warnings as errors" OFF)
option(MOTIONCUE_BUILD_TESTS "Build the test suite" ON)
option(MOTIONCUE_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Warnings apply to the project's own code only (generated DDS code gets none).
add_library(motioncue_warnings INTERFACE)
target_compile_options(motioncue_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast)
if(MOTIONCUE_WERROR)
  target_compile_options(motioncue_warnings INTERFACE -Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED)  # credential diagnostics (DDS Security)
find_package(tinyxml2 REQUIRED)
find_package(fmt 9 REQUIRED)  # formatting into fixed buffers (the servo loop's log lines)

set(MOTIONCUE_CONFIG_DIR "${CMAKE_SOURCE_DIR}/configs")

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(services)

if(MOTIONCUE_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOTIONCUE_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(tests/benchmarks)
endif()
