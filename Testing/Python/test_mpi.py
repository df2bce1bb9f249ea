"""Distributed sampling and rendering do not depend on the partition.

  pvpython test_mpi.py PLUGIN MPIEXEC PVBATCH OUT_DIR FILE ARRAY PIECES FILE ARRAY PIECES

Two meshes, each a .vtu that is written here in PIECES pieces (.pvtu, cells
split by vtkExtractUnstructuredGridPiece) or a .pvtu of PIECES pieces read
as it is: mpi.pvbatch gives SPX in 4 pieces and Blunt Fin in 3 (the
figures below are SPX's), mpi.pvbatch.synthetic the meshes make_meshes.py
makes, peak-16.vtu in 4 and peak-10.vtu in 3 (their measured figures are
in docs/testing.md); the first is the one rendered. Runs mpi_sample.py under
`mpiexec -np N pvbatch` for N = 1, 2 and 4 (--oversubscribe on 2 cores) and
checks that the sorted particle positions of EXACT and LAYERED are identical
for every N, and that every rank holding pieces made particles. Then renders
SPX's pieces with the PBVR representation (mpi_render.py) on 1, 2 and 4
ranks: the 2- and 4-rank images must be identical, and their RMSE against
the 1-rank image at most 0.45 of the RMSE between two 1-rank images of
independent seeds (the ensemble noise), and so must the RMSE between 1 and
2 ranks with an opaque sphere (made on rank 0) cutting through the
particles. Measured: 0.0294 (0.0282 with the sphere) against a noise of
0.0771; averaging each rank's own particles and compositing gives 0.040
(0.52 of the noise) and fails, dropping the particles fails by far. That
difference is ParaView's FXAA, which smooths the composited image of
several ranks and not the frame of one: with it off the 1-, 2- and 4-rank
pictures must be identical, pixel for pixel (the sphere's too). The
same bound holds between 1 and 2 ranks for the PBVR representation on the
grid itself (mpi_render.py's "grid" mode: each rank samples its pieces inside
the representation).

Parallel Rendering forced to Gather and to Composite, on 2 and 4 ranks,
without FXAA: the 1-rank picture, pixel for pixel; with FXAA, Composite
gives Gather's picture. Opaque geometry on one rank only, each against its
1-rank picture pixel for pixel: the sphere (composited); a plane behind all
the particles made on rank 0 (gathered and composited, and gathered with
the OpenGL path) and on the last rank (gathered on 2, composited on 4).
Over that plane every rank holding every particle writes the same mean
depth over different scenes: the tie. Without the rule that the rank with
the nearest scene shows a pixel, the plane on rank 0 gathered on 2 ranks
gives an RMSE of 0.073 against 1 rank. What the ranks held ("stats"): composited,
all ranks' particles together are the 1-rank particles and the most on
one rank fewer, and compositing held at most 160 bytes a pixel beside
them (measured 110 on 2 ranks, 70 on 4); gathered, a rank held every
particle. A Gather Budget of 1 MiB (SPX's particles take 3 MiB) makes
Automatic composite, with the budget as its reason, and the picture is
the 1-rank picture. The grid zoomed 3 times with the view sizing the
particles ("grid-zoom"): every rank samples once more for the view, with
particles of 0.7 to 1.5 pixels, and the 2-rank picture, composited or
gathered, is the 1-rank picture pixel for pixel; so is the 5-rank one of
the first mesh's 4 pieces (a rank with no cells) under the default Particle
Budget, whose count is an all-reduce every rank makes. Exits 77 (skip) when
a mesh is missing.
"""
import os
import subprocess
import sys

import numpy as np
from pbvr_pieces import write_pieces

plugin, mpiexec, pvbatch, out = sys.argv[1:5]
sets = [(f, array, int(pieces)) for f, array, pieces in zip(sys.argv[5::3], sys.argv[6::3], sys.argv[7::3])]
if len(sets) != 2:
    sys.exit("test_mpi.py: two meshes wanted (FILE ARRAY PIECES twice), got %s" % sys.argv[5:])
missing = [f for f, _, _ in sets if not os.path.exists(f)]
if missing:
    print("SKIP: %s absent" % ", ".join(missing))
    sys.exit(77)
