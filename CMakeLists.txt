cmake_minimum_required(VERSION 3.18)
project(tec VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Tactile ergodic coverage on curved surfaces")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TEC_BUILD_TESTS "Build the unit and CLI tests" ON)
option(TEC_BUILD_BENCHMARKS "Build the Google Benchmark programs in bench/" OFF)
option(TEC_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)
option(TEC_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(TEC_WITH_PCL "Read and write PCD through PCL" ON)

if(TEC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

# Warnings apply to our code only: the target below is linked by every tec target.
add_library(tec_warnings INTERFACE)
target_compile_options(tec_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

add_subdirectory(lib)
add_subdirectory(tools)

if(TEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TEC_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(bench)
endif()
if(TEC_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(fuzz)
endif()

include(cmake/Install.cmake)
