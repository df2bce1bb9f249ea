"""Run under `mpiexec -np N pvbatch mpi_render.py PLUGIN FILE.pvtu ARRAY SEED OUT.png [MODES]`
by test_mpi.py: samples the pieces of each rank (EXACT, R = 32, P = 256,
an opacity ramp from 0 to 0.3), shows them with the PBVR representation
(shading off) and saves a 256 x 256 screenshot over black. With "sphere",
an opaque sphere at the centre of the data (a Sphere source: its geometry
is made on rank 0 only) cuts through the particles. With "grid", the grid
itself is shown with the PBVR representation (no filter), which samples
each rank's pieces with the same settings and the array's own opacity
function set to the same ramp. With "nofxaa", the view's FXAA (ParaView's
default: on) is turned off. MODES joins them with '-' (sphere-nofxaa)."""
import sys

from paraview.simple import *

plugin, path, array_name, seed, png = sys.argv[1:6]
LoadPlugin(plugin, remote=False, ns=globals())
reader = XMLPartitionedUnstructuredGridReader(FileName=[path])
reader.UpdatePipeline()
lo, hi = reader.PointData[array_name].GetRange()
modes = set(sys.argv[6].split("-")) if len(sys.argv) > 6 else set()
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
if "nofxaa" in modes:
    view.UseFXAA = 0
if "grid" in modes:
    display = Show(reader, view)
    ColorBy(display, ("POINTS", array_name))
    GetOpacityTransferFunction(array_name).Points = [lo, 0, 0.5, 0, hi, 0.3, 0.5, 0]
    lut.RescaleTransferFunction(lo, hi)
    display.SetRepresentationType("PBVR")
    display.SamplingMethod = "Exact"
    display.RepeatLevel = 32
    display.ImageResolution = 256
    display.ParticleBudget = 0
    display.Seed = int(seed)
else:
    display = Show(pbvr, view)
    display.SetRepresentationType("PBVR")
display.Shading = 0
if "sphere" in modes:
    b = reader.GetDataInformation().GetBounds()
    ball = Sphere(Center=[(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2],
                  Radius=0.15 * (b[1] - b[0]), ThetaResolution=32, PhiResolution=32)
    ball_display = Show(ball, view)
    ball_display.AmbientColor = ball_display.DiffuseColor = [0.2, 0.9, 0.3]
view.ResetCamera()
SaveScreenshot(png, view, ImageResolution=[256, 256])
Delete(view)
print("wrote " + png)
