#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs what is missing, builds the Release CLI and mines the bundled samples.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOTIF_BUILD_TESTS=OFF
cmake --build build/release -j "$(nproc)"
./build/release/tools/motif mine tests/data/charleston1.amc tests/data/charleston2.amc
