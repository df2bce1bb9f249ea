"""The MPI compositing benchmark runs, on a small mesh the project makes.

  python3 check_mpi_composite.py MAKE_MESH MPIEXEC PVBATCH PLUGIN BENCH_DIR OUT_DIR

Makes a 6,000-tet mesh in 2 pieces (pbvr-make-mesh), runs
mpi_composite_bench.py on it over 2 ranks, composited and gathered, one run
each, and checks its CSV: the particles are the same both ways, compositing
was chosen and a rank held fewer than all of them, gathering held all of
them on a rank.
"""
import csv
import io
import os
import subprocess
import sys

make_mesh, mpiexec, pvbatch, plugin, bench_dir, out = sys.argv[1:7]
mesh = os.path.join(out, "composite-bench.pvtu")
subprocess.run([make_mesh, mesh, "10", "2"], check=True, capture_output=True)
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
env["OMP_NUM_THREADS"] = "1"
rows = {}
for mode in ("Composite", "Gather"):
    run = subprocess.run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-x", "OMP_NUM_THREADS", "-np", "2",
                          pvbatch, os.path.join(bench_dir, "mpi_composite_bench.py"), plugin, mesh,
                          "--runs", "1", "--size", "128", "--repeat", "16", "--mode", mode],
                         capture_output=True, text=True, timeout=300, env=env)
    lines = [l for l in run.stdout.splitlines() if l.startswith(("case,", "composite-bench"))]
    print("\n".join(lines))
    if run.returncode != 0 or len(lines) != 2:
        print(run.stdout[-2000:], run.stderr[-2000:])
        sys.exit("FAIL: mpi_composite_bench.py --mode %s exited %d" % (mode, run.returncode))
    rows[mode] = next(csv.DictReader(io.StringIO("\n".join(lines))))
c, g = rows["Composite"], rows["Gather"]
failures = []
if not (int(c["particles"]) == int(g["particles"]) > 0):
    failures.append("particles %s composited, %s gathered" % (c["particles"], g["particles"]))
if c["chosen"] != "2" or not int(c["most_held"]) < int(c["particles"]):
    failures.append("composited: chose %s, a rank held %s of %s" % (c["chosen"], c["most_held"], c["particles"]))
if g["chosen"] != "1" or int(g["most_held"]) != int(g["particles"]):
    failures.append("gathered: chose %s, a rank held %s of %s" % (g["chosen"], g["most_held"], g["particles"]))
print("FAIL " + "; ".join(failures) if failures else "PBVR_MPI_COMPOSITE_BENCH_OK")
sys.exit(1 if failures else 0)
