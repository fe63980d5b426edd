# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.21)
project(motifstream VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Online motion-motif discovery in streaming skeletal motion capture")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOTIF_BUILD_STREAM "Build motif::stream (readers, live I/O; needs Boost)" ON)
option(MOTIF_BUILD_TOOLS "Build the motif CLI" ${PROJECT_IS_TOP_LEVEL})
option(MOTIF_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(MOTIF_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(MOTIF_BUILD_BENCHMARKS "Build Google Benchmark micro-benchmarks" OFF)
option(MOTIF_BUILD_FUZZERS "Build libFuzzer targets (clang) or replay drivers (gcc)" OFF)
option(MOTIF_WERROR "Treat warnings as errors" OFF)
set(MOTIF_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
set(MOTIF_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared real mocap data (tests skip when absent)")

if(MOTIF_BUILD_TOOLS AND NOT MOTIF_BUILD_STREAM)
  message(FATAL_ERROR "MOTIF_BUILD_TOOLS needs MOTIF_BUILD_STREAM")
endif()

include(GNUInstallDirs)
include(cmake/MotifWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
if(MOTIF_BUILD_STREAM)
  find_package(Boost 1.74 REQUIRED)
endif()

add_subdirectory(lib)
if(MOTIF_BUILD_TOOLS OR MOTIF_BUILD_TESTS)
  add_subdirectory(eval)
endif()
if(MOTIF_BUILD_STREAM)
  add_subdirectory(stream)
endif()
if(MOTIF_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(MOTIF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOTIF_BUILD_EXAMPLES)
  if(NOT MOTIF_BUILD_TESTS)
    enable_testing()
  endif()
  add_subdirectory(examples)
endif()

include(cmake/MotifInstall.cmake)

message(STATUS "motifstream ${PROJECT_VERSION} options:")
foreach(opt MOTIF_BUILD_STREAM MOTIF_BUILD_TOOLS MOTIF_BUILD_TESTS MOTIF_BUILD_EXAMPLES
            MOTIF_BUILD_BENCHMARKS MOTIF_BUILD_FUZZERS MOTIF_WERROR MOTIF_SANITIZE)
  message(STATUS "  ${opt} = ${${opt}}")
endforeach()
message(STATUS "  CMAKE_BUILD_TYPE = ${CMAKE_BUILD_TYPE}")
message(STATUS "  MOTIF_SHARED_DATA = ${MOTIF_SHARED_DATA}")
