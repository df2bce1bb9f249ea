"""The view-sampling benchmark runs, on a small mesh the project makes.

  python3 check_view_sampling.py MAKE_MESH PVBATCH PLUGIN BENCH_DIR OUT_DIR

Makes a 10,368-tet Marschner-Lobb mesh (pbvr-make-mesh), runs
view_sampling_bench.py on it once at 128 x 128 (an opacity ramp to 0.1)
and checks its CSV: every
case is there; zoomed 4 times, the view-sampled particles measure at most
1.5 pixels and the whole grid's at least 3; the brightness of the zoomed
region is within 3 % of the unzoomed picture's at zooms 2 and 4; the views
of one eighth leave cells out.
"""
import csv
import io
import os
import subprocess
import sys

make_mesh, pvbatch, plugin, bench_dir, out = sys.argv[1:6]
mesh = os.path.join(out, "view-bench.pvtu")
subprocess.run([make_mesh, mesh, "12", "1"], check=True, capture_output=True)
run = subprocess.run([pvbatch, os.path.join(bench_dir, "view_sampling_bench.py"), plugin, mesh, "scalar",
                      "--runs", "1", "--size", "128", "--opacity-scale", "0.1"], capture_output=True, text=True, timeout=600)
lines = [l for l in run.stdout.splitlines() if l.startswith(("case,", "view", "whole", "bright", "eighth"))]
print("\n".join(lines))
if run.returncode != 0:
    print(run.stdout[-2000:], run.stderr[-2000:])
    sys.exit("FAIL: view_sampling_bench.py exited %d" % run.returncode)
rows = {(r["case"], r["zoom"]): r for r in csv.DictReader(io.StringIO("\n".join(lines)))}
failures = []
want = [(c, z) for c in ("view_sampled", "whole_grid", "brightness") for z in ("1", "2", "4")] + \
       [("view_sampled_again", "1"), ("whole_grid_again", "1")] + \
       [("eighth_margin_%s" % m, str(i)) for m in ("0.25", "0") for i in range(5)]
missing = [k for k in want if k not in rows]
if missing:
    failures.append("missing rows %s" % missing)
else:
    v, w = rows[("view_sampled", "4")], rows[("whole_grid", "4")]
    if not 0.7 <= float(v["side_min_px"]) <= float(v["side_max_px"]) <= 1.5:
        failures.append("zoomed 4, sampled for the view: particles %s to %s pixels" % (v["side_min_px"], v["side_max_px"]))
    if not float(w["side_max_px"]) >= 3.0:
        failures.append("zoomed 4, whole grid: particles up to %s pixels" % w["side_max_px"])
    for z in ("2", "4"):
        ratio = float(rows[("brightness", z)]["brightness_ratio"])
        if not abs(ratio - 1) <= 0.03:
            failures.append("zoom %s: brightness ratio %.4f" % (z, ratio))
    if not all(float(rows[("eighth_margin_0", str(i))]["cells_sampled"]) < 1.0 for i in range(5)):
        failures.append("a view of one eighth sampled every cell")
print("FAIL: " + "; ".join(failures) if failures else "PBVR_VIEW_BENCH_OK")
sys.exit(1 if failures else 0)
