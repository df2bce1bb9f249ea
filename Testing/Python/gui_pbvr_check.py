"""The checks of the GUI test gui.pbvr, run from the GUI's Python shell by
gui_pbvr.xml after each step a person does:

  pick     "PBVR" picked in the representation toolbar's combo box
  invert   the Color Map Editor's "Invert the transfer functions" button
  preset   a preset chosen in the Choose Preset dialog (Inferno)
  opacity  "Rescale to custom range" (0.3 to 0.8): rescales the colour map and
           the opacity function; the last step

The XML runs it as runpy.run_path(this file, init_globals={"PBVR_STEP": step}).
Each step asserts that the representation is PBVR, that the view is not empty
(a 400x400 screenshot differs from the background in more than
MIN_FILLED of its pixels) and what the step must do:
  invert, preset: the colour map changed as asked, the picture changed and
                  NumberOfSamplings did not (a colour edit only redraws);
  opacity:        the opacity function's range is the one typed in, the
                  picture changed, NumberOfSamplings grew by exactly 1, and
                  the screenshot matches the baseline (PBVR_GUI_BASELINE:
                  Testing/Data/Baseline/gui-spx-pbvr.png for spx.vtu,
                  gui-synthetic-pbvr.png for make_meshes.py's peak-16.vtu) within an RMSE of MAX_BASELINE_RMSE (0-255 levels, RGB); a
                  missing baseline fails (PBVR_GUI_WRITE_BASELINE=1 in the
                  environment writes it from a run whose other checks pass).
The source is the file PBVR_GUI_DATA opened (named after it, as the GUI
names it), coloured by PBVR_GUI_ARRAY (density: SPX's; scalar: the synthetic
mesh's). State between the steps is in PBVR_GUI_DIR/state.json (made by
gui_pbvr_setup.py). Output, to the process's stdout (the shell captures
print): "PBVR_GUI_FAIL ..." for each failed check, "PBVR_GUI_PBVR_OK" once at
the end when every check of every step passed.

The screenshots are taken at a fixed 400x400: the representation samples at
the view's height, so a screenshot samples again (at 400), and each step then
renders the view at its own size again (sampling at its height again) before
it records NumberOfSamplings, so that the count the next step reads is what
the GUI edit alone did.
"""
import json
import os
import shutil
import sys
import time
import traceback

import numpy
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

SIZE = [400, 400]
MIN_FILLED = 0.02        # share of the pixels that must differ from the background
MIN_CHANGED = 0.01       # share of the pixels that an edit must change
PIXEL_TOLERANCE = 8      # a pixel differs when a channel differs by more than this
MAX_BASELINE_RMSE = 3.0  # against the baseline, 0-255 levels over R, G, B
CUSTOM_RANGE = (0.3, 0.8)  # what gui_pbvr.xml types into the rescale dialog
PRESET = "Inferno (matplotlib)"

step = globals().get("PBVR_STEP", "?")
out_dir = os.environ["PBVR_GUI_DIR"]
state_path = os.path.join(out_dir, "state.json")
baseline = os.environ["PBVR_GUI_BASELINE"]
source_name = os.path.basename(os.environ["PBVR_GUI_DATA"])
array_name = os.environ.get("PBVR_GUI_ARRAY", "density")
write = sys.__stdout__.write
failures = []


def fail(why):
    failures.append(why)
    write("PBVR_GUI_FAIL %s: %s\n" % (step, why))
    sys.__stdout__.flush()


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    image = r.GetOutput()
    w, h, _ = image.GetDimensions()
    a = vtk_to_numpy(image.GetPointData().GetScalars())
    return a.reshape(h, w, -1)[:, :, :3].astype(numpy.int32)


def filled(a):
    """The share of pixels that differ from the background (the colour of the
    top-right corner; the orientation axes are at the bottom left)."""
    background = a[-1, -1]
    return float((numpy.abs(a - background).max(axis=2) > PIXEL_TOLERANCE).mean())


def changed(a, b):
    return float((numpy.abs(a - b).max(axis=2) > PIXEL_TOLERANCE).mean())


def rmse(a, b):
    return float(numpy.sqrt(((a - b) ** 2).mean()))


def samplings(display):
    display.UpdatePropertyInformation()
    return int(display.GetProperty("NumberOfSamplings").GetData())


def colours(points):
    """RGBPoints without their x: the colours in order."""
    return [tuple(points[i + 1:i + 4]) for i in range(0, len(points), 4)]


def close(a, b, tol=1e-6):
    return len(a) == len(b) and all(abs(x - y) <= tol for p, q in zip(a, b) for x, y in zip(p, q))


