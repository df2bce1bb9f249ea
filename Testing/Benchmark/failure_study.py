#!/usr/bin/env python3
"""Where each sampler breaks: the count error and the time of every method
on the cases of issue 6, run through pbvr-bench (the counting pass, R = 144,
P = 512, against the independent quadrature of Testing/Reference).

    /usr/bin/python3 failure_study.py PBVR_BENCH OUT_DIR

Writes OUT_DIR/failure_study.csv (every row: case, parameter, method,
rel_error, seconds, estimate, exact), OUT_DIR/failure_study.md (the table:
relative count error per case and method), and, where matplotlib is
present, OUT_DIR/failure_spike.png and OUT_DIR/failure_thin.png (error
against the spike's width and against a cell's scalar range)."""
import csv
import io
import json
import os
import subprocess
import sys

METHODS = [  # (label, pbvr-bench arguments)
    ("EXACT", ["--method", "exact"]),
    ("LAYERED N=1e3", ["--method", "layered", "--pregen", "1000"]),
    ("LAYERED N=1e5", ["--method", "layered", "--pregen", "100000"]),
    ("LAYERED N=1e5 δ=1e-6", ["--method", "layered", "--pregen", "100000", "--delta", "1e-6"]),
    ("LAYERED N=1e5 δ=0", ["--method", "layered", "--pregen", "100000", "--delta", "0"]),
    ("LAYERED (paper) N=1e5", ["--method", "layered-paper", "--pregen", "100000"]),
    ("PREVIOUS", ["--method", "previous"]),
    ("METROPOLIS", ["--method", "metropolis"]),
    ("Monte Carlo K=64", ["--method", "montecarlo", "--samples", "64"]),
]
UNIT_TET = [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]
FIG2_VALUES = [0.0, 0.35, 0.8, 1.0]


def tf_file(out, name, points):
    """A ParaView preset: Points is x, alpha, midpoint 0.5, sharpness 0."""
    flat = []
    for x, a in points:
        flat += [x, a, 0.5, 0.0]
    path = os.path.join(out, "tf-%s.json" % name)
    json.dump([{"Name": name, "Points": flat, "RGBPoints": [points[0][0], 1, 1, 1, points[-1][0], 1, 1, 1]}],
              open(path, "w"))
    return path


