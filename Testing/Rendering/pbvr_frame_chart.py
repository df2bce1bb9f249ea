"""Chart, table and cost model of pbvr-frame-bench's CSV.

  python3 pbvr_frame_chart.py OUT.png BENCH.csv [BENCH2.csv ...]

The chart: still-frame time against the particle count (log-log), one panel
per image size, a line per path and R. With several CSV files (runs of the
benchmark), a point is the median of the runs.

Prints Markdown: the table of medians (and ranges) with the CPU path's
speed-up over the OpenGL path measured in the same runs, and for each path
and size the least-squares fit

  still_s = a * particles + b * R + c

(a: the cost of a particle, b: the cost of a pass, c: the frame's fixed
cost, 0 where the fit would make it negative) over the uniform scene's
rows.
"""
import csv
import statistics
import sys
from collections import defaultdict

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

out, files = sys.argv[1], sys.argv[2:]
runs = defaultdict(list)  # (scene, particles, R, size, path) -> rows
renderer = set()
for f in files:
    for r in csv.DictReader(open(f)):
        runs[(r["scene"], int(r["particles"]), int(r["R"]), int(r["size"]), r["path"])].append(r)
        renderer.add(r["renderer"])
rows = []
for key, rs in sorted(runs.items()):
    still = [float(r["still_s"]) for r in rs]
    first = [float(r["first_s"]) for r in rs]
    rows.append(dict(scene=key[0], particles=key[1], R=key[2], size=key[3], path=key[4],
                     still=statistics.median(still), lo=min(still), hi=max(still),
                     first=statistics.median(first), runs=len(rs)))

print("Renderer: %s; %d run(s).\n" % (", ".join(sorted(renderer)), len(files)))
print("| scene | particles | R | size | path | still frame s (range) | first frame s | CPU speed-up |")
print("| --- | ---: | ---: | ---: | --- | ---: | ---: | ---: |")
index = {(r["scene"], r["particles"], r["R"], r["size"], r["path"]): r for r in rows}
for r in rows:
    other = index.get((r["scene"], r["particles"], r["R"], r["size"], "OpenGL"))
    ratio = "%.1f" % (other["still"] / r["still"]) if r["path"] == "CPU" and other else ""
    print("| %s | %s | %d | %d | %s | %.3f (%.3f to %.3f) | %.3f | %s |"
          % (r["scene"], format(r["particles"], ","), r["R"], r["size"], r["path"], r["still"],
             r["lo"], r["hi"], r["first"], ratio))

print("\n| path | size | a: ns a particle | b: ms a pass | c: ms a frame | rows |")
print("| --- | ---: | ---: | ---: | ---: | ---: |")
for path in ("OpenGL", "CPU"):
    for size in sorted({r["size"] for r in rows}):
        fit = [r for r in rows if r["scene"] == "uniform" and r["path"] == path and r["size"] == size]
        if len(fit) < 3:
            continue
        A = np.array([[r["particles"], r["R"], 1.0] for r in fit])
        t = np.array([r["still"] for r in fit])
        (a, b, c), *_ = np.linalg.lstsq(A, t, rcond=None)
        if c < 0:  # no negative fixed cost: fit a and b alone
            (a, b), *_ = np.linalg.lstsq(A[:, :2], t, rcond=None)
            c = 0.0
        print("| %s | %d | %.1f | %.3f | %.1f | %d |" % (path, size, a * 1e9, b * 1e3, c * 1e3, len(fit)))

sizes = sorted({r["size"] for r in rows})
fig, axes = plt.subplots(1, len(sizes), figsize=(5.5 * len(sizes), 4.2), squeeze=False)
for ax, size in zip(axes[0], sizes):
    lines = defaultdict(list)
    for r in rows:
        if r["scene"] == "uniform" and r["size"] == size:
            lines[(r["path"], r["R"])].append(r)
    for (path, R), rs in sorted(lines.items()):
        rs.sort(key=lambda r: r["particles"])
        ax.errorbar([r["particles"] for r in rs], [r["still"] for r in rs],
                    yerr=[[r["still"] - r["lo"] for r in rs], [r["hi"] - r["still"] for r in rs]],
                    marker="o" if path == "CPU" else "s", linestyle="-" if path == "CPU" else "--",
                    label="%s, R = %d" % (path, R))
    for r in rows:
        if r["scene"] == "mainjob" and r["size"] == size:
            ax.plot(r["particles"], r["still"], "k*" if r["path"] == "CPU" else "kx", markersize=10,
                    label="main job, %s" % r["path"])
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("particles")
    ax.set_ylabel("still frame (s)")
    ax.set_title("%d x %d" % (size, size))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out, dpi=110)
print("\nwrote %s" % out)
