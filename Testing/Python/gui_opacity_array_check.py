"""Run from the GUI's Python shell by gui_opacity_array.xml (PBVR_STEP set
by the caller), on peak-16-position.vtu shown as PBVR and coloured by
position:
  - 'before': the display does not use a separate opacity array; a 400 x
    400 screenshot shows the picture (more than MIN_FILLED of its pixels
    lit): the whole box, its opacity following position;
  - 'separate', after "Use Separate Opacity Array" was ticked and "scalar"
    picked in the panel: the display's properties say so, and the picture
    changed accordingly: it differs from the one before by more than
    MIN_CHANGE (0-255 levels), fewer pixels are lit (the peak of scalar, not
    the box), its left half (low position) is bluer than its right, and it
    is ParaView's Volume's picture of the same display (the representation
    switched to Volume from here, same view) within MAX_RMSE_VOLUME.
Writes PBVR_GUI_OPACITY_<STEP>_OK or PBVR_GUI_FAIL lines to the process's
stdout (the shell captures print), which ctest matches."""
import os
import sys

import numpy
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # run by runpy from the shell
from pbvr_gui_shot import OUT, finish, lit, rmse, shot, write  # noqa: E402

MIN_FILLED = 0.02
MIN_CHANGE = 20.0
MAX_RMSE_VOLUME = 0.05 * 255
step = globals().get("PBVR_STEP", "before")
failures = []

view = GetActiveView()
source = FindSource("peak-16-position.vtu")
display = GetDisplayProperties(source, view) if source else None
state = (display.Representation, display.ColorArrayName[1], display.UseSeparateOpacityArray,
         display.OpacityArrayName[1]) if display else None


def halves(picture):
    """Blue minus red over the lit pixels of the picture's left and right halves."""
    image = picture.reshape(400, 400, 3)
    mask = numpy.abs(image - image[0, 0]).max(axis=2) > 8
    out = []
    for half in (slice(0, 200), slice(200, 400)):
        part, m = image[:, half], mask[:, half]
        out.append(float((part[..., 2] - part[..., 0])[m].mean()) if m.any() else 0.0)
    return out


if step == "before":
    if not state or state[:3] != ("PBVR", "position", 0):
        failures.append("peak-16-position.vtu shown as %s, coloured by %s, separate opacity array %s" % (
            state[:3] if state else None))
    else:
        display.SetScalarBarVisibility(view, False)
        picture = shot(view, "gui-opacity-before.png")
        filled = lit(picture)
        write("before: %.1f %% of the pixels lit\n" % (100 * filled))
        if filled <= MIN_FILLED:
            failures.append("the picture is empty (%.3f of the pixels lit)" % filled)
elif not state or state != ("PBVR", "position", 1, "scalar"):
    failures.append("after the tick and the pick: shown as %s, coloured by %s, separate opacity array %s, %s" % (
        state if state else (None,) * 4))
else:
    picture = shot(view, "gui-opacity-separate.png")
    reader = vtkPNGReader()
    reader.SetFileName(os.path.join(OUT, "gui-opacity-before.png"))
    reader.Update()
    before = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)
    change = rmse(picture, before)
    filled, filled_before = lit(picture), lit(before)
    left, right = halves(picture)
    display.SetRepresentationType("Volume")
    Render(view)
    volume = shot(view, "gui-opacity-volume.png")
    display.SetRepresentationType("PBVR")
    Render(view)
    against_volume = rmse(picture, volume)
    write("separate: %.1f %% of the pixels lit (%.1f %% before), RMSE %.2f levels against before, %.2f against "
          "Volume; blue - red %.1f left, %.1f right\n"
          % (100 * filled, 100 * filled_before, change, against_volume, left, right))
    if change <= MIN_CHANGE:
        failures.append("the picture did not change: RMSE %.2f levels against before" % change)
    if not MIN_FILLED < filled < filled_before:
        failures.append("%.3f of the pixels lit, against %.3f before" % (filled, filled_before))
    if not left > right + 20:
        failures.append("the colour does not follow position: blue - red %.1f left, %.1f right" % (left, right))
    if against_volume > MAX_RMSE_VOLUME:
        failures.append("RMSE %.2f levels against Volume's picture, above %.2f" % (against_volume, MAX_RMSE_VOLUME))
finish(failures, "PBVR_GUI_OPACITY_%s_OK" % step.upper())