def run(bench, args, trials=3):
    """The median over trials (seeds 1..trials) of rel_error and seconds."""
    text = subprocess.run([bench, "--count-only", "--trials", str(trials), "--threads", "1",
                           "--reference", "quadrature", *args], capture_output=True, text=True)
    if text.returncode != 0:
        return None, text.stderr.strip().splitlines()[-1] if text.stderr.strip() else "failed"
    rows = list(csv.DictReader(io.StringIO(text.stdout)))
    med = lambda key: sorted(float(r[key]) for r in rows)[len(rows) // 2]
    return {"rel_error": med("rel_error"), "seconds": med("seconds"), "estimate": med("estimate"),
            "exact": float(rows[0]["exact"])}, ""


def main(bench, out):
    os.makedirs(out, exist_ok=True)
    peak = lambda w, c=0.5: tf_file(out, "peak-%g" % w, [(0, 0), (c - w / 2, 0), (c, 0.5), (c + w / 2, 0), (1, 0)])
    ramp = tf_file(out, "ramp", [(0, 0.1), (1, 0.6)])
    cases = []  # (case, parameter, pbvr-bench arguments)
    for w in (1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 1e-4, 1e-5):
        cases.append(("spike width", w, ["--synthetic", "16", "--peak-width", str(w)]))
    for r in (1e-1, 1e-2, 1e-3, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12):
        values = [0.5 + r * (v - 0.5) for v in FIG2_VALUES]
        cases.append(("thin cell", r, ["--tet-values", ",".join(repr(v) for v in values), "--tf", peak(1e-2)]))
    shapes = {
        "sliver, aspect 1e6": [0, 0, 0, 1, 0, 0, 0, 1, 0, 0.3, 0.3, 1e-6],
        "needle, aspect 1e6": [0, 0, 0, 1e-6, 0, 0, 0, 1e-6, 0, 0, 0, 1],
        "near-zero volume (1e-15)": [0, 0, 0, 1, 0, 0, 0, 1, 0, 0.5, 0.5, 1e-15],
        "inverted orientation": [0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1],
        "four coincident points": [0.3, 0.3, 0.3] * 4,
        "1e6 from the origin": [v + 1e6 for v in UNIT_TET],
        "1e7 from the origin": [v + 1e7 for v in UNIT_TET],
    }
    for name, pts in shapes.items():
        cases.append((name, "", ["--tet-points", ",".join(repr(v) for v in pts), "--tet-values",
                                 ",".join(map(str, FIG2_VALUES)), "--tf", ramp]))
    cases.append(("unit tet (reference case)", "", ["--tet-points", ",".join(map(str, UNIT_TET)),
                                                    "--tet-values", ",".join(map(str, FIG2_VALUES)), "--tf", ramp]))
    tfs = {
        "opacity 1 on [0.4, 0.6]": [(0, 0.05), (0.4, 0.05), (0.4, 1.0), (0.6, 1.0), (0.6, 0.05), (1, 0.05)],
        "TF range narrower than the data ([0.3, 0.6])": [(0.3, 0.0), (0.6, 0.5)],
        "TF range wider than the data ([-5, 5])": [(-5, 0.0), (5, 0.5)],
        "2,000 control points": [(i / 1999, 0.3 + 0.29 * ((i * 7919) % 13 - 6) / 6) for i in range(2000)],
    }
    for name, pts in tfs.items():
        cases.append((name, "", ["--tet", "--tf", tf_file(out, "case%d" % len(cases), pts)]))
    cases.append(("all-zero TF", "", ["--tet", "--tf", tf_file(out, "zero", [(0, 0.0), (1, 0.0)])]))

    rows = []
    for case, param, args in cases:
        for label, margs in METHODS:
            result, note = run(bench, args + margs)
            row = {"case": case, "parameter": param, "method": label}
            row.update(result or {"rel_error": "", "seconds": "", "estimate": "", "exact": ""})
            row["note"] = note
            rows.append(row)
            print("%-45s %-8s %-22s %s" % (case, param, label,
                                          "%.3g (%.2g s)" % (result["rel_error"], result["seconds"]) if result else note))
            sys.stdout.flush()
    with open(os.path.join(out, "failure_study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["case", "parameter", "method", "rel_error", "seconds", "estimate", "exact", "note"])
        w.writeheader()
        w.writerows(rows)
    # The table: one row per case and parameter, one column per method.
    labels = [m for m, _ in METHODS]
    lines = ["| case | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    keys = []
    for r in rows:
        k = (r["case"], r["parameter"])
        if k not in keys:
            keys.append(k)
    fmt = lambda r: ("%.1e" % r["rel_error"] if r["rel_error"] != "" and r["rel_error"] > 0 else
                     ("0" if r["rel_error"] == 0 else "fails"))
    for k in keys:
        cells = [fmt(next(r for r in rows if (r["case"], r["parameter"]) == k and r["method"] == m)) for m in labels]
        lines.append("| %s%s | %s |" % (k[0], " %g" % k[1] if k[1] != "" else "", " | ".join(cells)))
    open(os.path.join(out, "failure_study.md"), "w").write("\n".join(lines) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: no charts")
        return
    for case, png, xlabel in (("spike width", "failure_spike.png", "opacity spike's full width (fraction of the range)"),
                              ("thin cell", "failure_thin.png", "the cell's scalar range (fraction of the TF's range)")):
        fig, ax = plt.subplots(figsize=(7, 4.2))
        for m in labels:
            sel = [r for r in rows if r["case"] == case and r["method"] == m and r["rel_error"] != ""]
            ax.loglog([r["parameter"] for r in sel], [max(r["rel_error"], 1e-17) for r in sel], "o-", label=m)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("relative count error (1e-17: exact)")
        ax.invert_xaxis()
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        ax.set_title("Count error, %s (R = 144, P = 512)" % case)
        fig.tight_layout()
        fig.savefig(os.path.join(out, png), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
