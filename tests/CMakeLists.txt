# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(motif_test_support STATIC support/test_data.cc)
target_include_directories(motif_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motif_test_support PUBLIC motif::core GTest::gtest PRIVATE motif_warnings)
target_compile_definitions(motif_test_support PRIVATE
  MOTIF_SHARED_DATA="${MOTIF_SHARED_DATA}"
  MOTIF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*_test.cc)
add_executable(motif_core_tests ${core_test_sources})
target_link_libraries(motif_core_tests PRIVATE motif::core motif_test_support GTest::gtest_main
                      motif_warnings motif_sanitize)
gtest_discover_tests(motif_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

if(MOTIF_BUILD_STREAM)
  file(GLOB stream_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stream/*_test.cc)
  add_executable(motif_stream_tests ${stream_test_sources})
  target_link_libraries(motif_stream_tests PRIVATE motif::stream motif_test_support
                        GTest::gtest_main motif_warnings motif_sanitize)
  gtest_discover_tests(motif_stream_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stream)
endif()

if(MOTIF_BUILD_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(install)
endif()

if(MOTIF_BUILD_FUZZERS AND MOTIF_BUILD_STREAM)
  add_subdirectory(fuzz)
endif()

if(MOTIF_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(motif_micro_bench bench/micro_bench.cc)
    target_include_directories(motif_micro_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(motif_micro_bench PRIVATE motif::core benchmark::benchmark motif_warnings motif_sanitize)
    # CI only builds the benchmarks and does a dry run.
    add_test(NAME bench.micro_dry_run COMMAND motif_micro_bench --benchmark_min_time=0.001 --benchmark_filter=BM_PoseDistance|BM_TrackerStep/8)
    set_tests_properties(bench.micro_dry_run PROPERTIES LABELS bench)
  else()
    message(STATUS "Google Benchmark not found: micro-benchmarks disabled")
  endif()
endif()
