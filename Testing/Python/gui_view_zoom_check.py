"""Run from the GUI's Python shell by gui_view_zoom.xml after each mouse
gesture (`step` is given by the caller). It reads, never sets, the display:
  picked   PBVR drew the grid (NumberOfSamplings 1 or more, pixels lit);
  orbited  the left-button drag turned the camera and sampled nothing: the
           particles are reused;
  zoomed   the right-button drag zoomed in (the camera nearer the data), the still
           frame at the release sampled again for the view: one more
           sampling, its reason the particles' size, the particles in view
           0.7 to 1.5 pixels, part of the cells left out.
A screenshot of the view is kept at each step (PBVR_GUI_DIR). Writes
PBVR_GUI_VIEW_OK after the last step, or PBVR_GUI_FAIL with the reason, to
the process's stdout for ctest; the state between steps is kept in the
shell's own namespace (`builtins`)."""
import builtins
import math
import os
import sys
import traceback

import numpy
from paraview.simple import GetActiveSource, GetActiveView, GetDisplayProperties, SaveScreenshot
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def say(text):
    sys.__stdout__.write(text + "\n")
    sys.__stdout__.flush()


def check():
    view = GetActiveView()
    display = GetDisplayProperties(GetActiveSource(), view)
    display.UpdatePropertyInformation()
    n = int(display.GetProperty("NumberOfSamplings").GetData())
    sides = list(display.GetProperty("ParticlePixels").GetData())
    reason = display.GetProperty("LastSamplingReason").GetData()
    fraction = float(display.GetProperty("SampledCellFraction").GetData())
    cam = view.GetActiveCamera()
    b = GetActiveSource().GetDataInformation().GetBounds()
    centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    distance = math.dist(cam.GetPosition(), centre)  # ParaView zooms towards the mouse
    state = getattr(builtins, "_pbvr_gui_view", {})
    problems = []
    if step == "picked":  # noqa: F821 (given by runpy)
        if n < 1:
            problems.append("picking PBVR sampled nothing")
    elif step == "zoomed":  # noqa: F821
        if not distance < 0.6 * state["distance"]:
            problems.append("the drag did not zoom in (distance %.3g from %.3g)" % (distance, state["distance"]))
        if n != state["n"] + 1:
            problems.append("NumberOfSamplings went from %d to %d, not up by one" % (state["n"], n))
        if "pixels" not in reason:
            problems.append("the reason is '%s'" % reason)
        if not (0.7 <= sides[0] <= sides[1] <= 1.5):
            problems.append("particles of %.2f to %.2f pixels" % tuple(sides))
        if not fraction < 1.0:
            problems.append("no cell was left out")
    elif step == "orbited":  # noqa: F821
        if cam.GetPosition() == state["position"]:
            problems.append("the drag did not move the camera")
        if n != state["n"]:
            problems.append("the orbit sampled again (%s)" % reason)
    shot = os.path.join(os.environ["PBVR_GUI_DIR"], "gui-view-%s.png" % step)  # noqa: F821
    SaveScreenshot(shot, view, TransparentBackground=0)
    reader = vtkPNGReader()
    reader.SetFileName(shot)
    reader.Update()
    image = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
    lit = int(numpy.any(image != image[0], axis=1).sum())
    if lit < 1000:
        problems.append("only %d pixels differ from the background" % lit)
    builtins._pbvr_gui_view = {"n": n, "distance": distance, "position": cam.GetPosition()}
    if problems:
        say("PBVR_GUI_FAIL %s: %s" % (step, "; ".join(problems)))  # noqa: F821
        return
    say("%s: NumberOfSamplings %d (%s), particles %.2f to %.2f pixels, cells sampled %.3f, camera distance %.3g, %d pixels lit"
        % (step, n, reason, sides[0], sides[1], fraction, distance, lit))  # noqa: F821
    if step == "zoomed":  # noqa: F821
        say("PBVR_GUI_VIEW_OK")


try:
    check()
except Exception:  # the shell would keep it to itself: say it where ctest looks
    say("PBVR_GUI_FAIL " + traceback.format_exc().replace("\n", " | "))
