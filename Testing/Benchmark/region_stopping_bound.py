"""How much region-by-region stopping could save: an upper bound, measured.

  pvbatch region_stopping_bound.py PLUGIN.so OUT_DIR CASE [CASE ...]

CASE is NAME=FILE:ARRAY, the scene of progressive_bench.py (512 x 512, Cool
to Warm, the opacity tent peaking at 0.6, no shading). PBVR draws K = 12
independent frames (seeds 1 .. 12) of R = 16 passes each, every pass kept
(no budget, Progressive Passes off). At each covered pixel q the spread of
its grey ((r + g + b) / 3, 8-bit levels) over the frames gives the spread
of one pass, s_q = sqrt(R var_q). The picture's rule stops at
N = (P95 of s) ^ 2 / T ^ 2 passes (T the noise target, 4 levels by
default); pixel q alone would be done after n_q = s_q ^ 2 / T ^ 2. If
every pass cost the same at each covered pixel and a pass could be drawn
at only the pixels still noisy, the passes would cost
sum_q min(n_q, N) / (covered N) of today's: the saving printed is one
minus that, an upper bound on what region-by-region stopping can save (a
cell's particles cover several pixels, and are skipped only where all of
them are done). CSV on stdout:
case,target,passes_p95,covered,pixels_done_at_half,bound_saving
"""
import os
import sys

import numpy as np
from paraview.simple import *

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import progressive_bench as bench  # noqa: E402

K, R = 12, 16


def spreads(source, array, out, name):
    """Each covered pixel's spread of one pass (8-bit grey levels)."""
    view, lut, pwf, rng, diagonal = bench.set_up(source, array)
    d = bench.show(source, view, array, lut, pwf, rng, diagonal, "PBVR")
    d.Shading = 0
    d.Refine = 0
    d.ParticleBudget = 0
    d.RepeatLevel = R
    view.ResetCamera()
    greys = []
    for seed in range(1, K + 1):
        d.Seed = seed
        Render(view)
        rgb = bench.picture(view, "%s/%s-seed%d.png" % (out, name, seed))
        greys.append(rgb.mean(axis=1) * 255.0)
    greys = np.array(greys)
    background = np.array(view.Background).mean() * 255.0
    covered = np.any(np.abs(greys - background) > 0.5, axis=0)
    Delete(d)
    Delete(view)
    return np.sqrt(R * greys[:, covered].var(axis=0, ddof=1))


def main(plugin, out, cases, targets=(4.0, 2.0)):
    LoadPlugin(plugin, remote=False, ns=globals())
    os.makedirs(out, exist_ok=True)
    print("case,target,passes_p95,covered,pixels_done_at_half,bound_saving")
    for name, spec in cases:
        path, array = spec.rsplit(":", 1)
        source = OpenDataFile(path)
        source.UpdatePipeline()
        s = spreads(source, array, out, name)
        for target in targets:
            n = (s / target) ** 2
            N = np.percentile(s, 95) ** 2 / target ** 2
            saving = 1.0 - np.minimum(n, N).sum() / (len(s) * N)
            print("%s,%.1f,%.0f,%d,%.3f,%.3f" % (name, target, N, len(s), (n <= N / 2).mean(), saving))
        sys.stdout.flush()
        Delete(source)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], [c.split("=", 1) for c in sys.argv[3:]])
