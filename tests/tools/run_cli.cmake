# SPDX-License-Identifier: MIT
# Runs one CLI command and checks its exit code and output:
#   cmake -DCMD="a|b|c" -DEXPECT_CODE=2 [-DEXPECT_STDERR=regex] [-DEXPECT_STDOUT=regex]
#         [-DEXPECT_FILE=path -DEXPECT_FILE_REGEX=regex] -P run_cli.cmake
string(REPLACE "|" ";" CMD "${CMD}")
execute_process(COMMAND ${CMD} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                TIMEOUT 300)
if(NOT "${code}" STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}\nstdout:\n${out}\nstderr:\n${err}")
endif()
if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "stderr does not match '${EXPECT_STDERR}':\n${err}")
endif()
if(DEFINED EXPECT_STDOUT AND NOT out MATCHES "${EXPECT_STDOUT}")
  message(FATAL_ERROR "stdout does not match '${EXPECT_STDOUT}':\n${out}")
endif()
if(DEFINED EXPECT_FILE)
  file(READ "${EXPECT_FILE}" content)
  if(NOT content MATCHES "${EXPECT_FILE_REGEX}")
    message(FATAL_ERROR "${EXPECT_FILE} does not match '${EXPECT_FILE_REGEX}'")
  endif()
endif()
