# SPDX-License-Identifier: MIT
add_library(motif_stream
  src/text_scanner.cc
  src/utf8.cc
  src/atomic_file.cc
  src/bvh_reader.cc
  src/asf_amc_reader.cc
  src/motion_file.cc
  src/event_sink.cc
  src/file_source.cc
  src/frame_ring.cc
  src/live_runner.cc
  src/udp.cc
  src/osc_sink.cc
  src/osc.cc
  src/vmc.cc
  src/bvh_text.cc
)
add_library(motif::stream ALIAS motif_stream)
set_target_properties(motif_stream PROPERTIES EXPORT_NAME stream OUTPUT_NAME motif_stream)
target_compile_features(motif_stream PUBLIC cxx_std_20)
target_include_directories(motif_stream PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motif_stream PUBLIC motif::core Boost::headers Threads::Threads)
motif_private_flags(motif_stream)

install(TARGETS motif_stream EXPORT motifTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/motif DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
