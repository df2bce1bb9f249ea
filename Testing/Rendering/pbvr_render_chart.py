"""Chart of pbvr-render-bench's CSV: image error against the ray caster
versus frame time, one panel per dataset, every renderer and every sampling
method (PBVR: one line through R = 1, 16, 64, 144).

  python3 pbvr_render_chart.py BENCH.csv OUT.png
"""
import csv
import sys
from collections import defaultdict

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
COLOURS = {"projected-tetrahedra": "tab:blue", "zsweep": "tab:orange", "exact": "tab:green",
           "layered": "tab:red", "previous": "tab:purple", "metropolis": "tab:brown"}
datasets = list(dict.fromkeys(r["dataset"] for r in rows))
fig, axes = plt.subplots(1, len(datasets), figsize=(5 * len(datasets), 4), squeeze=False)
for ax, name in zip(axes[0], datasets):
    pbvr = defaultdict(list)
    for r in rows:
        if r["dataset"] != name:
            continue
        t, e = float(r["frame_s"]), float(r["rmse"])
        if r["renderer"] == "pbvr":
            pbvr[r["method"]].append((t, e, r["R"]))
        elif r["renderer"] != "raycast":
            ax.plot([t], [e], "s", markersize=8, color=COLOURS[r["renderer"]], label=r["renderer"])
        else:
            ax.axvline(t, color="grey", linestyle="--", label="raycast frame time (reference)")
    for method, pts in pbvr.items():
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=COLOURS[method],
                label="PBVR " + method)
        for t, e, R in pts:
            ax.annotate("R=" + R, (t, e), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("frame time (s), llvmpipe")
    ax.set_ylabel("RMSE against the ray caster")
    ax.set_title(name)
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=90)
print("wrote", sys.argv[2])
