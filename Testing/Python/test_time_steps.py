"""A time series' steps kept by the PBVR representation (its own cache,
ParaView's animation cache off).

  pvpython test_time_steps.py PLUGIN OUT_DIR SERIES
  mpiexec -np 2 pvbatch test_time_steps.py PLUGIN OUT_DIR SERIES

SERIES is make_meshes.py's peak-16-series.pvd (six steps of one mesh, the
peak moving along x). Shows it as PBVR coloured by "scalar" (RepeatLevel
32, a budget that keeps fewer) and plays it through the animation scene;
under MPI every rank draws and the checks read rank 0's display. Checks, with Progressive Passes off:
  - the first play samples each step once and keeps all six; the second
    samples nothing and gives every step's picture pixel for pixel (the
    reader still reads each step, for ParaView's selection overlay, unless
    ParaView's own animation cache is on);
  - a colour-map edit keeps the steps (a play samples nothing); an opacity
    edit empties them (the next play samples each step again);
  - a budget of 2.5 steps on average keeps two or three, within the
    budget, the steps used longest ago going first;
  - 0 keeps nothing.
With Progressive Passes on (a script's Render() finishes the picture): a
step shown again is sampled again, and its picture is the first play's
finished one, pixel for pixel.
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_checks import check, failures, png_rgb
from pbvr_series import information, show_series

plugin, out, series = sys.argv[1:4]
os.makedirs(out, exist_ok=True)
LoadPlugin(plugin, remote=False, ns=globals())
STEPS = 6

check(GetSettingsProxy("GeneralSettings").CacheGeometryForAnimation == 0,
      "ParaView's own animation cache is off (the default)")
reader, view, display, scene = show_series(series, "scalar", 32, 2000000)
display.Refine = 0


def info(name):
    return information(display, name)


def play(name):
    """Each step's picture, and whether it came from the kept steps; the samplings added."""
    before = info("NumberOfSamplings")
    shots = []
    for k in range(STEPS):
        scene.AnimationTime = k
        Render(view)
        png = os.path.join(out, "%s-%d.png" % (name, k))
        SaveScreenshot(png, view)
        shots.append((png_rgb(png), info("StepFromCache")))
    return shots, info("NumberOfSamplings") - before


first, _ = play("first")
check(info("NumberOfSamplings") == STEPS and not any(c for _, c in first),
      "the first play samples each step once (%d samplings)" % info("NumberOfSamplings"))
check(info("CachedSteps") == STEPS, "the six steps are kept (%d)" % info("CachedSteps"))
bytes_kept = info("CachedStepBytes")
check(bytes_kept > 0, "they hold %.1f MiB" % (bytes_kept / 1048576))
second, sampled = play("second")
check(sampled == 0 and all(c for _, c in second),
      "the second play samples nothing; every step from the kept ones (%d samplings)" % sampled)
for k in range(STEPS):
    check(np.array_equal(first[k][0], second[k][0]), "step %d: the same picture, pixel for pixel" % k)
check(not np.array_equal(first[0][0], first[-1][0]), "the steps differ")

lut = GetColorTransferFunction("scalar")
lut.ApplyPreset("Viridis (matplotlib)", True)
colour, sampled = play("colour")
check(sampled == 0 and info("CachedSteps") == STEPS,
      "a colour-map edit keeps the steps (%d samplings)" % sampled)
check(not np.array_equal(colour[0][0], first[0][0]), "and recolours them")

pwf = GetOpacityTransferFunction("scalar")
pwf.Points = [pwf.Points[0], 0.0, 0.5, 0.0, pwf.Points[-4], 0.8, 0.5, 0.0]
opacity, sampled = play("opacity")
check(sampled == STEPS and not any(c for _, c in opacity),
      "an opacity edit empties them: each step is sampled again (%d samplings)" % sampled)

step_mib = bytes_kept / STEPS / 1048576
display.TimeStepCacheBudget = 2.5 * step_mib
play("budget")
kept, held = info("CachedSteps"), info("CachedStepBytes")
check(2 <= kept < STEPS and held <= 2.5 * step_mib * 1048576,
      "a budget of 2.5 steps (on average) keeps 2 or 3, within it (%d, %.1f MiB)" % (kept, held / 1048576))
scene.AnimationTime = STEPS - 2
Render(view)
check(info("StepFromCache") == 1, "a step used last is kept")
scene.AnimationTime = 0
Render(view)
check(info("StepFromCache") == 0, "the step used longest ago went first")
display.TimeStepCacheBudget = 0
play("none")
check(info("CachedSteps") == 0, "0 keeps nothing (%d)" % info("CachedSteps"))

display.TimeStepCacheBudget = 1024
display.Refine = 1
refined, sampled = play("refined")
again, sampled_again = play("refined-again")
check(sampled_again == STEPS and not any(c for _, c in again),
      "with Progressive Passes a script's step shown again is sampled again (%d)" % sampled_again)
for k in range(STEPS):
    check(np.array_equal(refined[k][0], again[k][0]),
          "step %d refined again: the first play's finished picture, pixel for pixel" % k)
if failures:
    print("FAIL %d check(s)" % len(failures))
    sys.exit(1)
print("PBVR_TIME_STEPS_OK")