os.makedirs(out, exist_ok=True)
for old in os.listdir(out):  # results of an earlier run must not pass for this one's
    if old.endswith(".npy"):
        os.remove(os.path.join(out, old))
cases = []
names = {}  # the name mpi_sample.py gives a mesh -> its pieces
for f, array, pieces in sets:
    if f.endswith(".pvtu"):
        pvtu = f
    else:
        pvtu = write_pieces(f, os.path.join(out, os.path.basename(f).replace(".vtu", ".pvtu")), pieces)
    names[os.path.splitext(os.path.basename(pvtu))[0]] = pieces
    cases += [pvtu, array]
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mpi_sample.py")
# pvpython initialised MPI itself: its Open MPI variables must not reach mpiexec.
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
failures = []
for n in (1, 2, 4):
    run = subprocess.run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(n), pvbatch,
                          script, plugin, out] + cases, capture_output=True, text=True, timeout=600, env=env)
    lines = [l for l in run.stdout.splitlines() if "made on ranks" in l]
    print("\n".join(lines))
    if run.returncode != 0:
        print(run.stdout[-2000:], run.stderr[-2000:])
        failures.append("mpiexec -np %d exited %d" % (n, run.returncode))
    for l in lines:
        makers = l.split("made on ranks")[1].split()
        if len(makers) != min(n, names[l.split()[0]]):
            failures.append("with %d ranks, not every rank that holds pieces sampled: %s" % (n, l))
for name in names:
    for method in ("Exact", "Layered"):
        sets_ = {n: np.load("%s/%s-%s-np%d.npy" % (out, name, method, n)) for n in (1, 2, 4)
                 if os.path.exists("%s/%s-%s-np%d.npy" % (out, name, method, n))}
        same = len(sets_) == 3 and all(np.array_equal(sets_[1], sets_[n]) for n in (2, 4))
        print("%s %s: %s particles for 1, 2, 4 ranks: %s" % (
            name, method, [len(v) for v in sets_.values()], "identical" if same else "DIFFERENT"))
        if not same:
            failures.append("%s %s differs between rank counts" % (name, method))

# Rendering.
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy


def image(png):
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float) / 255


def rmse(a, b):
    covered = (a.max(axis=1) > 0) | (b.max(axis=1) > 0)
    return float(np.sqrt(((a - b)[covered] ** 2).mean())) if covered.any() else 1.0


render = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mpi_render.py")
pngs = {}
runs = ((1, 1, ""), (1, 2, ""), (2, 1, ""), (4, 1, ""), (1, 1, "sphere"), (2, 1, "sphere"),
        (1, 1, "grid"), (1, 2, "grid"), (2, 1, "grid"), (1, 1, "nofxaa-stats"), (2, 1, "nofxaa"),
        (4, 1, "nofxaa"), (1, 1, "sphere-nofxaa"), (2, 1, "sphere-nofxaa"),
        # Parallel Rendering forced either way, the tie with split geometry, the budget.
        (2, 1, "composite"), (2, 1, "nofxaa-composite-stats"), (4, 1, "nofxaa-composite-stats"),
        (2, 1, "nofxaa-gather-stats"), (4, 1, "nofxaa-gather-stats"),
        (2, 1, "sphere-nofxaa-composite"), (1, 1, "nofxaa-plane0"), (2, 1, "nofxaa-plane0-gather"),
        (2, 1, "nofxaa-plane0-composite"), (1, 1, "nofxaa-plane"), (2, 1, "nofxaa-plane-gather"),
        (4, 1, "nofxaa-plane-composite"), (2, 1, "nofxaa-budget-stats"),
        (1, 1, "nofxaa-plane0-gl"), (2, 1, "nofxaa-plane0-gather-gl"),
        # The view deciding what is sampled, on every rank alike.
        (1, 1, "grid-zoom-nofxaa"), (2, 1, "grid-zoom-nofxaa-composite"), (2, 1, "grid-zoom-nofxaa-gather"),
        # More ranks than pieces (a rank with no cells) under the default budget.
        (1, 1, "grid-zoom-nofxaa-defaultbudget"), (5, 1, "grid-zoom-nofxaa-composite-defaultbudget"))
