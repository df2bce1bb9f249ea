#!/usr/bin/env python3
"""ctest driver for pbvr-bench: runs it as a user would and checks its CSV.

  check_bench.py BENCH synthetic      always: the synthetic mesh and the single tet
  check_bench.py BENCH datasets DATA  SPX and Blunt Fin from DATA (skips, exit 77, if absent)
"""
import csv
import io
import os
import subprocess
import sys

COLUMNS = ("dataset,cells,method,pregen,samples,threads,seconds,pregen_seconds,particles,"
           "estimate,exact,rel_error").split(",")
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def run(bench, *args):
    out = subprocess.run([bench, *args], check=True, capture_output=True, text=True).stdout
    lines = out.splitlines()
    check(lines[0].split(",")[:len(COLUMNS)] == COLUMNS, "header starts with the issue's columns")
    return list(csv.DictReader(io.StringIO(out)))


def rounding_ok(r):
    # floor(R n) plus Bernoulli per cell: |particles - estimate| < 5 sqrt(cells) (loose bound)
    return abs(int(r["particles"]) - float(r["estimate"])) <= 5.0 * float(r["cells"]) ** 0.5 + 1


def synthetic(bench):
    rows = run(bench, "--synthetic", "8", "--method", "exact,layered,previous,metropolis,montecarlo",
               "--threads", "1,2")
    check(len(rows) == 10, "one row per method and thread count")
    for r in rows:
        check(int(r["cells"]) == 6 * 8 ** 3, "%s: 6 n^3 cells" % r["method"])
        check(rounding_ok(r), "%s: particles %s agree with estimate %s" % (r["method"], r["particles"], r["estimate"]))
    by = {(r["method"], r["threads"]): r for r in rows}
    for m in ("exact", "layered", "previous", "metropolis", "montecarlo"):
        check(by[(m, "1")]["particles"] == by[(m, "2")]["particles"]
              and by[(m, "1")]["estimate"] == by[(m, "2")]["estimate"], "%s: same output for 1 and 2 threads" % m)
    check(float(by[("exact", "1")]["rel_error"]) < 1e-9,
          "EXACT matches the independent quadrature: %s" % by[("exact", "1")]["rel_error"])
    check(float(by[("layered", "1")]["rel_error"]) < 0.05, "LAYERED within 5%%: %s" % by[("layered", "1")]["rel_error"])
    rows = run(bench, "--tet", "--count-only", "--method", "layered,montecarlo", "--pregen", "1000,100000",
               "--samples", "1000,100000", "--trials", "3")
    check(len(rows) == 12, "--trials gives a row per trial")
    check(len({r["seed"] for r in rows}) == 3, "trials use different seeds")
    check(all(r["particles"] == "0" or int(r["particles"]) >= 0 for r in rows), "--count-only runs")
    bad = subprocess.run([bench, "--synthetic", "4", "--method", "nonsense"], capture_output=True, text=True)
    check(bad.returncode == 2 and "unknown method" in bad.stderr, "an unknown method is refused with a message")


def datasets(bench, data):
    spx = os.path.join(data, "spx.vtu")
    fin = os.path.join(data, "bluntfin_tets.vtu")
    if not (os.path.exists(spx) and os.path.exists(fin)):
        print("SKIP: needs %s and %s for the benchmark's figures on SPX and Blunt Fin (EXACT's error below "
              "1e-6, LAYERED's below 1 %% at N = 1e5, SPX's peak preset; bench.synthetic checks the same on "
              "the synthetic mesh)" % (spx, fin))
        sys.exit(77)
    for path, array in ((spx, "density"), (fin, "Density")):
        rows = run(bench, "--input", path, "--array", array, "--method", "exact,layered,previous",
                   "--pregen", "100000", "--threads", "2")
        by = {r["method"]: r for r in rows}
        name = os.path.basename(path)
        check(float(by["exact"]["rel_error"]) < 1e-6, "%s: EXACT below 1e-6: %s" % (name, by["exact"]["rel_error"]))
        check(float(by["layered"]["rel_error"]) < 0.01, "%s: LAYERED (N = 1e5) below 1%%: %s" % (name, by["layered"]["rel_error"]))
        print("     %s: PREVIOUS's error on the sharp peak: %s" % (name, by["previous"]["rel_error"]))
        for r in rows:
            check(rounding_ok(r), "%s %s: particles agree with the estimate" % (name, r["method"]))
    for name, array in (("combustor_tets.vtu", "Density"), ("oxygen_post_tets.vtu", "Pressure")):
        path = os.path.join(data, name)
        if os.path.exists(path):
            r = run(bench, "--input", path, "--array", array, "--method", "exact", "--threads", "2")[0]
            check(float(r["rel_error"]) < 1e-6, "%s: EXACT below 1e-6: %s" % (name, r["rel_error"]))
    # The preset file gives the built-in default peak on SPX, up to the data
    # range (0.2 and 1 in the file, float32 0.2000000030 and 1 in the data).
    preset = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Data", "spx_peak_preset.json")
    a = run(bench, "--input", spx, "--method", "exact", "--peak-width", "0.01")[0]
    b = run(bench, "--input", spx, "--method", "exact", "--tf", preset)[0]
    check(abs(float(a["estimate"]) - float(b["estimate"])) <= 1e-6 * float(a["estimate"]),
          "--tf preset equals the default peak: %s vs %s" % (a["estimate"], b["estimate"]))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[2] == "synthetic":
        synthetic(sys.argv[1])
    elif len(sys.argv) == 4 and sys.argv[2] == "datasets":
        datasets(sys.argv[1], sys.argv[3])
    else:
        sys.stderr.write(__doc__)
        sys.exit(2)
    print("%d failed" % len(failures))
    sys.exit(1 if failures else 0)
