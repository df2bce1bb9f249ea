#!/usr/bin/env python3
"""ctest driver for the big-mesh benchmark at a CI size: pbvr-make-mesh writes
a 48,000-tet .pvtu in 4 pieces, big_mesh_bench.py samples it under pvbatch
and edits the transfer function twice, and the CSV is checked: the mesh is
converted once and reused after each edit, the edit back gives the first
count again, the narrow TF makes far fewer particles, and the counts equal
pbvr-bench's on the pieces merged into one .vtu (cell keys come from the
points, so the points the pieces share twice change nothing). Then
big_mesh_chart.py draws the rows.

  check_big_mesh.py MAKE_MESH PVBATCH PLUGIN BENCH SOURCE_DIR
"""
import csv
import io
import json
import os
import subprocess
import sys
import tempfile

make_mesh, pvbatch, plugin, bench, source = sys.argv[1:6]
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


tmp = tempfile.mkdtemp()
pvtu = os.path.join(tmp, "m.pvtu")
subprocess.run([make_mesh, pvtu, "20", "4"], check=True)
check(all(os.path.exists(os.path.join(tmp, "m_%d.vtu" % p)) for p in range(4)), "4 pieces written")
out = subprocess.run([pvbatch, os.path.join(source, "big_mesh_bench.py"), plugin, pvtu, "--threads", "2",
                      "--repeat", "16", "--resolution", "128"],
                     check=True, capture_output=True, text=True).stdout
rows = list(csv.DictReader(io.StringIO(out[out.index("mesh,cells"):])))
print(out)
check([r["tf"] for r in rows] == ["everywhere", "narrow", "everywhere"], "three executions, two TF edits")
check(all(int(r["cells"]) == 48000 for r in rows), "the reader gives the 48,000 tets")
check([int(r["reused"]) for r in rows] == [0, 1, 1], "converted once, reused after each edit")
check(float(rows[1]["convert_s"]) < 0.5 * float(rows[0]["convert_s"]) + 1e-3,
      "a reused mesh costs no conversion (%s s against %s s)" % (rows[1]["convert_s"], rows[0]["convert_s"]))
n = [int(r["particles"]) for r in rows]
check(n[0] == n[2] and 0 < n[1] < n[0] / 5, "the edit back gives the first count (%s)" % n)
check(all(float(r["rss_mb"]) > 0 for r in rows), "peak memory reported")

# The same counts as the core on the merged mesh with the same TF.
total = {}
for tf, points in (("everywhere", [0.0, 0.02, 0.5, 0.0, 1.0, 0.2, 0.5, 0.0]),
                   ("narrow", [0.0, 0.0, 0.5, 0.0, 0.495, 0.0, 0.5, 0.0, 0.5, 0.5, 0.5, 0.0,
                               0.505, 0.0, 0.5, 0.0, 1.0, 0.0, 0.5, 0.0])):
    preset = os.path.join(tmp, tf + ".json")
    json.dump([{"Name": tf, "Points": points, "RGBPoints": [0, 1, 1, 1, 1, 1, 1, 1]}], open(preset, "w"))
    whole = os.path.join(tmp, "whole.vtu")
    if not os.path.exists(whole):
        from_pvtu = ("from paraview.simple import *\n"
                     "r = XMLPartitionedUnstructuredGridReader(FileName=[%r])\n"
                     "SaveData(%r, proxy=MergeBlocks(Input=r))\n" % (pvtu, whole))
        script = os.path.join(tmp, "merge.py")
        open(script, "w").write(from_pvtu)
        subprocess.run([pvbatch, script], check=True, capture_output=True)
    # The scene's diagonal is the whole mesh's: [-1, 1]^3.
    csv_out = subprocess.run([bench, "--input", whole, "--array", "scalar", "--tf", preset, "--method", "exact",
                              "--repeat", "16", "--resolution", "128", "--unit-distance", "0.03",
                              "--reference", "exact"], check=True, capture_output=True, text=True).stdout
    total[tf] = int(list(csv.DictReader(io.StringIO(csv_out)))[0]["particles"])
check(total["everywhere"] == n[0] and total["narrow"] == n[1],
      "the filter's counts are the core's on the merged mesh (%s)" % total)

chart = os.path.join(tmp, "chart.png")
csv_path = os.path.join(tmp, "rows.csv")
open(csv_path, "w").write(out[out.index("mesh,cells"):])
drawn = subprocess.run(["/usr/bin/python3", os.path.join(source, "big_mesh_chart.py"), chart, csv_path],
                       capture_output=True, text=True)
if "No module named" in drawn.stderr:
    print("skip the chart: " + drawn.stderr.strip().splitlines()[-1])
else:
    check(drawn.returncode == 0 and os.path.getsize(chart) > 10000, "the chart is drawn")
print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
