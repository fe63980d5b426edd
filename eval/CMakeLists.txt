# SPDX-License-Identifier: MIT
# Evaluation code shared by `motif bench` and the acceptance tests (planted streams, ground truth,
# one-to-one scoring). Internal: not installed, not part of the public API.
add_library(motif_eval STATIC
  src/planted.cc
  src/scoring.cc
)
target_include_directories(motif_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motif_eval PUBLIC motif::core)
motif_private_flags(motif_eval)
