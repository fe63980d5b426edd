# SPDX-License-Identifier: MIT
# `motif report -o PATH` where PATH cannot be written: a clear "error: ..." with exit code 2, an
# existing file at PATH is left as it was, and no partial or temporary file remains.
#   cmake -DMOTIF=motif -DDATA=tests/data -DOUT=dir -P report_unwritable.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}/taken")  # a folder where the page should go
function(expect_failure target regex)
  execute_process(COMMAND "${MOTIF}" report "${DATA}/131_02.bvh" -o "${target}"
                  RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE err TIMEOUT 300)
  if(NOT code EQUAL 2 OR NOT err MATCHES "${regex}")
    message(FATAL_ERROR "-o ${target}: exit ${code}, stderr:\n${err}\nexpected exit 2 and '${regex}'")
  endif()
  message("-o ${target}: ${err}")
endfunction()
expect_failure("${OUT}/taken" "^error: [^\n]*taken: cannot open for writing: Is a directory")
expect_failure("/proc/version/report.html" "^error: -o: folder '/proc/version' does not exist")
expect_failure("/proc/motif-report.html" "^error: /proc/motif-report.html: cannot open for writing")
file(GLOB left "${OUT}/*")
if(NOT left STREQUAL "${OUT}/taken")
  message(FATAL_ERROR "files left behind: ${left}")
endif()
file(GLOB inside "${OUT}/taken/*")
if(inside)
  message(FATAL_ERROR "files written into the folder: ${inside}")
endif()
