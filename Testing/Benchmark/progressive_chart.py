"""Charts progressive_bench.py's CSV: for each case, the picture error
against PBVR's reference and against Bunyk's over the time since Show, PBVR's
progressive passes as a line, ParaView's Volume mappers as points.

  /usr/bin/python3 progressive_chart.py BENCH.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
cases = list(dict.fromkeys(r["case"] for r in rows))
fig, axes = plt.subplots(2, len(cases), figsize=(4.2 * len(cases), 6.4), squeeze=False)
for k, case in enumerate(cases):
    mine = [r for r in rows if r["case"] == case]
    for j, (column, title) in enumerate((("rmse_reference", "against PBVR's reference"),
                                         ("rmse_bunyk", "against Bunyk's ray cast"))):
        ax = axes[j][k]
        for suffix, label in (("", "PBVR progressive (by region)"), (" everywhere", "PBVR progressive, every pass everywhere")):
            line = [r for r in mine if r["method"] in ("PBVR first picture" + suffix, "PBVR progressive" + suffix)]
            if not line:
                continue
            ax.plot([float(r["seconds"]) for r in line], [float(r[column]) for r in line],
                    "o-" if not suffix else "o--", label=label)
            for r in line:
                ax.annotate(r["passes"], (float(r["seconds"]), float(r[column])), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
        for r in mine:
            if r["method"] in ("Bunyk ray cast", "Projected tetra", "Resample To Image", "PBVR R = 144 kept"):
                ax.plot(float(r["seconds"]), float(r[column]), "s", label=r["method"])
        ax.set_xscale("log")
        ax.set_title("%s: RMSE %s" % (case, title), fontsize=9)
        ax.set_xlabel("seconds since Show")
        ax.grid(True, alpha=0.3)
        if k == 0 and j == 0:
            ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=90)
