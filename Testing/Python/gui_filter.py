"""Run inside the ParaView GUI (paraview --plugins=PBVR --script=gui_filter.py --exit).

Checks that the plugin's filter is in the Filters menu under "PBVR", applies
it to a tetrahedralised Wavelet coloured by RTData, with the opacity function
that the GUI's color map editor edits for RTData, shows the result, edits
that function and checks the filter re-executes; shows the particles with
the PBVR representation. Prints PBVR_GUI_OK, or
PBVR_GUI_FAIL with the reason (ctest matches the output: paraview exits 0
either way).
"""
from paraview.simple import *
from paraview import servermanager as sm


def fail(why):
    print("PBVR_GUI_FAIL " + why)
    raise SystemExit(1)


proto = sm.ProxyManager().SMProxyManager.GetPrototypeProxy("filters", "PBVRLayeredSampling")
if proto is None:
    fail("the filter is not registered")
menu = proto.GetHints().FindNestedElementByName("ShowInMenu") if proto.GetHints() else None
if menu is None or menu.GetAttribute("category") != "PBVR":
    fail("the filter is not in the Filters menu's PBVR category")

wavelet = Wavelet(WholeExtent=[-8, 8, -8, 8, -8, 8])
tets = Tetrahedralize(Input=wavelet)
view = GetActiveViewOrCreate("RenderView")
display = Show(tets, view)
ColorBy(display, ("POINTS", "RTData"))
lut = GetColorTransferFunction("RTData")
pwf = GetOpacityTransferFunction("RTData")  # what the color map editor edits
lo, hi = tets.PointData["RTData"].GetRange()
c = 0.5 * (lo + hi)
pwf.Points = [lo, 0, 0.5, 0, c - 2, 0, 0.5, 0, c, 0.8, 0.5, 0, c + 2, 0, 0.5, 0, hi, 0, 0.5, 0]
pbvr = PBVRLayeredSampling(Input=tets)
pbvr.Scalars = ["POINTS", "RTData"]
pbvr.OpacityFunction = pwf
pbvr.LookupTable = lut
pbvr.RepeatLevel = 16
shown = Show(pbvr, view)
Hide(tets, view)
# What the representation combo box does (pqDisplayRepresentationWidget sets
# the type through vtkSMPVRepresentationProxy::SetRepresentationType).
if "PBVR" not in shown.GetProperty("Representation").Available:
    fail("'PBVR' is not in the representation combo box")
shown.SetRepresentationType("PBVR")
Render(view)
if shown.Representation != "PBVR":
    fail("the PBVR representation was not applied")
first = pbvr.GetDataInformation().GetNumberOfPoints()
if first <= 0:
    fail("no particles")
pwf.Points = [lo, 0, 0.5, 0, c - 6, 0, 0.5, 0, c, 0.8, 0.5, 0, c + 6, 0, 0.5, 0, hi, 0, 0.5, 0]
Render(view)
second = pbvr.GetDataInformation().GetNumberOfPoints()
if not second > 2 * first:
    fail("editing the opacity function did not re-execute the filter (%d then %d)" % (first, second))
print("PBVR_GUI_OK %d then %d particles, shown as %s" % (first, second, shown.Representation))
