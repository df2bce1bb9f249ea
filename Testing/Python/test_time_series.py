"""A time series played twice with ParaView's animation cache on.

  pvpython test_time_series.py PLUGIN OUT_DIR SERIES

SERIES is make_meshes.py's peak-16-series.pvd (six steps of one mesh, the
peak moving along x), opened with the PVD reader and shown as PBVR coloured
by "scalar" (RepeatLevel 32, a budget that keeps fewer,
Noise Target 0: the progressive passes bring every still frame to 32), with
ParaView's "Cache Geometry For Animation" on. Plays it twice through the
animation scene, then once more with Refine off. Checks:
  - the first play samples each step once; the second samples nothing
    (the view's cache hands the representation each step's particles);
  - in the second play the step last sampled is refined to 32 passes, the
    earlier steps (cached) draw their own kept passes alone: each such
    picture is, pixel for pixel, that step's picture with Refine off, and
    is nearer its own step's refined picture than the last step's (the
    progressive passes of the last step's sampling must not reach them).
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_checks import check, failures, rmse, png_rgb
from pbvr_series import information, show_series

plugin, out, series = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
LoadPlugin(plugin, remote=False, ns=globals())
STEPS = 6

# ParaView keeps its settings in the user's settings file at exit: the
# user's value is put back at the end.
settings = GetSettingsProxy("GeneralSettings")
users_cache = settings.CacheGeometryForAnimation
settings.CacheGeometryForAnimation = 1
reader, view, display, scene = show_series(series, "scalar", 32, 200000)
display.NoiseTarget = 0


def info(name):
    return information(display, name)


def picture(name):
    png = os.path.join(out, name + ".png")
    SaveScreenshot(png, view)
    return png_rgb(png)


def play(name):
    """Each step's picture, passes drawn and samplings so far."""
    shots = []
    for k in range(STEPS):
        scene.AnimationTime = k
        Render(view)
        shots.append((picture("%s-%d" % (name, k)), info("DrawnPasses"), info("NumberOfSamplings")))
    return shots


first = play("first")
second = play("second")
display.Refine = 0
kept = play("kept")
samplings = [s for _, _, s in first]
check(samplings[-1] - samplings[0] == STEPS - 1,
      "the first play samples each step once (samplings %s)" % samplings)
check(all(s == samplings[-1] for _, _, s in second + kept),
      "the second play and the third sample nothing (samplings %s, %s)"
      % ([s for _, _, s in second], [s for _, _, s in kept]))
kept_passes = kept[0][1]
check(0 < kept_passes < 32, "the budget keeps fewer than 32 passes (%d)" % kept_passes)
check(first[-1][1] == 32 and second[-1][1] == 32,
      "the step last sampled is refined to 32 passes in both plays (%d, %d)" % (first[-1][1], second[-1][1]))
for k in range(STEPS - 1):
    picture2, drawn, _ = second[k]
    check(drawn == kept[k][1] and np.array_equal(picture2, kept[k][0]),
          "step %d, cached: its kept %d passes alone, the picture of Refine off (drew %d)"
          % (k, kept[k][1], drawn))
    own, last = rmse(picture2, first[k][0]), rmse(picture2, first[-1][0])
    check(own < last, "step %d, cached: RMSE %.4f to its own refined picture, %.4f to the last step's"
          % (k, own, last))
settings.CacheGeometryForAnimation = users_cache
if failures:
    print("FAIL %d check(s)" % len(failures))
    sys.exit(1)
print("PBVR_TIME_SERIES_OK")
