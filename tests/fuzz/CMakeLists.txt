# SPDX-License-Identifier: MIT
# With clang: real libFuzzer binaries (-fsanitize=fuzzer). With any compiler: replay drivers that
# run the corpus under ctest.
foreach(name bvh amc osc bvhtext)
  add_executable(${name}_fuzz_replay ${name}_fuzz.cc replay_main.cc)
  target_link_libraries(${name}_fuzz_replay PRIVATE motif::stream motif_warnings motif_sanitize)
  add_test(NAME fuzz.${name}_corpus COMMAND ${name}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name}_corpus PROPERTIES LABELS fuzz)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    add_executable(${name}_fuzz ${name}_fuzz.cc)
    target_compile_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name}_fuzz PRIVATE motif::stream)
  endif()
endforeach()
# The BVH text decoder takes its skeleton from a bundled file.
foreach(t bvhtext_fuzz_replay bvhtext_fuzz)
  if(TARGET ${t})
    target_compile_definitions(${t} PRIVATE MOTIF_FUZZ_SKELETON="${PROJECT_SOURCE_DIR}/tests/data/131_01.bvh")
  endif()
endforeach()
