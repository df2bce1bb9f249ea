"""Run from the GUI's Python shell by gui_sampling_method.xml after each
click on the Sampling Method combo box (`expected` and `last` are given by
the caller): the display's SamplingMethod is the one clicked, each click
sampled the grid again (NumberOfSamplings grew by one), and the picture
shows particles. The count between calls is kept in the shell's own
namespace (`builtins`). Writes PBVR_GUI_SAMPLING_OK after the last step, or
PBVR_GUI_FAIL with the reason, to the process's stdout for ctest."""
import builtins
import sys
import traceback

import os

import numpy
from paraview.simple import GetActiveSource, GetActiveView, GetDisplayProperties, Render, SaveScreenshot
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def check():
    source = GetActiveSource()
    view = GetActiveView()
    display = GetDisplayProperties(source, view)
    Render(view)
    display.UpdatePropertyInformation()
    n = int(display.GetProperty("NumberOfSamplings").GetData())
    before = getattr(builtins, "_pbvr_gui_samplings", None)
    problems = []
    if display.SamplingMethod != expected:  # noqa: F821 (given by runpy)
        problems.append("SamplingMethod is %s, not %s" % (display.SamplingMethod, expected))  # noqa: F821
    if before is not None and n != before + 1:
        problems.append("NumberOfSamplings went from %d to %d, not up by one" % (before, n))
    if before is None and n < 1:
        problems.append("picking PBVR sampled nothing (NumberOfSamplings %d)" % n)
    shot = os.path.join(os.environ["PBVR_GUI_DIR"], "gui-pbvr-method-%d.png" % n)
    SaveScreenshot(shot, view, TransparentBackground=0)  # the view's own size: no new sampling
    reader = vtkPNGReader()
    reader.SetFileName(shot)
    reader.Update()
    image = vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
    lit = int(numpy.any(image != image[0], axis=1).sum())  # the corner is background
    if lit < 1000:
        problems.append("only %d pixels differ from the background" % lit)
    builtins._pbvr_gui_samplings = n
    if problems:
        sys.__stdout__.write("PBVR_GUI_FAIL %s: %s\n" % (expected, "; ".join(problems)))  # noqa: F821
    else:
        sys.__stdout__.write("sampling method %s: NumberOfSamplings %d, %d pixels lit\n" % (expected, n, lit))  # noqa: F821
        if globals().get("last"):
            sys.__stdout__.write("PBVR_GUI_SAMPLING_OK\n")
    sys.__stdout__.flush()


try:
    check()
except Exception:  # the shell would keep it to itself: say it where ctest looks
    sys.__stdout__.write("PBVR_GUI_FAIL " + traceback.format_exc().replace("\n", " | ") + "\n")
    sys.__stdout__.flush()