def check():
    with open(state_path) as f:
        state = json.load(f)
    previous = state["steps"][-1] if state["steps"] else None
    view = GetActiveView()
    source = FindSource(source_name)
    if view is None or source is None:
        fail("no render view or no %s source" % source_name)
        return state
    display = GetDisplayProperties(source, view)
    lut = GetColorTransferFunction(array_name)
    pwf = GetOpacityTransferFunction(array_name)

    if display.Representation != "PBVR":
        fail("the representation is %s, not PBVR" % display.Representation)
    if list(display.ColorArrayName) != ["POINTS", array_name]:
        fail("the display is coloured by %s, not %s" % (list(display.ColorArrayName), array_name))

    t0 = time.time()
    Render(view)  # what the GUI edit asked for, at the view's own size
    n_before = samplings(display)
    shot = os.path.join(out_dir, "gui-pbvr-%d-%s.png" % (len(state["steps"]) + 1, step))
    SaveScreenshot(shot, view, ImageResolution=SIZE, TransparentBackground=0)
    Render(view)  # back to the view's own size (samples again at its height)
    n_after = samplings(display)
    seconds = time.time() - t0
    picture = read_png(shot)
    share = filled(picture)
    rgb = list(lut.RGBPoints)
    opacity = list(pwf.Points)
    record = {"step": step, "shot": shot, "n_before": n_before, "n_after": n_after,
              "filled": share, "rgb": rgb, "opacity": opacity, "seconds": seconds}
    note = "samplings %d (%d after the screenshot and the redraw), filled %.3f" % (
        n_before, n_after, share)

    if share <= MIN_FILLED:
        fail("the view is empty: %.4f of the 400x400 screenshot differs from the background "
             "(at least %.2f wanted; %s)" % (share, MIN_FILLED, shot))
    if picture.shape[:2] != (SIZE[1], SIZE[0]):
        fail("the screenshot is %dx%d" % (picture.shape[1], picture.shape[0]))

    if step == "pick":
        if n_before < 1:
            fail("picking PBVR did not sample the grid (NumberOfSamplings %d)" % n_before)
    elif previous is None:
        fail("no earlier step recorded in %s" % state_path)
    else:
        moved = changed(picture, read_png(previous["shot"]))
        note += ", changed %.3f, RMSE %.2f to the previous step" % (
            moved, rmse(picture, read_png(previous["shot"])))
        if moved <= MIN_CHANGED:
            fail("the picture did not change: %.4f of its pixels differ from %s's" % (
                moved, previous["step"]))
        if step == "invert":
            if not close(colours(rgb), colours(previous["rgb"])[::-1]):
                fail("the colour map is not the inverse of the previous one: %s then %s" % (
                    previous["rgb"], rgb))
        if step == "preset":
            probe = GetColorTransferFunction("PBVRGuiPresetProbe")
            probe.ApplyPreset(PRESET, True)
            if not close(colours(rgb), colours(list(probe.RGBPoints)), 1e-4):
                fail("the colour map is not %s's" % PRESET)
        if step in ("invert", "preset"):
            if opacity != previous["opacity"]:
                fail("a colour edit changed the opacity function: %s then %s" % (
                    previous["opacity"], opacity))
            if n_before != previous["n_after"]:
                fail("a colour edit sampled again: NumberOfSamplings %d then %d" % (
                    previous["n_after"], n_before))
        if step == "opacity":
            xs = opacity[0::4]
            if abs(min(xs) - CUSTOM_RANGE[0]) > 1e-6 or abs(max(xs) - CUSTOM_RANGE[1]) > 1e-6:
                fail("the opacity function spans %s to %s, not %s" % (min(xs), max(xs), CUSTOM_RANGE))
            if n_before != previous["n_after"] + 1:
                fail("the opacity edit should sample exactly once: NumberOfSamplings %d then %d" % (
                    previous["n_after"], n_before))
    state["steps"].append(record)
    write("PBVR_GUI_STEP %s: %s, %.1f s\n" % (step, note, seconds))

    if step == "opacity":
        others = state["failures"] + failures
        if os.path.isfile(baseline):
            reference = read_png(baseline)
            if reference.shape != picture.shape:
                fail("the baseline %s is %s, the screenshot %s" % (baseline, reference.shape, picture.shape))
            else:
                e = rmse(picture, reference)
                write("PBVR_GUI_STEP baseline: RMSE %.3f (at most %.1f) to %s\n" % (
                    e, MAX_BASELINE_RMSE, baseline))
                if e > MAX_BASELINE_RMSE:
                    fail("the picture differs from the baseline %s: RMSE %.3f > %.1f (%s)" % (
                        baseline, e, MAX_BASELINE_RMSE, shot))
        elif os.environ.get("PBVR_GUI_WRITE_BASELINE") == "1" and not others:
            os.makedirs(os.path.dirname(baseline), exist_ok=True)
            shutil.copyfile(shot, baseline)
            write("PBVR_GUI_STEP baseline: wrote %s from this run (PBVR_GUI_WRITE_BASELINE=1)\n" % baseline)
        else:
            fail("no baseline at %s (this run's picture: %s; PBVR_GUI_WRITE_BASELINE=1 writes it "
                 "from a run whose other checks pass)" % (baseline, shot))
    return state


try:
    state = check()
except Exception:
    fail("exception: " + traceback.format_exc().replace("\n", " | "))
    with open(state_path) as f:
        state = json.load(f)
state["failures"] += failures
with open(state_path, "w") as f:
    json.dump(state, f, indent=1)
if step == "opacity" and not state["failures"]:
    write("PBVR_GUI_PBVR_OK: %s\n" % ", ".join(
        "%s %d samplings" % (s["step"], s["n_before"]) for s in state["steps"]))
sys.__stdout__.flush()
