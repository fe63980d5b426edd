# SPDX-License-Identifier: MIT
# Warnings and sanitizers as INTERFACE targets, linked PRIVATE by every project target.
add_library(motif_warnings INTERFACE)
target_compile_options(motif_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                 -Wold-style-cast -Wsuggest-override>)
if(MOTIF_WERROR)
  target_compile_options(motif_warnings INTERFACE -Werror)
endif()

add_library(motif_sanitize INTERFACE)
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
