#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates tools/motif/report_page.png, the README's screenshot of `motif report`: runs the
# browser test (tests/tools/report_browser.cmake) on the bundled samples and keeps its screenshot.
# MOTIF=path/to/motif picks the binary (default: build/release/tools/motif, built when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
motif=${MOTIF:-build/release/tools/motif}
if [ ! -x "$motif" ]; then
  cmake --preset release >/dev/null
  cmake --build build/release -j "$(nproc)" --target motif
fi
cmake -DMOTIF="$motif" -DDATA=tests/data -DOUT=build/report-screenshot \
  -DSCREENSHOT_COPY=tools/motif/report_page.png -P tests/tools/report_browser.cmake
