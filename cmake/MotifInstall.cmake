# SPDX-License-Identifier: MIT
include(CMakePackageConfigHelpers)

set(MOTIF_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/motifstream)
install(EXPORT motifTargets NAMESPACE motif:: DESTINATION ${MOTIF_CMAKE_DIR})
set(MOTIF_WITH_STREAM ${MOTIF_BUILD_STREAM})
configure_package_config_file(cmake/motifstreamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/motifstreamConfig.cmake INSTALL_DESTINATION ${MOTIF_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/motifstreamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/motifstreamConfig.cmake
              ${PROJECT_BINARY_DIR}/motifstreamConfigVersion.cmake
        DESTINATION ${MOTIF_CMAKE_DIR})
