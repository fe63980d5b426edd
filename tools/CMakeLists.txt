# SPDX-License-Identifier: MIT
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(motif
  motif/main.cc
  motif/common.cc
  motif/info.cc
  motif/mine.cc
  motif/bench.cc
  motif/listen.cc
  motif/replay.cc
)
target_link_libraries(motif PRIVATE motif::core motif::stream motif_eval CLI11::CLI11 nlohmann_json::nlohmann_json)
motif_private_flags(motif)
# Default clips of `motif bench` (overridden by --data or the MOTIF_SHARED_DATA environment variable).
target_compile_definitions(motif PRIVATE MOTIF_DEFAULT_SHARED_DATA="${MOTIF_SHARED_DATA}")
install(TARGETS motif EXPORT motifTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
