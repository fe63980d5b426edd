# SPDX-License-Identifier: MIT
# A downstream project: finds the installed package and links motif::core and motif::stream.
cmake_minimum_required(VERSION 3.21)
project(motif_consumer LANGUAGES CXX)
find_package(motifstream 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE motif::core motif::stream)
