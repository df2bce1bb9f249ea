"""Run under `mpiexec -np N pvbatch mpi_render.py PLUGIN FILE ARRAY SEED OUT.png [MODES]`
by test_mpi.py (FILE a .pvtu) and test_composite_mpi.py (a .vtpc): samples the pieces of each rank (EXACT, R = 32, P = 256,
an opacity ramp from 0 to 0.3), shows them with the PBVR representation
(shading off) and saves a 256 x 256 screenshot over black. With "sphere",
an opaque sphere at the centre of the data (a Sphere source: its geometry
is made on rank 0 only) cuts through the particles. With "grid", the grid
itself is shown with the PBVR representation (no filter), which samples
each rank's pieces with the same settings and the array's own opacity
function set to the same ramp. With "nofxaa", the view's FXAA (ParaView's
default: on) is turned off. "gather" and "composite" force the
representation's Parallel Rendering; "budget" leaves it automatic with a
Gather Budget of 1 MiB (the particles are over it). "plane" adds an opaque
plane behind all the particles, facing the camera over the lower half of
the view, made only by the last rank (a programmable source that fills
only the last piece): where the particles are in front of it, every rank
holding every particle would composite the same mean depth over
different scenes, the tie that only the rank with the plane may win.
"gl" draws the passes with OpenGL (llvmpipe here) instead of the CPU.
"zoom" (with "grid") lets the view size the particles (Image Resolution 0),
draws the full view, then zooms 3 times about its centre, so the still
frame samples again for the view on every rank, and prints "view samplings
N side_min A side_max B". "defaultbudget" (with "grid") keeps the
representation's Particle Budget instead of none.
"progressive" (with "grid") keeps 2 passes by the Particle Budget and draws
RepeatLevel 48 progressively (Noise Target 0: all 48; with "target",
RepeatLevel 1024 and Noise Target 6: as many as the noise asks), and prints "progressive kept K drawn
D noise N refining F"; "oneshot" (with "grid") keeps and draws the 48 at
once.
"stats" prints one line: "stats most_held M total_held T particles N
composite_bytes B chose C reason WHY": the most particles a rank held to
draw and all ranks together, every rank's particles, the most bytes a
rank's compositing held, what the representation chose (0 one rank, 1
gather, 2 composite) and why. MODES joins them with '-' (sphere-nofxaa)."""
import sys

from paraview.simple import *

plugin, path, array_name, seed, png = sys.argv[1:6]
LoadPlugin(plugin, remote=False, ns=globals())
reader = OpenDataFile(path)  # a .pvtu, or a .vtpc (test_composite_mpi.py)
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
    display.ImageResolution = 0 if "zoom" in modes else 256
    if "defaultbudget" not in modes:
        display.ParticleBudget = 0
    display.Seed = int(seed)
else:
    display = Show(pbvr, view)
    display.SetRepresentationType("PBVR")
display.Shading = 0
if "progressive" in modes or "oneshot" in modes:
    display.RepeatLevel = 8
    display.Refine = 0
    Render(view)
    display.UpdatePropertyInformation()
    per_pass = display.GetProperty("ParticleCount").GetData() / 8.0
    display.RepeatLevel = 48
    display.ParticleBudget = 2.5 * per_pass if "progressive" in modes else 0
    display.Refine = 1 if "progressive" in modes else 0
    display.NoiseTarget = 6 if "target" in modes else 0
    if "target" in modes:
        display.RepeatLevel = 1024
if "gl" in modes:
    display.RenderPath = "OpenGL"
if "gather" in modes:
    display.ParallelRendering = "Gather"
if "composite" in modes:
    display.ParallelRendering = "Composite"
if "budget" in modes:
    display.GatherBudget = 1
if "plane" in modes or "plane0" in modes:
    b = reader.GetDataInformation().GetBounds()
    plane = ProgrammableSource(OutputDataSetType="vtkPolyData")
    plane.Script = """
from vtkmodules.vtkFiltersSources import vtkPlaneSource
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline
info = self.GetOutputInformation(0)
piece = info.Get(vtkStreamingDemandDrivenPipeline.UPDATE_PIECE_NUMBER())
pieces = info.Get(vtkStreamingDemandDrivenPipeline.UPDATE_NUMBER_OF_PIECES())
if piece == %d %% pieces:
    p = vtkPlaneSource()
    p.SetOrigin(%r, %r, %r)
    p.SetPoint1(%r, %r, %r)
    p.SetPoint2(%r, %r, %r)
    p.Update()
    self.GetOutput().ShallowCopy(p.GetOutput())
""" % ((0 if "plane0" in modes else -1),
       b[0] - 1, b[2] - 1, b[4] - 0.05 * (b[5] - b[4]),
       b[1] + 1, b[2] - 1, b[4] - 0.05 * (b[5] - b[4]),
       b[0] - 1, (b[2] + b[3]) / 2, b[4] - 0.05 * (b[5] - b[4]))
    plane_display = Show(plane, view)
    plane_display.AmbientColor = plane_display.DiffuseColor = [0.3, 0.3, 0.9]
if "sphere" in modes:
    b = reader.GetDataInformation().GetBounds()
    ball = Sphere(Center=[(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2],
                  Radius=0.15 * (b[1] - b[0]), ThetaResolution=32, PhiResolution=32)
    ball_display = Show(ball, view)
    ball_display.AmbientColor = ball_display.DiffuseColor = [0.2, 0.9, 0.3]
view.ResetCamera()
if "zoom" in modes:
    import math
    Render(view)
    cam = view.GetActiveCamera()
    cam.SetViewAngle(2 * math.degrees(math.atan(math.tan(math.radians(cam.GetViewAngle() / 2)) / 3)))
SaveScreenshot(png, view, ImageResolution=[256, 256])
if "zoom" in modes:
    display.UpdatePropertyInformation()
    sides = display.GetProperty("ParticlePixels").GetData()
    sys.__stdout__.write("view samplings %d side_min %.3f side_max %.3f\n" % (
        display.GetProperty("NumberOfSamplings").GetData(), sides[0], sides[1]))
    sys.__stdout__.flush()
if "progressive" in modes:
    display.UpdatePropertyInformation()
    value = lambda name: display.GetProperty(name).GetData()
    sys.__stdout__.write("progressive kept %d drawn %d noise %.6f refining %d\n" % (
        value("SampledRepeatLevel"), value("DrawnPasses"), value("NoiseLeft"), value("Refining")))
    sys.__stdout__.flush()
if "stats" in modes:
    display.UpdatePropertyInformation()
    value = lambda name: display.GetProperty(name).GetData()
    sys.__stdout__.write("stats most_held %d total_held %d particles %d composite_bytes %d chose %d reason %s\n" % (
        value("MostHeldParticles"), value("TotalHeldParticles"), value("ParticleCount"),
        value("LastCompositeBytes"), value("LastParallelRendering"), value("LastParallelReason")))
    sys.__stdout__.flush()
Delete(view)
print("wrote " + png)
