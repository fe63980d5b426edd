#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds everything with warnings as errors under AddressSanitizer + UndefinedBehaviorSanitizer
# and runs every test (unit, property, real-data, CLI, install, examples), then the allocation
# tests without sanitizers. This is the README's test command and exactly what CI runs.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
# Layer rules (fails on a violation) and the list of functions over 80 lines (a report).
python3 scripts/check-layers.py
build=build/check
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIF_WERROR=ON \
  -DMOTIF_SANITIZE=address,undefined -DMOTIF_BUILD_BENCHMARKS=ON -DMOTIF_BUILD_FUZZERS=ON
cmake --build "$build" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" -j "$(nproc)" --output-on-failure
# Allocation counting replaces operator new, which ASan owns, so those tests skip above: run them
# again in a build without sanitizers.
plain=build/check-alloc
cmake -S . -B "$plain" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DMOTIF_WERROR=ON -DMOTIF_BUILD_TOOLS=OFF
cmake --build "$plain" -j "$(nproc)" --target motif_alloc_tests motif_stream_alloc_tests
"$plain/tests/motif_alloc_tests" && "$plain/tests/motif_stream_alloc_tests"
