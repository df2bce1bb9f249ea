#!/usr/bin/env python3
"""ctest driver: the failure-mode study's findings that the README states,
asserted on a few of its cases (the same runs as failure_study.py):
EXACT stays exact on a 1e-5-wide spike, a sliver of aspect 1e6 and a tet
1e7 from the origin; PREVIOUS misses a 1e-4-wide spike; LAYERED with δ = 0
loses a 1e-8-thin cell and with the default δ does not; on data beyond
a narrow TF's range LAYERED's box covers them and the paper's loses most;
an all-zero TF makes nothing.

  check_failure_study.py PBVR_BENCH
"""
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import failure_study as study

bench = sys.argv[1]
out = tempfile.mkdtemp()
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def error(args, method):
    result, note = study.run(bench, args + dict(study.METHODS)[method])
    if result is None:
        failures.append("%s: %s" % (method, note))
        return float("nan")
    return result["rel_error"]


spike = ["--synthetic", "12", "--peak-width", "1e-5"]
check(error(spike, "EXACT") < 1e-12, "EXACT is exact on a spike 1e-5 wide")
check(error(["--synthetic", "12", "--peak-width", "1e-4"], "PREVIOUS") > 0.5, "PREVIOUS misses a spike 1e-4 wide")
peak = study.tf_file(out, "peak", [(0, 0), (0.495, 0), (0.5, 0.5), (0.505, 0), (1, 0)])
thin = ["--tet-values", ",".join(repr(0.5 + 1e-8 * (v - 0.5)) for v in study.FIG2_VALUES), "--tf", peak]
check(error(thin, "LAYERED N=1e5 δ=0") > 0.5, "LAYERED with δ = 0 loses a cell 1e-8 thin")
check(error(thin, "LAYERED N=1e5") < 1e-5, "LAYERED with the default δ keeps it")
ramp = study.tf_file(out, "ramp", [(0, 0.1), (1, 0.6)])
values = ["--tet-values", ",".join(map(str, study.FIG2_VALUES)), "--tf", ramp]
sliver = ["--tet-points", "0,0,0,1,0,0,0,1,0,0.3,0.3,1e-6"] + values
check(error(sliver, "EXACT") < 1e-12, "EXACT is exact on a sliver of aspect 1e6")
far = ["--tet-points", ",".join(repr(v + 1e7) for v in study.UNIT_TET)] + values
check(error(far, "EXACT") < 1e-12, "EXACT is exact 1e7 from the origin")
narrow = ["--tet", "--tf", study.tf_file(out, "narrow", [(0.3, 0.0), (0.6, 0.5)])]
check(error(narrow, "LAYERED N=1e5") < 0.01, "LAYERED's box covers the data beyond a narrow TF range")
check(error(narrow, "LAYERED (paper) N=1e5") > 0.5, "the paper's LAYERED loses most of them")
zero = study.tf_file(out, "zero", [(0, 0.0), (1, 0.0)])
result, _ = study.run(bench, ["--tet", "--tf", zero] + dict(study.METHODS)["LAYERED N=1e3"])
check(result is not None and result["estimate"] == 0.0, "an all-zero TF makes nothing")
print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
