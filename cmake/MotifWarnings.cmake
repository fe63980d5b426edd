# SPDX-License-Identifier: MIT
# Warnings and sanitizers as INTERFACE targets, linked PRIVATE by every project target.
add_library(motif_warnings INTERFACE)
target_compile_options(motif_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                 -Wold-style-cast -Wsuggest-override>)
if(MOTIF_WERROR)
  target_compile_options(motif_warnings INTERFACE -Werror)
endif()

# libFuzzer builds (clang) instrument every project target for coverage, so the fuzzers see the
# readers' branches, not only their own file's; the sanitizer runtime provides the hooks.
if(MOTIF_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND NOT MOTIF_SANITIZE)
  set(MOTIF_SANITIZE "address,undefined" CACHE STRING "Sanitizers, e.g. address,undefined" FORCE)
endif()
add_library(motif_sanitize INTERFACE)
if(MOTIF_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  target_compile_options(motif_sanitize INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(MOTIF_SANITIZE)
  target_compile_options(motif_sanitize INTERFACE -fsanitize=${MOTIF_SANITIZE}
                         -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(motif_sanitize INTERFACE -fsanitize=${MOTIF_SANITIZE})
endif()

# Links warnings and sanitizers into a target without leaking them into the install export.
function(motif_private_flags target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:motif_warnings>
                                          $<BUILD_INTERFACE:motif_sanitize>)
endfunction()
