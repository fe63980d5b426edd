# SPDX-License-Identifier: MIT
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(motif_test_support STATIC support/test_data.cc)
target_include_directories(motif_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motif_test_support PUBLIC motif::core motif_eval GTest::gtest PRIVATE motif_warnings)
target_compile_definitions(motif_test_support PRIVATE
  MOTIF_SHARED_DATA="${MOTIF_SHARED_DATA}"
  MOTIF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

file(GLOB core_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lib/*_test.cc)
add_executable(motif_core_tests ${core_test_sources})
target_link_libraries(motif_core_tests PRIVATE motif::core motif_eval motif_test_support GTest::gtest_main
                      motif_warnings motif_sanitize)
gtest_discover_tests(motif_core_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

# Counts operator new, so it is a binary of its own.
add_executable(motif_alloc_tests alloc/hot_path_alloc_test.cc)
target_link_libraries(motif_alloc_tests PRIVATE motif::core motif_test_support GTest::gtest_main
                      motif_warnings motif_sanitize)
gtest_discover_tests(motif_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)

if(MOTIF_BUILD_STREAM)
  file(GLOB stream_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stream/*_test.cc
       ${CMAKE_CURRENT_SOURCE_DIR}/eval/*_test.cc)
  list(REMOVE_ITEM stream_test_sources ${CMAKE_CURRENT_SOURCE_DIR}/stream/live_alloc_test.cc)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(motif_stream_tests ${stream_test_sources})
  target_link_libraries(motif_stream_tests PRIVATE motif::stream motif_test_support
                        nlohmann_json::nlohmann_json GTest::gtest_main motif_warnings motif_sanitize)
  gtest_discover_tests(motif_stream_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stream)
  # Counts operator new, so it is a binary of its own (like motif_alloc_tests).
  add_executable(motif_stream_alloc_tests stream/live_alloc_test.cc)
  target_link_libraries(motif_stream_alloc_tests PRIVATE motif::stream motif_test_support GTest::gtest_main
                        motif_warnings motif_sanitize)
  gtest_discover_tests(motif_stream_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS stream)
  # Live runner soak (scripts/soak.sh runs 10 million frames); ctest runs a short one.
  add_executable(motif_live_soak bench/live_soak.cc)
  target_link_libraries(motif_live_soak PRIVATE motif::stream motif_eval motif_warnings motif_sanitize)
  target_compile_definitions(motif_live_soak PRIVATE MOTIF_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  add_test(NAME soak.live_reduced COMMAND motif_live_soak --frames 12000 --window 30 --every 3000)
  set_tests_properties(soak.live_reduced PROPERTIES LABELS stream TIMEOUT 300)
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

# Header self-containment: one translation unit per public lib header, compiled with only the
# project's include folder, Eigen and Boost on the path.
file(GLOB_RECURSE core_headers RELATIVE ${PROJECT_SOURCE_DIR}/lib/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/lib/include/motif/*.h)
set(header_tus "")
foreach(h ${core_headers})
  string(MAKE_C_IDENTIFIER ${h} id)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cc)
  file(GENERATE OUTPUT ${tu} CONTENT "#include \"${h}\"\n#include \"${h}\"\n")
  list(APPEND header_tus ${tu})
endforeach()
add_library(motif_header_check OBJECT ${header_tus})
target_include_directories(motif_header_check PRIVATE ${PROJECT_SOURCE_DIR}/lib/include)
target_link_libraries(motif_header_check PRIVATE Eigen3::Eigen motif_warnings)
if(TARGET Boost::headers)
  target_link_libraries(motif_header_check PRIVATE Boost::headers)
endif()
target_compile_features(motif_header_check PRIVATE cxx_std_20)
