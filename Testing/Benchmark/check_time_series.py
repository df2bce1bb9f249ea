"""The time-series benchmark runs, on a series the project makes.

  python3 check_time_series.py PVBATCH PLUGIN BENCH_DIR OUT_DIR SERIES

Runs time_series_bench.py on make_meshes.py's peak-16-series.pvd (six steps)
and checks its CSV: both modes' first play sampled every step after the
first and took none from the kept steps; their second play sampled nothing
and took every step from the kept steps; the three still frames and the
six reads are there, with times above 0 (but the first play's first step,
shown before the play: setting its time draws nothing).
"""
import csv
import io
import subprocess
import sys

pvbatch, plugin, bench_dir, out, series = sys.argv[1:6]
run = subprocess.run([pvbatch, bench_dir + "/time_series_bench.py", plugin, out, "peak=%s:scalar" % series],
                     capture_output=True, text=True, timeout=600, cwd=bench_dir)
lines = [l for l in run.stdout.splitlines() if l.startswith(("case,", "peak,"))]
print("\n".join(lines))
if run.returncode != 0 or len(lines) < 2:
    print(run.stdout[-2000:], run.stderr[-2000:])
    sys.exit("FAIL: time_series_bench.py exited %d" % run.returncode)
rows = list(csv.DictReader(io.StringIO("\n".join(lines))))
failures = []
for mode in ("pbvr", "pvcache"):
    first = [r for r in rows if r["mode"] == mode and r["play"] == "1"]
    second = [r for r in rows if r["mode"] == mode and r["play"] == "2"]
    still = [r for r in rows if r["mode"] == mode and r["play"] == "still"]
    if not (len(first) == len(second) == 6 and len(still) == 3):
        failures.append("%s: %d, %d steps played, %d still frames" % (mode, len(first), len(second), len(still)))
        continue
    if not all(float(r["sampling_s"]) > 0 and r["from_cache"] == "0" for r in first[1:]):
        failures.append("%s: the first play did not sample each step" % mode)
    if not all(float(r["sampling_s"]) == 0 and r["from_cache"] == "1" for r in second):
        failures.append("%s: the second play sampled, or not from the kept steps" % mode)
    if not all(float(r["wall_s"]) > 0 for r in first[1:] + second + still):  # first[0]: shown already
        failures.append("%s: a time of 0" % mode)
if len([r for r in rows if r["mode"] == "read"]) != 6:
    failures.append("not six reads")
for f in failures:
    print("FAIL " + f)
if not failures:
    print("PBVR_TIME_SERIES_BENCH_OK")
