#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Reproduces the README's performance tables (Release build, one thread; needs ../shared/data):
#   1. N = 100,000: exact, lsh and hnsw side by side (agreement with the exact pipeline)
#   2. N = 1,000,000: lsh and hnsw side by side
#   3. window mode: resident memory from 1M to 5M frames with a 1M-frame window (lsh)
#   4. live: 120 Hz latency and a 50x real-time VMC feed on loopback
# Takes about 25 minutes on 2 cores. Results go to build/bench/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOTIF_BUILD_TESTS=OFF > /dev/null
cmake --build build/release -j "$(nproc)"
motif=./build/release/tools/motif
mkdir -p build/bench
$motif bench --frames 1e5 --index exact,lsh,hnsw --repeats 3 --json build/bench/bench_100k.json
$motif bench --frames 1e6 --index lsh,hnsw --repeats 3 --json build/bench/bench_1m.json
# 1M frames at 120 fps = 8333.33 s of window.
$motif bench --frames 5e6 --index lsh --window 8333.34 --memory-curve --recall-queries 0 --repeats 1 \
  --json build/bench/bench_window.json
tests/bench/live_bench.sh build/release 5 30
# The same with replay, listen and oscdump all on one vCPU (see the README: cross-vCPU wake-ups).
taskset -c 0 tests/bench/live_bench.sh build/release 5 30
