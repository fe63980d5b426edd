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
  motif/report.cc
  motif/export.cc
  motif/mined_doc.cc
  ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
)
# The report page's HTML and JS, embedded as byte arrays.
set(report_assets ${CMAKE_CURRENT_SOURCE_DIR}/motif/report_page.html ${CMAKE_CURRENT_SOURCE_DIR}/motif/report_page.js)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc
          "-DASSETS=ReportPageHtml=${CMAKE_CURRENT_SOURCE_DIR}/motif/report_page.html|ReportPageJs=${CMAKE_CURRENT_SOURCE_DIR}/motif/report_page.js"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/motif/embed_assets.cmake
  DEPENDS ${report_assets} ${CMAKE_CURRENT_SOURCE_DIR}/motif/embed_assets.cmake
  COMMENT "Embedding the report page"
  VERBATIM)
target_include_directories(motif PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/motif)
target_link_libraries(motif PRIVATE motif::core motif::stream motif_eval CLI11::CLI11 nlohmann_json::nlohmann_json)
motif_private_flags(motif)
# Default clips of `motif bench` (overridden by --data or the MOTIF_SHARED_DATA environment variable).
target_compile_definitions(motif PRIVATE MOTIF_DEFAULT_SHARED_DATA="${MOTIF_SHARED_DATA}")
install(TARGETS motif EXPORT motifTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
