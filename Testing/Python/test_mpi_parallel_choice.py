"""Automatic Parallel Rendering where one rank holds nearly every particle.

  pvpython test_mpi_parallel_choice.py PLUGIN MPIEXEC PVBATCH

Runs mpi_parallel_choice.py on 2 ranks and checks, from its lines:
  - the scene is uneven: one rank holds at least 90 % of the particles;
  - Automatic composites, and its gather estimate counts what the rank
    with the fewest particles receives (every other particle): 20 ns a
    byte of its 18 bytes a particle (points 12, RTData 4, PBVRPass 2) over
    the most held, to the reason's 3 digits. A model that counted what the
    busiest rank receives would estimate almost nothing and gather;
  - forced Gather gathers;
  - after the measured gather, Automatic weighs the measured cost: its
    gather estimate is no longer the constant's (which way it then goes
    is the measured costs' to say: mpi_composite_bench.py times it).
"""
import os
import re
import subprocess
import sys

from pbvr_mpi_render import ENV
from pbvr_checks import check, failures

plugin, mpiexec, pvbatch = sys.argv[1:4]
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mpi_parallel_choice.py")
run = subprocess.run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvbatch, SCRIPT,
                      plugin], capture_output=True, text=True, timeout=300, env=ENV)
print(run.stdout)


steps = {}
for line in run.stdout.splitlines():
    m = re.match(r"step (\w+) chose (\d+) particles (\d+) most (\d+) reason (.*)", line)
    if m:
        steps[m.group(1)] = (int(m.group(2)), int(m.group(3)), int(m.group(4)), m.group(5))
if run.returncode != 0 or set(steps) != {"automatic", "gather", "measured"}:
    print(run.stderr[-3000:])
    print("FAIL the run gave no three steps (exit %d)" % run.returncode)
    sys.exit(1)


def gather_estimate(reason):
    m = re.search(r"a gather of ([0-9.e+-]+) s", reason)
    return float(m.group(1)) if m else None


chose, n, most, reason = steps["automatic"]
check(n > 0 and most >= 0.9 * n, "one rank holds %d of the %d particles (at least 90 %%)" % (most, n))
check(chose == 2, "Automatic composites (%s)" % reason)
expected = 20e-9 * 18 * most
estimate = gather_estimate(reason)
check(estimate is not None and abs(estimate - expected) <= 0.006 * expected,
      "the gather estimate %s s is 20 ns x 18 bytes x the %d particles the other rank receives (%.3g s)"
      % (estimate, most, expected))
check(steps["gather"][0] == 1, "forced Gather gathers (%s)" % steps["gather"][3])
chose, n, most, reason = steps["measured"]
measured = gather_estimate(reason)
constant = 20e-9 * 18 * most
check(measured is not None and measured > 0 and abs(measured - constant) > 0.006 * constant,
      "after a gather the estimate is measured: %s s, not the constant's %.3g s" % (measured, constant))
if failures:
    print("FAIL %d check(s)" % len(failures))
    sys.exit(1)
print("PBVR_MPI_PARALLEL_CHOICE_OK")
