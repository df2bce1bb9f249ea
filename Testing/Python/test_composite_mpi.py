"""A partitioned dataset collection over MPI ranks gives the 1-rank picture.

  pvpython test_composite_mpi.py PLUGIN MPIEXEC PVBATCH OUT_DIR FILE.vtpc ARRAY

FILE.vtpc is make_meshes.py's peak-16.vtpc (2 partitioned datasets of 2
partitions), which ParaView's reader spreads over the ranks. mpi_render.py
shows it under `mpiexec -np N pvbatch` (FXAA off, which smooths the
composited picture of several ranks and not one rank's: test_mpi.py) with
the PBVR representation on the collection itself ("grid": each rank samples
its partitions) and through the PBVR filter (the filter's output is a
collection of particles): on 2 ranks, composited and gathered, each picture
is the 1-rank picture pixel for pixel, with the 1-rank particles in all,
and composited no rank held them all (each held partitions of its own).
Exits 77 (skip) when the file is missing.
"""
import os
import sys

import numpy as np
from pbvr_mpi_render import mpi_render, picture

plugin, mpiexec, pvbatch, out, path, array = sys.argv[1:7]
if not os.path.exists(path):
    print("SKIP: %s absent" % path)
    sys.exit(77)
os.makedirs(out, exist_ok=True)
failures = []


def image(png):
    return picture(png).astype(float) / 255


pngs, stats = {}, {}
runs = ((1, "grid-nofxaa-stats"), (2, "grid-nofxaa-composite-stats"), (2, "grid-nofxaa-gather-stats"),
        (1, "nofxaa-stats"), (2, "nofxaa-composite-stats"))
for n, modes in runs:
    png = os.path.join(out, "composite-np%d-%s.png" % (n, modes))
    stdout = mpi_render(mpiexec, pvbatch, plugin, path, array, n, png, modes)
    if stdout is None:
        failures.append("%d ranks, %s: rendering failed" % (n, modes))
        continue
    pngs[(n, modes)] = image(png)
    for line in stdout.splitlines():
        if line.startswith("stats "):
            f = line.split()
            stats[(n, modes)] = dict(zip(f[1:10:2], map(int, f[2:11:2])))
    print("%d ranks, %s: %s" % (n, modes, stats.get((n, modes))))
for one, others in (("grid-nofxaa-stats", ("grid-nofxaa-composite-stats", "grid-nofxaa-gather-stats")),
                    ("nofxaa-stats", ("nofxaa-composite-stats",))):
    ref, ref_stats = pngs.get((1, one)), stats.get((1, one), {})
    if ref is None or not ref_stats.get("particles") or (ref.max(axis=1) > 0).mean() < 0.05:
        failures.append("1 rank, %s: no picture" % one)
        continue
    for modes in others:
        st = stats.get((2, modes), {})
        same = (2, modes) in pngs and np.array_equal(ref, pngs[(2, modes)])
        print("2 ranks, %s: %s the 1-rank picture, %s of %d particles, most on a rank %s"
              % (modes, "identical to" if same else "DIFFERENT from", st.get("particles"),
                 ref_stats["particles"], st.get("most_held")))
        if not same or st.get("particles") != ref_stats["particles"]:
            failures.append("2 ranks, %s: not the 1-rank picture or particles" % modes)
        if "composite" in modes and not 0 < st.get("most_held", 0) < ref_stats["particles"]:
            failures.append("2 ranks, %s: a rank held %s of %d particles" % (modes, st.get("most_held"), ref_stats["particles"]))
print("FAIL " + "; ".join(failures) if failures else "PBVR_COMPOSITE_MPI_OK")
sys.exit(1 if failures else 0)
