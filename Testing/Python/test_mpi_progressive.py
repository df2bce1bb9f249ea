"""Progressive passes under MPI: the 1-rank picture, pass for pass.

  pvpython test_mpi_progressive.py PLUGIN MPIEXEC PVBATCH OUT_DIR FILE ARRAY PIECES

The mesh (a .vtu written here in PIECES pieces) is shown with the PBVR
representation by mpi_render.py's "grid-progressive" mode, FXAA off: the
Particle Budget keeps 2 passes and RepeatLevel 48 are drawn, 46 of them
progressively (not kept). Checks, each pixel for pixel:
  - on 1 rank, the progressive picture is the one of the 48 passes kept
    and drawn at once ("oneshot");
  - on 2 ranks, composited (each rank its own particles, the passes
    composited chunk by chunk) and gathered (every rank every particle,
    the passes gathered chunk by chunk), the 1-rank progressive picture,
    with 2 passes kept and 48 drawn, finished;
  - on the OpenGL path, gathered on 2 ranks, the 1-rank picture of that
    path;
  - with Noise Target 6 (RepeatLevel 1024) the ranks stop where 1 rank
    stops, between 16 and 1024 passes: the same passes
    and the same noise left (the percentile over every rank's pixels), and
    the same picture.
"""
import os
import sys

import numpy as np
from pbvr_mpi_render import mpi_render, picture
from pbvr_pieces import write_pieces

plugin, mpiexec, pvbatch, out, mesh, array, pieces = sys.argv[1:8]
if not os.path.exists(mesh):
    print("SKIP: %s absent" % mesh)
    sys.exit(77)
os.makedirs(out, exist_ok=True)
pvtu = write_pieces(mesh, os.path.join(out, "progressive.pvtu"), int(pieces))
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(ranks, modes):
    """The picture and the "progressive" line of one mpi_render.py run."""
    png = os.path.join(out, "progressive-np%d-%s.png" % (ranks, modes))
    stdout = mpi_render(mpiexec, pvbatch, plugin, pvtu, array, ranks, png, modes)
    if stdout is None:
        failures.append("%d ranks %s: rendering failed" % (ranks, modes))
        return None, {}
    line = [l for l in stdout.splitlines() if l.startswith("progressive ")]
    fields = line[0].split()[1:] if line else []
    stats = {k: float(v) for k, v in zip(fields[::2], fields[1::2])}
    print("%d ranks, %s: %s" % (ranks, modes, line[0] if line else "(one-shot)"))
    return picture(png), stats


def same(a, b):
    return a is not None and b is not None and np.array_equal(a, b)


def differ(a, b):
    if a is None or b is None:
        return "missing"
    d = np.abs(a - b).max(axis=1)
    return "%d pixels differ, by up to %d" % (int((d > 0).sum()), int(d.max()))


oneshot, _ = run(1, "grid-nofxaa-oneshot")
one, s1 = run(1, "grid-nofxaa-progressive")
check(s1.get("kept") == 2 and s1.get("drawn") == 48 and s1.get("refining") == 0,
      "1 rank: 2 passes kept, 48 drawn, finished (%s)" % s1)
check(same(one, oneshot), "1 rank: progressive == the 48 passes at once (%s)" % differ(one, oneshot))
for mode in ("composite", "gather"):
    two, s2 = run(2, "grid-nofxaa-progressive-" + mode)
    check(s2.get("kept") == 2 and s2.get("drawn") == 48 and s2.get("refining") == 0,
          "2 ranks %s: 2 passes kept, 48 drawn, finished (%s)" % (mode, s2))
    check(same(two, one), "2 ranks %s == 1 rank (%s)" % (mode, differ(two, one)))
# The OpenGL path (llvmpipe here): gathered on 2 ranks, the 1-rank picture
# of that path, its sums kept whole between chunks though each rank shows
# only its pixels.
one_gl, g1 = run(1, "grid-nofxaa-progressive-gl")
two_gl, g2 = run(2, "grid-nofxaa-progressive-gather-gl")
check(g1.get("drawn") == 48 and g2.get("drawn") == 48 and g2.get("refining") == 0,
      "OpenGL path: 48 passes drawn on 1 and 2 ranks (%s, %s)" % (g1, g2))
check(same(two_gl, one_gl), "OpenGL path, 2 ranks gathered == 1 rank (%s)" % differ(two_gl, one_gl))
one_t, t1 = run(1, "grid-nofxaa-progressive-target")
two_t, t2 = run(2, "grid-nofxaa-progressive-target-composite")
check(16 <= t1.get("drawn", 0) < 1024 and t1.get("noise", 99) <= 6,
      "Noise Target 6 on 1 rank: %s passes, noise %s" % (t1.get("drawn"), t1.get("noise")))
check(t1 and t1 == t2, "Noise Target 6: 2 ranks stop where 1 rank does (%s against %s)" % (t2, t1))
check(same(two_t, one_t), "Noise Target 6: 2 ranks == 1 rank (%s)" % differ(two_t, one_t))
if failures:
    print("%d checks failed" % len(failures))
    sys.exit(1)
print("PBVR_MPI_PROGRESSIVE_OK")
