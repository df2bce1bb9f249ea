"""Charts opacity_edit_bench.py's CSV: for each mesh, the time of each step
(first picture, orbit frame, opacity edits, the 1 % peak) per label and
method, the range over runs as error bars, on a log scale, two meshes a row.

  /usr/bin/python3 opacity_edit_chart.py BENCH.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["step"] != "read"]
meshes = list(dict.fromkeys((r["mesh"], r["cells"]) for r in rows))
steps = ["first picture", "orbit 30", "edit", "edit to a 1% peak"]
cols = min(2, len(meshes))
rows_n = (len(meshes) + cols - 1) // cols
fig, axes = plt.subplots(rows_n, cols, figsize=(6.5 * cols, 4 * rows_n), squeeze=False)
for k, (mesh, cells) in enumerate(meshes):
    ax = axes[k // cols][k % cols]
    series = list(dict.fromkeys((r["label"], r["method"]) for r in rows if r["mesh"] == mesh))
    width = 0.8 / len(series)
    for j, (label, method) in enumerate(series):
        lo, hi, mid = [], [], []
        for step in steps:
            t = [float(r["seconds"]) for r in rows if r["mesh"] == mesh and r["label"] == label
                 and r["method"] == method and r["step"].startswith(step)
                 and (step != "edit" or r["step"][5:6].isdigit())]
            t = t or [float("nan")]
            lo.append(min(t))
            hi.append(max(t))
            mid.append(0.5 * (min(t) + max(t)))
        x = [i + (j - (len(series) - 1) / 2) * width for i in range(len(steps))]
        ax.bar(x, mid, width, yerr=[[m - a for m, a in zip(mid, lo)], [b - m for m, b in zip(mid, hi)]],
               label="%s (%s)" % (method, label), capsize=2)
    ax.set_xticks(range(len(steps)))
    ax.set_xticklabels(steps, fontsize=8)
    ax.set_yscale("log")
    ax.set_ylabel("seconds")
    ax.set_title("%s: %s tets" % (mesh, format(int(cells), ",")))
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
