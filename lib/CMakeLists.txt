# SPDX-License-Identifier: MIT
add_library(motif_core
  src/check.cc
  src/large_buffer.cc
  src/rotation.cc
  src/skeleton.cc
  src/features.cc
  src/normalized_cut.cc
  src/exact_index.cc
  src/index_factory.cc
  src/lsh_index.cc
  src/feature_store.cc
  src/path_tracker.cc
  src/alignment.cc
  src/motif_sets.cc
  src/detector.cc
  src/miner.cc
  src/resample.cc
)
add_library(motif::core ALIAS motif_core)
set_target_properties(motif_core PROPERTIES EXPORT_NAME core OUTPUT_NAME motif_core)
target_compile_features(motif_core PUBLIC cxx_std_20)
target_include_directories(motif_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(motif_core PUBLIC Eigen3::Eigen)
find_package(spectra CONFIG REQUIRED)
target_link_libraries(motif_core PRIVATE $<BUILD_INTERFACE:Spectra::Spectra>)
motif_private_flags(motif_core)
# The distance kernel takes square roots of non-negative values only: without errno handling
# they vectorise.
set_source_files_properties(src/features.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# hnswlib (Debian libhnswlib-dev, header-only): the comparison backend, when found.
find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h)
if(HNSWLIB_INCLUDE_DIR)
  set(_motif_hnsw_default ON)
else()
  set(_motif_hnsw_default OFF)
endif()
option(MOTIF_WITH_HNSWLIB "Build the hnswlib comparison backend (IndexKind::kHnsw)" ${_motif_hnsw_default})
if(MOTIF_WITH_HNSWLIB)
  if(NOT HNSWLIB_INCLUDE_DIR)
    message(FATAL_ERROR "MOTIF_WITH_HNSWLIB is ON but hnswlib/hnswlib.h was not found (apt install libhnswlib-dev)")
  endif()
  target_sources(motif_core PRIVATE src/hnsw_index.cc)
  target_compile_definitions(motif_core PRIVATE MOTIF_HAVE_HNSWLIB)
  if(MOTIF_SANITIZE)
    # hnswlib 0.6's SSE prefetch reads one link past a neighbour list (nmslib/hnswlib#107, PR #459):
    # harmless, but ASan stops on it. Our spaces bring their own distance code, so under the
    # sanitizers only the prefetches go (upstream's own ASan CI runs without them too).
    set_source_files_properties(src/hnsw_index.cc PROPERTIES COMPILE_DEFINITIONS NO_MANUAL_VECTORIZATION)
  endif()
  # Never add an implicit directory (-isystem /usr/include breaks #include_next in libstdc++).
  if(NOT HNSWLIB_INCLUDE_DIR IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    target_include_directories(motif_core SYSTEM PRIVATE $<BUILD_INTERFACE:${HNSWLIB_INCLUDE_DIR}>)
  endif()
endif()
message(STATUS "  MOTIF_WITH_HNSWLIB = ${MOTIF_WITH_HNSWLIB}")
if(TARGET Boost::headers)
  target_link_libraries(motif_core PUBLIC Boost::headers)
endif()

install(TARGETS motif_core EXPORT motifTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(MOTIF_WITH_HNSWLIB)
  install(DIRECTORY include/motif DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()  # the header of a backend that is not built would only give link errors
  install(DIRECTORY include/motif DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN hnsw_index.h EXCLUDE)
endif()