stats = {}
views = {}
for n, seed, extra in runs:
    png = os.path.join(out, "mpi-render-np%d-seed%d%s.png" % (n, seed, extra))
    if os.path.exists(png):
        os.remove(png)
    run = subprocess.run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(n), pvbatch,
                          render, plugin, cases[0], cases[1], str(seed), png]
                         + ([extra] if extra else []),  # pvbatch fails on an empty argument
                         capture_output=True, text=True, timeout=600, env=env)
    if run.returncode != 0 or not os.path.exists(png):
        print(run.stdout[-2000:], run.stderr[-2000:])
        failures.append("rendering on %d ranks failed" % n)
    else:
        pngs[(n, seed, extra)] = image(png)
    for l in run.stdout.splitlines():
        if l.startswith("view "):
            views[(n, extra)] = l
        if l.startswith("stats "):
            f = l.split()
            stats[(n, extra)] = dict(zip(f[1:10:2], map(int, f[2:11:2])), reason=l.split(" reason ", 1)[1])
if len(pngs) == len(runs):
    noise = rmse(pngs[(1, 1, "")], pngs[(1, 2, "")])
    e2, e4 = rmse(pngs[(1, 1, "")], pngs[(2, 1, "")]), rmse(pngs[(1, 1, "")], pngs[(4, 1, "")])
    es = rmse(pngs[(1, 1, "sphere")], pngs[(2, 1, "sphere")])
    same = np.array_equal(pngs[(2, 1, "")], pngs[(4, 1, "")])
    print("images: RMSE 1 vs 2 ranks %.4f, 1 vs 4 ranks %.4f, with the sphere 1 vs 2 ranks %.4f, "
          "two seeds on 1 rank %.4f; 2 and 4 ranks %s"
          % (e2, e4, es, noise, "identical" if same else "DIFFERENT"))
    if not (same and max(e2, e4, es) <= 0.45 * noise):
        failures.append("the images depend on the number of ranks")
    grid_noise = rmse(pngs[(1, 1, "grid")], pngs[(1, 2, "grid")])
    eg = rmse(pngs[(1, 1, "grid")], pngs[(2, 1, "grid")])
    print("the representation on the grid: RMSE 1 vs 2 ranks %.4f, two seeds on 1 rank %.4f" % (eg, grid_noise))
    if not (grid_noise > 0 and eg <= 0.45 * grid_noise):
        failures.append("the grid's PBVR picture depends on the number of ranks")
    # ParaView's FXAA smooths the composited image of several ranks and not
    # the frame of one: without it the pictures are the same, pixel for pixel.
    nofxaa = [np.array_equal(pngs[(1, 1, "nofxaa-stats")], pngs[(n, 1, "nofxaa")]) for n in (2, 4)]
    e2n = rmse(pngs[(1, 1, "nofxaa-stats")], pngs[(2, 1, "nofxaa")])
    esn = rmse(pngs[(1, 1, "sphere-nofxaa")], pngs[(2, 1, "sphere-nofxaa")])
    print("without FXAA: 1 vs 2 ranks RMSE %.4f (%s), 1 vs 4 ranks %s; with the sphere 1 vs 2 "
          "ranks %.4f" % (e2n, "identical" if nofxaa[0] else "different",
                          "identical" if nofxaa[1] else "different", esn))
    if not all(nofxaa):
        failures.append("without FXAA the pictures of 1, 2 and 4 ranks differ")
    # Gathered or composited, on 2 or 4 ranks: the 1-rank picture, pixel for
    # pixel; with FXAA, compositing gives the gathered picture.
    one = pngs[(1, 1, "nofxaa-stats")]
    for key in [(n, 1, "nofxaa-%s-stats" % m) for n in (2, 4) for m in ("composite", "gather")] + \
               [(2, 1, "nofxaa-budget-stats")]:
        if not np.array_equal(one, pngs[key]):
            failures.append("%d ranks, %s: not the 1-rank picture (RMSE %.4f)" % (key[0], key[2], rmse(one, pngs[key])))
    if not np.array_equal(pngs[(2, 1, "")], pngs[(2, 1, "composite")]):
        failures.append("with FXAA, compositing on 2 ranks differs from gathering")
    # Opaque geometry on one rank only: a sphere cutting through the
    # particles (rank 0), a plane behind all of them on rank 0 and on the last
    # rank; over the plane every rank holding every particle writes the same
    # mean depth over different scenes: the rank with the plane must show it.
    for ref, others in (("sphere-nofxaa", [(2, "sphere-nofxaa-composite")]),
                        ("nofxaa-plane0", [(2, "nofxaa-plane0-gather"), (2, "nofxaa-plane0-composite")]),
                        ("nofxaa-plane", [(2, "nofxaa-plane-gather"), (4, "nofxaa-plane-composite")]),
                        ("nofxaa-plane0-gl", [(2, "nofxaa-plane0-gather-gl")])):
        for n, extra in others:
            if not np.array_equal(pngs[(1, 1, ref)], pngs[(n, 1, extra)]):
                failures.append("%d ranks, %s: not the 1-rank picture (RMSE %.4f)" % (
                    n, extra, rmse(pngs[(1, 1, ref)], pngs[(n, 1, extra)])))
    # Zoomed 3 times: every rank sampled again for the view, with the
    # particles of 1 rank (keys from the points), composited or gathered.
    for ref, n, extra in (("grid-zoom-nofxaa", 2, "grid-zoom-nofxaa-composite"),
                          ("grid-zoom-nofxaa", 2, "grid-zoom-nofxaa-gather"),
                          ("grid-zoom-nofxaa-defaultbudget", 5, "grid-zoom-nofxaa-composite-defaultbudget")):
        if not np.array_equal(pngs[(1, 1, ref)], pngs[(n, 1, extra)]):
            failures.append("%d ranks, %s: not the 1-rank picture (RMSE %.4f)" % (
                n, extra, rmse(pngs[(1, 1, ref)], pngs[(n, 1, extra)])))
    for key, line in sorted(views.items()):
        print("%d ranks, %s: %s" % (key[0], key[1], line))
        f = line.split()
        if int(f[2]) != 2 or not 0.7 <= float(f[4]) <= float(f[6]) <= 1.5:
            failures.append("%d ranks, %s: the zoom did not sample once more for the view (%s)" % (key[0], key[1], line))
    if len(views) != 5:
        failures.append("the zoomed runs printed %d view lines of 5" % len(views))
    plane_lit = (np.abs(pngs[(1, 1, "nofxaa-plane0")] - one).max(axis=1) > 0.05).mean()
    print("the plane changes %.1f %% of the picture" % (100 * plane_lit))
    if not plane_lit > 0.1:
        failures.append("the plane is not in the picture")
