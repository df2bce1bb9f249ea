#!/usr/bin/env bash
# Makes the README's benchmark charts and tables from a build in build/:
#   bash Testing/Benchmark/run_figures.sh [OUTDIR]     (default Testing/Benchmark/figures/)
# CSV goes to OUTDIR/*.csv (not committed), charts to OUTDIR/*.png.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-Testing/Benchmark/figures}
mkdir -p "$out"
bench=build/Testing/Benchmark/pbvr-bench
chart="/usr/bin/python3 Testing/Benchmark/pbvr_bench_chart.py"
data=../shared/data
sizes=1000,3000,10000,30000,100000,300000,1000000

# (a) The paper's figure 2: one tetrahedron, a sharp peak (0.2 % of the range).
$bench --tet --count-only --method layered,montecarlo --pregen $sizes --samples $sizes \
  --trials 40 --threads 1 --peak-width 0.002 > "$out/single_tet.csv"
$chart single-tet "$out/single_tet.csv" "$out/single_tet.png"

# (b) SPX and Blunt Fin, the default sharp peak (1 % of the range), 2 threads.
if [ -d "$data" ]; then
  : > "$out/datasets.csv"
  header=
  for spec in "spx.vtu density" "bluntfin_tets.vtu Density"; do
    set -- $spec
    $bench --input "$data/$1" --array "$2" $header --threads 2 \
      --method exact,layered,previous,metropolis,montecarlo \
      --pregen 10000,100000,1000000 --samples 8,64,512 >> "$out/datasets.csv"
    header=--no-header
  done
  $chart datasets "$out/datasets.csv" "$out/datasets.png"
  $chart table "$out/datasets.csv" > "$out/datasets.md"
else
  echo "run_figures: $data is absent: the dataset chart is skipped" >&2
fi

# Speed: EXACT at the paper's Aorta scale (1.43 M tets, about 18 M particles)
# on 1 and 2 threads, and LAYERED on SPX with N = 100,000; three trials each.
{
  $bench --synthetic 62 --peak-width 0.09 --method exact --threads 1,2 --trials 3
  [ -d "$data" ] && $bench --input "$data/spx.vtu" --no-header --method layered,exact,previous \
    --pregen 100000 --threads 1,2 --trials 3
} > "$out/speed.csv"
$chart table "$out/speed.csv" > "$out/speed.md"
cat "$out/speed.md"
