"""Charts time_series_bench.py's CSV: for each case, each step's time from
setting the time to the picture (the first play's first step, already
shown, left out), in the first play and the second, PBVR's
kept steps (ParaView's cache off) beside ParaView's own cache, with the
step's reading alone and a still frame as lines.

  /usr/bin/python3 time_series_chart.py BENCH.csv OUT.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
cases = list(dict.fromkeys(r["case"] for r in rows))
fig, axes = plt.subplots(1, len(cases), figsize=(5 * len(cases), 3.8), squeeze=False)
for k, case in enumerate(cases):
    ax = axes[0][k]
    mine = [r for r in rows if r["case"] == case]
    for mode, label in (("pbvr", "PBVR's kept steps"), ("pvcache", "ParaView's cache")):
        for play, style in (("1", "o-"), ("2", "s--")):
            line = [r for r in mine if r["mode"] == mode and r["play"] == play
                    and not (play == "1" and r["step"] == "0")]  # already shown: no frame
            ax.plot([int(r["step"]) for r in line], [float(r["wall_s"]) for r in line], style,
                    label="%s, play %s" % (label, play))
    read = [float(r["wall_s"]) for r in mine if r["mode"] == "read"]
    still = [float(r["wall_s"]) for r in mine if r["play"] == "still" and r["mode"] == "pbvr"]
    if read:
        ax.axhline(sum(read) / len(read), color="grey", linestyle=":", label="reading a step")
    if still:
        ax.axhline(sorted(still)[len(still) // 2], color="black", linestyle="-.", label="a still frame (median)")
    ax.set_yscale("log")
    ax.set_title(case, fontsize=9)
    ax.set_xlabel("step")
    ax.set_ylabel("seconds a step")
    ax.grid(True, alpha=0.3)
    if k == 0:
        ax.legend(fontsize=7)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=90)
