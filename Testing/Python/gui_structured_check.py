"""Run from the GUI's Python shell by gui_structured.xml, after a Wavelet
source (Sources > Alphabetical), Apply, "PBVR" picked in the representation
combo box and RTData in the Coloring one:
the source's output is image data, its display is PBVR coloured by RTData,
and a 400 x 400 screenshot shows the picture: more than MIN_FILLED of its
pixels differ from the background. A second Wavelet, coloured by RTData
before PBVR is picked (see below), gives the picture of the same cells
tetrahedralised (Tetrahedralize, shown in its place in the same view the
same way, with the Wavelet's unit distance) within MAX_RMSE (0-255 levels;
measured: identical). Writes
PBVR_GUI_STRUCTURED_OK or PBVR_GUI_FAIL lines to the process's stdout (the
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
source = FindSource("Wavelet1")
data = source.GetClientSideObject().GetOutputDataObject(0) if source else None
display = GetDisplayProperties(source, view) if source else None
coloured = display.ColorArrayName[1] if display else None
if not data or not data.IsA("vtkImageData") or display.Representation != "PBVR" or coloured != "RTData":
    failures.append("Wavelet1: %s shown as %s, coloured by %s" % (
        data.GetClassName() if data else None, display.Representation if display else None, coloured))
else:
    display.SetScalarBarVisibility(view, False)
    picture = shot(view, "gui-structured-wavelet.png")
    filled = lit(picture)
    if filled <= MIN_FILLED:
        failures.append("the picture is empty (%.3f of the pixels differ from the background)" % filled)
    # The particles of a grid coloured after PBVR is picked are sized for the
    # camera of that moment, not the one the first render then sets (so for
    # any grid: 2.74 M particles against 2.90 M for tets shown the same way):
    # the comparison shows a second Wavelet and its tets the same way, each
    # coloured before PBVR is picked, in the source's place.
    Hide(source, view)
    source = Wavelet()
    shown = Show(source, view)
    ColorBy(shown, ("POINTS", "RTData"))
    shown.SetRepresentationType("PBVR")
    Render(view)
    picture = shot(view, "gui-structured-wavelet-again.png")
    tets = Tetrahedralize(Input=source)
    Hide(source, view)
    unit = shown.ScalarOpacityUnitDistance
    shown = Show(tets, view)
    ColorBy(shown, ("POINTS", "RTData"))
    shown.SetRepresentationType("PBVR")
    # ParaView's default unit distance is the bounds' diagonal over the cube
    # root of the cell count, 5 tets a hexahedron: the Wavelet's, as Volume's.
    shown.ScalarOpacityUnitDistance = unit
    Render(view)
    same = shot(view, "gui-structured-tets.png")
    rmse_levels = rmse(picture, same)
    write("the Wavelet's picture: %.1f %% of the pixels lit; a second Wavelet's, RMSE %.3f levels against its tets'\n"
          % (100 * filled, rmse_levels))
    if rmse_levels > MAX_RMSE:
        failures.append("RMSE %.3f levels against the tetrahedralised Wavelet's picture, above %.1f" % (rmse_levels, MAX_RMSE))
finish(failures, "PBVR_GUI_STRUCTURED_OK")
