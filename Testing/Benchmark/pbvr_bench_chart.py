#!/usr/bin/env python3
"""Charts from pbvr-bench CSV.

  pbvr_bench_chart.py single-tet FIG2.csv OUT.png
      The paper's figure 2 on one tetrahedron: RMS relative count error
      against N (LAYERED, pre-generated particles) and K (MONTECARLO, points),
      with fitted E = c N^p, and error against integration time.
  pbvr_bench_chart.py datasets DATA.csv OUT.png
      Relative count error against sampling time for every method, one
      panel per dataset.
  pbvr_bench_chart.py table DATA.csv
      A Markdown table of the rows (median seconds over repeated rows).
"""
import csv
import math
import sys
from collections import defaultdict


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fit_power(ns, es):
    """Least squares of log E = log c + p log N; returns (c, p)."""
    xs = [math.log(n) for n in ns]
    ys = [math.log(e) for e in es]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    p = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
    return math.exp(my - p * mx), p


def rms_by_size(rows):
    """{method: [(N, rms relative error, mean seconds)]}, N = pregen or samples."""
    groups = defaultdict(list)
    for r in rows:
        n = int(r["pregen"]) if r["method"] == "layered" else int(r["samples"])
        groups[(r["method"], n)].append((float(r["rel_error"]), float(r["seconds"])))
    out = defaultdict(list)
    for (method, n), v in sorted(groups.items()):
        rms = math.sqrt(sum(e * e for e, _ in v) / len(v))
        out[method].append((n, rms, sum(t for _, t in v) / len(v)))
    return out


def single_tet(csv_path, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = rms_by_size(read(csv_path))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
    labels = {"layered": "layered (N pre-generated)", "montecarlo": "Monte Carlo (K points)"}
    for method, style in (("layered", "o-"), ("montecarlo", "s-")):
        if method not in data:
            continue
        ns = [n for n, _, _ in data[method]]
        es = [e for _, e, _ in data[method]]
        ts = [t for _, _, t in data[method]]
        c, p = fit_power(ns, es)
        ax1.loglog(ns, es, style, label="%s: E = %.3g N^%.3f" % (labels[method], c, p))
        ax1.loglog(ns, [c * n ** p for n in ns], "k:", linewidth=0.8)
        ax2.loglog(ts, es, style, label=labels[method])
        print("%s: E = %.4g N^%.4f" % (method, c, p))
    ax1.set_xlabel("N (layered) or K (Monte Carlo)")
    ax1.set_ylabel("RMS relative count error")
    ax1.set_title("(a) error against N, one tetrahedron")
    ax1.legend(fontsize=8)
    ax1.grid(True, which="both", alpha=0.3)
    ax2.set_xlabel("integration time per estimate [s]")
    ax2.set_ylabel("RMS relative count error")
    ax2.set_title("(b) error against time")
    ax2.legend(fontsize=8)
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def datasets(csv_path, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = read(csv_path)
    names = []
    for r in rows:
        if r["dataset"] not in names:
            names.append(r["dataset"])
    fig, axes = plt.subplots(1, len(names), figsize=(5.5 * len(names), 4.5), squeeze=False)
    markers = {"exact": "*", "layered": "o", "previous": "s", "metropolis": "^", "montecarlo": "D"}
    floor = 1e-17  # an error of exactly 0 is drawn here (log axes)
    for ax, name in zip(axes[0], names):
        by_method = defaultdict(list)
        for r in rows:
            if r["dataset"] == name:
                by_method[r["method"]].append(r)
        for method, rs in by_method.items():
            ts = [float(r["seconds"]) for r in rs]
            es = [max(float(r["rel_error"]), floor) for r in rs]
            ax.loglog(ts, es, markers.get(method, "x"), markersize=8, label=method, linestyle="-")
            for r, t, e in zip(rs, ts, es):
                tag = r["pregen"] if method == "layered" else (r["samples"] if method == "montecarlo" else "")
                if tag:
                    ax.annotate(tag, (t, e), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_title("%s (%s cells)" % (name, rs[0]["cells"]))
        ax.set_xlabel("sampling time [s], %s threads" % rs[0]["threads"])
        ax.set_ylabel("relative count error against the reference quadrature")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)


def table(csv_path):
    rows = read(csv_path)
    groups = defaultdict(list)
    order = []
    for r in rows:
        key = (r["dataset"], r["cells"], r["method"], r["pregen"], r["samples"], r["threads"])
        if key not in groups:
            order.append(key)
        groups[key].append(r)
    print("| dataset | cells | method | N | K | threads | seconds | pre-gen s | particles | estimate | exact | rel. error |")
    print("|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for key in order:
        rs = groups[key]
        secs = sorted(float(r["seconds"]) for r in rs)
        med = secs[len(secs) // 2]
        r = rs[0]
        print("| %s | %s | %s | %s | %s | %s | %.3g | %.3g | %s | %.6g | %.6g | %.2e |" % (
            r["dataset"], r["cells"], r["method"], r["pregen"] if r["method"].startswith("layered") else "",
            r["samples"] if r["method"] == "montecarlo" else "", r["threads"], med,
            float(r["pregen_seconds"]), r["particles"], float(r["estimate"]), float(r["exact"]),
            float(r["rel_error"])))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "single-tet" and len(sys.argv) == 4:
        single_tet(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "datasets":
        datasets(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 3 and sys.argv[1] == "table":
        table(sys.argv[2])
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)
