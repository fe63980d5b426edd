# SPDX-License-Identifier: MIT
# Examples use the public targets only; each is run by ctest.
if(NOT MOTIF_BUILD_STREAM)
  return()
endif()
add_executable(embed_detector embed_detector.cc)
target_link_libraries(embed_detector PRIVATE motif::core motif::stream)
motif_private_flags(embed_detector)
add_test(NAME example.embed_detector
         COMMAND embed_detector ${PROJECT_SOURCE_DIR}/tests/data/131_02.bvh)
set_tests_properties(example.embed_detector PROPERTIES LABELS example
                     PASS_REGULAR_EXPRESSION "motif [0-9]+ recurs")
