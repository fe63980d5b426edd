#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Soak of the live runner (README "Reliability"): 10 million frames (or FRAMES) in window mode,
# in-process, as fast as the detector takes them, resident memory every 500,000 frames; fails
# when a frame is dropped, counters disagree with the events, or memory after the window has
# filled drifts beyond 5%. Release build in build/soak; output in build/soak/soak.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
frames=${1:-1e7}
cmake -S . -B build/soak -G Ninja -DCMAKE_BUILD_TYPE=Release -DMOTIF_BUILD_TOOLS=OFF \
  -DMOTIF_BUILD_EXAMPLES=OFF > /dev/null
cmake --build build/soak -j "${JOBS:-2}" --target motif_live_soak
build/soak/tests/motif_live_soak --frames "$frames" --window 300 --every 5e5 --max-rss-drift 0.05 |
  tee build/soak/soak.txt
