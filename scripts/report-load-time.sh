#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Measures how long a `motif report` page takes to open in headless Chromium, over RUNS runs
# (default 5), printing each and the medians: the page's own times since navigation start, read
# from the self-check it writes into the DOM (ready = its script done and every figure drawn;
# load = the load event), and the browser's wall time for the page less that for about:blank
# (the browser's own start-up). Run it on an idle machine: other builds distort the numbers.
#   scripts/report-load-time.sh report.html [RUNS]
set -euo pipefail
page=$(realpath "$1")
runs=${2:-5}
profile=$(mktemp -d)
trap 'rm -rf "$profile"' EXIT
browse() {
  chromium --headless --disable-gpu --no-sandbox --no-first-run --user-data-dir="$profile" \
    "--host-resolver-rules=MAP * ~NOTFOUND" --proxy-server=127.0.0.1:9 --dump-dom "$1" 2>/dev/null
}
ms() { echo $(( $(date +%s%N) / 1000000 )); }
ready=() load=() extra=()
for _ in $(seq "$runs"); do
  t0=$(ms); browse about:blank >/dev/null; t1=$(ms)
  dom=$(browse "file://$page"); t2=$(ms)
  ready+=("$(grep -o '"ready_ms":[0-9]*' <<<"$dom" | cut -d: -f2)")
  load+=("$(grep -o '"load_ms":[0-9]*' <<<"$dom" | cut -d: -f2)")
  extra+=("$(( (t2 - t1) - (t1 - t0) ))")
  echo "ready ${ready[-1]} ms, load ${load[-1]} ms, wall beyond about:blank ${extra[-1]} ms"
done
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
echo "median of $runs: ready $(median "${ready[@]}") ms, load $(median "${load[@]}") ms, wall beyond about:blank $(median "${extra[@]}") ms ($(du -h "$page" | cut -f1))"
