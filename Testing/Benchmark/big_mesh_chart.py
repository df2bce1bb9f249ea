"""Chart of big_mesh_bench.py's CSV: sampling time and peak memory against
cells, one line per transfer function (first executions), with the fitted
exponent of time ~ cells^k and the fit of time = a cells + b particles.

    /usr/bin/python3 big_mesh_chart.py OUT.png RESULTS.csv [MORE.csv ...]

Prints the fits; needs matplotlib and numpy (Debian: python3-matplotlib)."""
import csv
import sys

import numpy as np


def main(out, paths):
    rows = [r for p in paths for r in csv.DictReader(open(p)) if r["run"] == "1" or r["tf"] != "everywhere"]
    rows = [r for r in rows if int(r["ranks"]) == 1]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, mem) = plt.subplots(1, 2, figsize=(11, 4.2))
    fits = []
    for tf, marker in (("everywhere", "o"), ("narrow", "s")):
        sel = sorted((r for r in rows if r["tf"] == tf), key=lambda r: int(r["cells"]))
        if len(sel) < 2:
            continue
        cells = np.array([float(r["cells"]) for r in sel])
        particles = np.array([float(r["particles"]) for r in sel])
        wall = np.array([float(r["wall_s"]) for r in sel])
        k, c = np.polyfit(np.log(cells), np.log(wall), 1)
        (a, b), *_ = np.linalg.lstsq(np.stack([cells, particles], 1), wall, rcond=None)
        model = a * cells + b * particles
        worst = np.max(np.abs(model - wall) / wall)
        fits.append("%s: time ~ cells^%.2f; time = %.3g s per M cells + %.3g s per M particles "
                    "(largest deviation %.0f %%)" % (tf, k, a * 1e6, b * 1e6, 100 * worst))
        label = "TF %s (%.0f M particles): cells^%.2f" % (tf, particles.mean() / 1e6, k)
        line, = ax.loglog(cells, wall, marker + "-", label=label)
        ax.loglog(cells, model, ":", color=line.get_color(),
                  label="%.3f s/M cells + %.3f s/M particles" % (a * 1e6, b * 1e6))
        rss = np.array([float(r["rss_mb"]) / 1024 for r in sel])
        m1, m0 = np.polyfit(cells, rss, 1)
        fits.append("%s: peak memory = %.2f GiB + %.1f bytes per cell" % (tf, m0, m1 * 2 ** 30))
        mem.plot(cells / 1e6, rss, marker + "-", label="TF %s: %.1f GiB + %.0f B/cell" % (tf, m0, m1 * 2 ** 30))
    read = sorted(((float(r["cells"]), float(r["read_s"])) for r in rows if r["tf"] == "everywhere"))
    if read:
        ax.loglog([c for c, _ in read], [t for _, t in read], "^--", color="grey", label="reading the .pvtu")
    ax.set_xlabel("tetrahedra")
    ax.set_ylabel("seconds (the filter's update, 2 threads)")
    ax.set_title("Sampling time, EXACT, P = 512, R = 144")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    mem.set_xlabel("million tetrahedra")
    mem.set_ylabel("peak resident memory, GiB")
    mem.set_title("Peak memory (mesh, index, particles)")
    mem.grid(True, alpha=0.3)
    mem.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print("\n".join(fits))


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
