"""Run from the GUI's Python shell by gui_composite.xml, after File > Open of
peak-16.vtpc, Apply and "PBVR" picked in the combo box: the reader's output
is a partitioned dataset collection, its display is PBVR, and a 400 x 400
screenshot shows the picture: more than MIN_FILLED of its pixels differ from
the background, and it is the picture of the same mesh as one grid
(peak-16.vtu, shown in its place in the same view with the same defaults,
rendered at the view's size before the screenshot as the .vtpc was)
within MAX_RMSE (0-255 levels; measured: identical). Writes
PBVR_GUI_COMPOSITE_OK or PBVR_GUI_FAIL lines to the process's stdout (the
shell captures print), which ctest matches."""
import os
import sys

import numpy
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

MIN_FILLED = 0.02
MAX_RMSE = 1.0
out = os.environ["PBVR_GUI_DIR"]
os.makedirs(out, exist_ok=True)
write = sys.__stdout__.write
failures = []


def shot(name):
    path = os.path.join(out, name)
    SaveScreenshot(path, view, ImageResolution=[400, 400])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float)


view = GetActiveView()
source = FindSource("peak-16.vtpc")
data = source.GetClientSideObject().GetOutputDataObject(0) if source else None
display = GetDisplayProperties(source, view) if source else None
if not data or not data.IsA("vtkPartitionedDataSetCollection") or display.Representation != "PBVR":
    failures.append("peak-16.vtpc: %s shown as %s" % (data.GetClassName() if data else None,
                                                      display.Representation if display else None))
else:
    display.SetScalarBarVisibility(view, False)
    picture = shot("gui-composite-vtpc.png")
    filled = (numpy.abs(picture - picture[0]).max(axis=1) > 8).mean()
    if filled <= MIN_FILLED:
        failures.append("the picture is empty (%.3f of the pixels differ from the background)" % filled)
    grid = XMLUnstructuredGridReader(FileName=[os.path.join(os.path.dirname(source.FileName[0]), "peak-16.vtu")])
    Hide(source, view)
    plain = Show(grid, view)
    ColorBy(plain, ("POINTS", "scalar"))
    plain.SetRepresentationType("PBVR")
    Render(view)  # sampled at the view's size first, as the .vtpc was
    one = shot("gui-composite-vtu.png")
    rmse = float(numpy.sqrt(((picture - one) ** 2).mean()))
    write("the .vtpc picture: %.1f %% of the pixels lit, RMSE %.3f levels against the grid's\n" % (100 * filled, rmse))
    if rmse > MAX_RMSE:
        failures.append("RMSE %.3f levels against the plain grid's picture, above %.1f" % (rmse, MAX_RMSE))
for f in failures:
    write("PBVR_GUI_FAIL %s\n" % f)
if not failures:
    write("PBVR_GUI_COMPOSITE_OK\n")
sys.__stdout__.flush()
