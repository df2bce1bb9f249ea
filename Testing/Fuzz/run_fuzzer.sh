#!/bin/bash
# Builds the core's fuzz target with clang's libFuzzer, AddressSanitizer and
# UBSan, and runs it: bash Testing/Fuzz/run_fuzzer.sh [SECONDS] [JOBS]
# (default 1800 s, 1 job, in libFuzzer's fork mode). Findings (crash-*, leak-*, timeout-*) land in
# build-fuzz/findings; copy each into Testing/Fuzz/regressions/ once fixed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out="$root/build-fuzz"
seconds=${1:-1800}
jobs=${2:-1}
mkdir -p "$out/corpus" "$out/findings"
core=("$root"/Filters/Core/*.c)
clang -O1 -g -fopenmp -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root/Filters/Core" "$here/pbvr_fuzz.c" "${core[@]}" -lm -o "$out/pbvr_fuzz"
cp -n "$here"/regressions/* "$out/corpus/" 2>/dev/null || true
cd "$out/findings"
# Fork mode: a finding is saved and the campaign goes on.
"$out/pbvr_fuzz" -fork="$jobs" -ignore_crashes=1 -max_total_time="$seconds" -max_len=512 \
  -timeout=20 -rss_limit_mb=4096 -print_final_stats=1 "$out/corpus"
