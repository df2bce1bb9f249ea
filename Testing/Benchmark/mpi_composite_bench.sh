#!/usr/bin/env bash
# Gathered against composited PBVR under MPI, one thread a rank: the
# Wavelet case (about 9.5 M particles) and a pbvr-make-mesh mesh, on 1 rank
# and on 2 ranks gathered, composited and automatic. CSV on stdout
# (mpi_composite_bench.py's columns).
#
#   Testing/Benchmark/mpi_composite_bench.sh MESH.pvtu [WAVELET_RUNS] [MESH_RUNS] [ROUNDS]
#
# ROUNDS (default 1) repeats the four runs of each case one after the other,
# so that the machine's drift falls on the 1-rank and 2-rank runs alike.
# MESH.pvtu: e.g. `build/bin/pbvr-make-mesh /tmp/m10.pvtu 119 4` (10.1 M tets).
# Needs a DISPLAY (Xvfb) and build/ (bash .ci/setup).
set -euo pipefail
cd "$(dirname "$0")/../.."
mesh=${1:?usage: mpi_composite_bench.sh MESH.pvtu [WAVELET_RUNS] [MESH_RUNS]}
wavelet_runs=${2:-5}
mesh_runs=${3:-3}
rounds=${4:-1}
plugin=build/lib/paraview-plugins/PBVR/PBVR.so
bench=Testing/Benchmark/mpi_composite_bench.py
export OMP_NUM_THREADS=1
header=""
for spec in "wavelet $wavelet_runs" "$mesh $mesh_runs"; do
  for run in $(for r in $(seq "$rounds"); do echo "1,Automatic 2,Gather 2,Composite 2,Automatic"; done); do
    run=${run/,/ }
    set -- $spec $run
    mpiexec -x OMP_NUM_THREADS --allow-run-as-root --oversubscribe -np "$3" pvbatch "$bench" "$plugin" \
      "$1" --runs "$2" --mode "$4" $header 2>/dev/null | grep -E "^(case|[a-z0-9_]+(\.pvtu)?,)"
    header=--no-header
  done
done
