"""Chart and table of pbvr-render-bench's CSV: image error against the ray
caster versus frame time, one panel per dataset, every renderer and every
sampling method (PBVR: one line through R = 1, 16, 64, 144). With several
CSV files (runs of the benchmark), frame times are their medians, and the
spread is printed.

  python3 pbvr_render_chart.py OUT.png BENCH.csv [BENCH2.csv ...]

Prints a Markdown table: median frame time, its range, the ratio to the ray
caster's median frame in the same runs, the RMSE and the particles.
"""
import csv
import statistics
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

COLOURS = {"projected-tetrahedra": "tab:blue", "zsweep": "tab:orange", "exact": "tab:green",
           "layered": "tab:red", "previous": "tab:purple", "metropolis": "tab:brown"}
out, files = sys.argv[1], sys.argv[2:]
runs = defaultdict(list)  # (dataset, renderer, method, R) -> rows
for f in files:
    for r in csv.DictReader(open(f)):
        runs[(r["dataset"], r["renderer"], r["method"], r["R"])].append(r)
rows = []
for key, rs in runs.items():
    times = [float(r["frame_s"]) for r in rs]
    rows.append(dict(dataset=key[0], renderer=key[1], method=key[2], R=key[3],
                     frame=statistics.median(times), lo=min(times), hi=max(times),
                     rmse=statistics.median(float(r["rmse"]) for r in rs), particles=rs[0]["particles"]))
datasets = list(dict.fromkeys(r["dataset"] for r in rows))
ray = {r["dataset"]: r["frame"] for r in rows if r["renderer"] == "raycast"}

fig, axes = plt.subplots(1, len(datasets), figsize=(5 * len(datasets), 4), squeeze=False)
for ax, name in zip(axes[0], datasets):
    pbvr = defaultdict(list)
    for r in rows:
        if r["dataset"] != name:
            continue
        if r["renderer"] == "pbvr":
            pbvr[r["method"]].append(r)
        elif r["renderer"] == "raycast":
            ax.axvline(r["frame"], color="grey", linestyle="--", label="ray caster's frame (the reference)")
        else:
            ax.plot([r["frame"]], [r["rmse"]], "s", markersize=8, color=COLOURS[r["renderer"]],
                    label=r["renderer"])
    for method, pts in pbvr.items():
        pts.sort(key=lambda r: int(r["R"]))
        ax.plot([p["frame"] for p in pts], [p["rmse"] for p in pts], "o-", color=COLOURS[method],
                label="PBVR " + method)
        for p in pts:
            ax.annotate("R=" + p["R"], (p["frame"], p["rmse"]), fontsize=6, xytext=(3, 3),
                        textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("frame time (s), 512 x 512, llvmpipe")
    ax.set_ylabel("RMSE against the ray caster")
    ax.set_title(name)
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(out, dpi=90)

print("| dataset | renderer | R | particles | frame s (median, range over %d runs) | / ray caster | RMSE |"
      % len(files))
print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
for r in rows:
    who = r["renderer"] if r["renderer"] != "pbvr" else "PBVR " + r["method"]
    print("| %s | %s | %s | %s | %.3f (%.3f to %.3f) | %.2f | %.4f |"
          % (r["dataset"], who, r["R"], r["particles"], r["frame"], r["lo"], r["hi"],
             r["frame"] / ray[r["dataset"]], r["rmse"]))
