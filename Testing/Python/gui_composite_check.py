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

from paraview.simple import *

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # run by runpy from the shell
from pbvr_gui_shot import finish, lit, rmse, shot, write  # noqa: E402

MIN_FILLED = 0.02
MAX_RMSE = 1.0
failures = []


view = GetActiveView()
source = FindSource("peak-16.vtpc")
data = source.GetClientSideObject().GetOutputDataObject(0) if source else None
display = GetDisplayProperties(source, view) if source else None
if not data or not data.IsA("vtkPartitionedDataSetCollection") or display.Representation != "PBVR":
    failures.append("peak-16.vtpc: %s shown as %s" % (data.GetClassName() if data else None,
                                                      display.Representation if display else None))
else:
    display.SetScalarBarVisibility(view, False)
    picture = shot(view, "gui-composite-vtpc.png")
    filled = lit(picture)
    if filled <= MIN_FILLED:
        failures.append("the picture is empty (%.3f of the pixels differ from the background)" % filled)
    grid = XMLUnstructuredGridReader(FileName=[os.path.join(os.path.dirname(source.FileName[0]), "peak-16.vtu")])
    Hide(source, view)
    plain = Show(grid, view)
    ColorBy(plain, ("POINTS", "scalar"))
    plain.SetRepresentationType("PBVR")
    Render(view)  # sampled at the view's size first, as the .vtpc was
    one = shot(view, "gui-composite-vtu.png")
    rmse_levels = rmse(picture, one)
    write("the .vtpc picture: %.1f %% of the pixels lit, RMSE %.3f levels against the grid's\n" % (100 * filled, rmse_levels))
    if rmse_levels > MAX_RMSE:
        failures.append("RMSE %.3f levels against the plain grid's picture, above %.1f" % (rmse_levels, MAX_RMSE))
finish(failures, "PBVR_GUI_COMPOSITE_OK")
