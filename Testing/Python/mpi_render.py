"""Run under `mpiexec -np N pvbatch mpi_render.py PLUGIN FILE.pvtu ARRAY SEED OUT.png`
by test_mpi.py: samples the pieces of each rank (EXACT, R = 32, P = 256,
an opacity ramp from 0 to 0.3), shows them with the PBVR representation
(shading off) and saves a 256 x 256 screenshot over black."""
import sys

from paraview.simple import *

plugin, path, array_name, seed, png = sys.argv[1:6]
LoadPlugin(plugin, remote=False, ns=globals())
reader = XMLPartitionedUnstructuredGridReader(FileName=[path])
reader.UpdatePipeline()
lo, hi = reader.PointData[array_name].GetRange()
pbvr = PBVRLayeredSampling(Input=reader)
pbvr.Scalars = ["POINTS", array_name]
pbvr.OpacityFunction = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, hi, 0.3, 0.5, 0])
lut = GetColorTransferFunction(array_name)
lut.RescaleTransferFunction(lo, hi)
pbvr.LookupTable = lut
pbvr.SamplingMethod = "Exact"
pbvr.RepeatLevel = 32
pbvr.ImageResolution = 256
pbvr.Seed = int(seed)
view = CreateRenderView()
view.ViewSize = [256, 256]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
display = Show(pbvr, view)
display.SetRepresentationType("PBVR")
display.Shading = 0
view.ResetCamera()
SaveScreenshot(png, view, ImageResolution=[256, 256])
Delete(view)
print("wrote " + png)
