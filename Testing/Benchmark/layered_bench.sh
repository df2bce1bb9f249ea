#!/usr/bin/env bash
# LAYERED against its paper's mode and EXACT on the cases of docs/layered.md,
# in one invocation (this machine's speed drifts between runs):
#   bash Testing/Benchmark/layered_bench.sh [TRIALS] > layered.csv
#   python3 Testing/Benchmark/pbvr_bench_chart.py table layered.csv
# Cases: the 1.43 M synthetic tets with the 1 %-wide peak (R = 144, 2
# threads); SPX with N = 100,000 (2 threads); the KVS comparison (6,000 tets
# of a distance field, a tent TF on [0.3, 0.7], N = 800,000, R = 1, one
# thread); a distance field whose data reach beyond a TF with a non-zero end
# (count only, against the reference quadrature); Blunt Fin with its smooth
# ramp (R = 144, 2 threads), where Layered pays most for its independence.
set -euo pipefail
cd "$(dirname "$0")/../.."
bench=build/Testing/Benchmark/pbvr-bench
[ -x "$bench" ] || bench=build/bin/pbvr-bench
tf=Testing/Benchmark/tf
trials=${1:-3}
data=../shared/data
$bench --synthetic 62 --method exact,layered,layered-paper --threads 2 --trials "$trials" --reference exact
if [ -f "$data/spx.vtu" ]; then
  $bench --no-header --input "$data/spx.vtu" --array density --method exact,layered,layered-paper \
    --pregen 100000 --threads 2 --trials "$trials"
else
  echo "layered_bench: $data/spx.vtu is absent: the SPX rows are skipped" >&2
fi
$bench --no-header --synthetic 10 --field distance --tf "$tf/tent-0.3-0.7.json" \
  --method layered,layered-paper --pregen 800000 --repeat 1 --threads 1 --trials "$trials"
$bench --no-header --synthetic 40 --field distance --tf "$tf/narrow-0.5-1.0.json" \
  --method exact,layered,layered-paper --pregen 100000 --threads 2 --trials "$trials" --count-only
if [ -f "$data/bluntfin_tets.vtu" ]; then
  $bench --no-header --input "$data/bluntfin_tets.vtu" --array Density --tf "$tf/bluntfin-smooth.json" \
    --method exact,layered,layered-paper --threads 2 --trials "$trials" --reference exact
fi
