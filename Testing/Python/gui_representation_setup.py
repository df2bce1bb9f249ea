"""Set-up of the GUI representation test (paraview --script): a
tetrahedralised Wavelet sampled by the PBVR filter, shown as a Surface, the
filter active, so that gui_representation.xml can pick "PBVR" in the
representation toolbar's combo box."""
from paraview.simple import *

wavelet = Wavelet(WholeExtent=[-8, 8, -8, 8, -8, 8])
tets = Tetrahedralize(Input=wavelet)
tets.UpdatePipeline()
lo, hi = tets.PointData["RTData"].GetRange()
pwf = GetOpacityTransferFunction("RTData")
pwf.Points = [lo, 0, 0.5, 0, hi, 0.4, 0.5, 0]
pbvr = PBVRLayeredSampling(Input=tets)
pbvr.Scalars = ["POINTS", "RTData"]
pbvr.OpacityFunction = pwf
pbvr.LookupTable = GetColorTransferFunction("RTData")
pbvr.RepeatLevel = 16
view = GetActiveViewOrCreate("RenderView")
Show(pbvr, view)
SetActiveSource(pbvr)
Render(view)
