# SPDX-License-Identifier: MIT
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
    -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DCXX=${CMAKE_CXX_COMPILER}
    -DSANITIZE=${MOTIF_SANITIZE}
    -DSAMPLE=${PROJECT_SOURCE_DIR}/tests/data/131_01.bvh
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 600)
