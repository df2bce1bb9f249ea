"""What the GUI checks that compare pictures share (gui_composite_check.py,
gui_structured_check.py): the view's screenshot as numbers, how much of it
is lit, and the lines ctest matches, written to the process's stdout (the
GUI's Python shell captures print)."""
import os
import sys

import numpy
from paraview.simple import SaveScreenshot
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

OUT = os.environ["PBVR_GUI_DIR"]
os.makedirs(OUT, exist_ok=True)
write = sys.__stdout__.write


def shot(view, name, size=400):
    """A size x size screenshot of the view, kept in PBVR_GUI_DIR: RGB as floats (0 .. 255)."""
    path = os.path.join(OUT, name)
    SaveScreenshot(path, view, ImageResolution=[size, size])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)


def lit(picture):
    """The share of the pixels more than 8 levels from the background (the first pixel)."""
    return float((numpy.abs(picture - picture[0]).max(axis=1) > 8).mean())


def rmse(a, b):
    return float(numpy.sqrt(((a - b) ** 2).mean()))


def finish(failures, ok):
    """A PBVR_GUI_FAIL line for each failure, or the ok line."""
    for f in failures:
        write("PBVR_GUI_FAIL %s\n" % f)
    if not failures:
        write(ok + "\n")
    sys.__stdout__.flush()
