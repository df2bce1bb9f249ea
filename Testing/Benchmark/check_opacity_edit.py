"""The opacity-edit benchmark runs, on a small mesh the project makes, and
its chart is drawn.

  python3 check_opacity_edit.py MAKE_MESH PVBATCH PLUGIN BENCH_DIR OUT_DIR

Makes a 10,368-tet Marschner-Lobb mesh (pbvr-make-mesh), runs
opacity_edit_bench.py on it with PBVR and two edits, and checks its CSV:
every step is there once with a time above 0, the kept set has particles
and an R of at least 1, the memory is above 0; then opacity_edit_chart.py
draws the CSV into a PNG.
"""
import csv
import io
import os
import subprocess
import sys

make_mesh, pvbatch, plugin, bench_dir, out = sys.argv[1:6]
os.makedirs(out, exist_ok=True)
mesh = os.path.join(out, "edit-bench.pvtu")
subprocess.run([make_mesh, mesh, "12", "1"], check=True, capture_output=True)
run = subprocess.run([pvbatch, os.path.join(bench_dir, "opacity_edit_bench.py"), plugin, "check", mesh, "PBVR", "2"],
                     capture_output=True, text=True, timeout=600)
lines = [l for l in run.stdout.splitlines() if l.startswith(("label,", "check,"))]
print("\n".join(lines))
if run.returncode != 0:
    print(run.stdout[-2000:], run.stderr[-2000:])
    sys.exit("FAIL: opacity_edit_bench.py exited %d" % run.returncode)
rows = list(csv.DictReader(io.StringIO("\n".join(lines))))
failures = []
steps = [r["step"] for r in rows]
want = ["read", "first picture", "orbit 30", "edit 1", "edit 2", "edit to a 1% peak"]
if steps != want:
    failures.append("steps %s, not %s" % (steps, want))
for r in rows:
    if not float(r["seconds"]) > 0.0:
        failures.append("%s: %s s" % (r["step"], r["seconds"]))
    if r["cells"] != "10368" or not int(r["particles"]) > 0 or not int(r["R"]) >= 1 or not float(r["rss_mb"]) > 0:
        failures.append("%s: cells %s, particles %s, R %s, memory %s" % (r["step"], r["cells"], r["particles"],
                                                                          r["R"], r["rss_mb"]))
csv_path, png = os.path.join(out, "edit-bench.csv"), os.path.join(out, "edit-bench.png")
with open(csv_path, "w") as f:
    f.write("\n".join(lines) + "\n")
chart = subprocess.run(["/usr/bin/python3", os.path.join(bench_dir, "opacity_edit_chart.py"), csv_path, png],
                       capture_output=True, text=True)
if chart.returncode != 0 or not os.path.getsize(png) > 1000:
    failures.append("the chart: %s" % chart.stderr[-500:])
for f in failures:
    print("FAIL: " + f)
if failures:
    sys.exit(1)
print("PBVR_OPACITY_EDIT_BENCH_OK")