# What each rank held: compositing, only its own particles (all ranks'
# together are every particle) and images whose bytes follow the image, not
# the particles; gathering, every particle.
total = stats.get((1, "nofxaa-stats"), {}).get("particles", -1)
pixels = 256 * 256
for (n, extra), st in sorted(stats.items()):
    print("%d ranks, %s: %s" % (n, extra, st))
    if n == 1:
        continue
    if st["particles"] != total:
        failures.append("%d ranks, %s: %d particles, 1 rank %d" % (n, extra, st["particles"], total))
    if "gather" in extra:
        if st["chose"] != 1 or st["most_held"] != total:
            failures.append("%d ranks, gathered: a rank held %d of %d" % (n, st["most_held"], total))
    else:
        if st["chose"] != 2 or st["total_held"] != total or not st["most_held"] < total:
            failures.append("%d ranks, %s: composite %d, ranks held %d together, at most %d, of %d"
                            % (n, extra, st["chose"], st["total_held"], st["most_held"], total))
        if not 0 < st["composite_bytes"] <= 160 * pixels:
            failures.append("%d ranks, %s: compositing held %d bytes, over 160 a pixel" % (
                n, extra, st["composite_bytes"]))
budget = stats.get((2, "nofxaa-budget-stats"), {})
if "over the gather budget" not in budget.get("reason", ""):
    failures.append("a Gather Budget of 1 MiB did not make Automatic composite: %s" % budget.get("reason"))
print("FAIL " + "; ".join(failures) if failures else "PBVR_MPI_OK")
sys.exit(1 if failures else 0)
