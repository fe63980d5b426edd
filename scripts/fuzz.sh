#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs every libFuzzer target in tests/fuzz for SECONDS each, one after another (one job each),
# then merges the inputs that add coverage into tests/fuzz/corpus/<name> (-merge=1 keeps the
# corpus minimal). Needs clang-14. Prints the executions per target; stops at the first crash.
#   scripts/fuzz.sh SECONDS [TARGET...]      e.g. scripts/fuzz.sh 600 bvh osc
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ $# -lt 1 || ! $1 =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh SECONDS [bvh|amc|osc|bvhtext ...]" >&2
  exit 2
fi
seconds=$1
shift
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(bvh amc osc bvhtext)
build=${FUZZ_BUILD:-build/fuzz}
CXX=clang++-14 cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DMOTIF_BUILD_FUZZERS=ON -DMOTIF_BUILD_TOOLS=OFF -DMOTIF_BUILD_EXAMPLES=OFF > /dev/null
cmake --build "$build" -j "${JOBS:-2}" --target "${targets[@]/%/_fuzz}"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
summary=$build/fuzz_summary.txt
: > "$summary"
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/${t}_fuzz
  corpus=tests/fuzz/corpus/$t
  # New inputs go to a scratch folder first; only those that add coverage are merged back.
  fresh=$build/fuzz_new/$t
  rm -rf "$fresh" && mkdir -p "$fresh" "$corpus"
  log=$build/fuzz_$t.log
  "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$build/crash-$t-" "$fresh" "$corpus" > "$log" 2>&1 || {
    echo "$t: fuzzer failed, see $log" >&2
    tail -n 40 "$log" >&2
    exit 1
  }
  before=$(ls "$corpus" | wc -l)
  "$bin" -merge=1 "$corpus" "$fresh" > "$build/fuzz_${t}_merge.log" 2>&1
  after=$(ls "$corpus" | wc -l)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  line="$t: ${execs:-?} executions in ${seconds} s (${rate:-?}/s), corpus $before -> $after files"
  echo "$line" | tee -a "$summary"
done
