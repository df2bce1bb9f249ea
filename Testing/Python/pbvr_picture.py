"""The main job: show a mesh with the PBVR representation and write a PNG.

  pvbatch pbvr_picture.py PLUGIN.so OUT.png [FILE [ARRAY]] [--method M] [--repeat R] [--resolution P]
                          [--everywhere]

Without FILE it shows the embedded default: the Marschner-Lobb function
(f_M = 6, a = 0.25) on a 48^3 grid over [-1, 1]^3, tetrahedralised.

What a user gets with every default: the grid coloured by the array (its
colour map and opacity function are ParaView's defaults for the array: Cool
to Warm, and an opacity ramp from 0 to 1 over the array's range), the
representation set to PBVR, nothing else. It prints the time of the first
picture (the passes the budget keeps) and of the finished one (the
progressive passes drawn until the noise target is met), the passes drawn
and the noise left; the PNG is the finished picture. --method, --repeat and
--resolution set the representation's SamplingMethod, RepeatLevel and
ImageResolution (default: the view's height) when given; --everywhere
turns Refine By Region off (every progressive pass over the whole
picture). The view is 512 x 512 (or P x P with --resolution).
"""
import argparse
import time

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("plugin")
parser.add_argument("out")
parser.add_argument("file", nargs="?")
parser.add_argument("array", nargs="?")
parser.add_argument("--method", choices=["Layered", "Exact", "Previous", "Metropolis"])
parser.add_argument("--repeat", type=int)
parser.add_argument("--resolution", type=int)
parser.add_argument("--everywhere", action="store_true")
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())


def marschner_lobb(n=48):
    """The embedded default: Marschner-Lobb on n^3 cubes, as tets."""
    img = vtkImageData()
    img.SetDimensions(n + 1, n + 1, n + 1)
    img.SetOrigin(-1, -1, -1)
    img.SetSpacing(2.0 / n, 2.0 / n, 2.0 / n)
    g = np.linspace(-1, 1, n + 1)
    z, y, x = np.meshgrid(g, g, g, indexing="ij")
    r = np.sqrt(x * x + y * y)
    v = (1 - np.sin(np.pi * z / 2) + 0.25 * (1 + np.cos(2 * np.pi * 6 * np.cos(np.pi * r / 2)))) / 2.5
    a = numpy_to_vtk(v.ravel().astype(np.float32), deep=True)
    a.SetName("MarschnerLobb")
    img.GetPointData().SetScalars(a)
    src = TrivialProducer()
    src.GetClientSideObject().SetOutput(img)
    return Tetrahedralize(Input=src), "MarschnerLobb"


if args.file:
    source = OpenDataFile(args.file)
    if source is None:
        raise SystemExit("pbvr_picture.py: ParaView has no reader for %s" % args.file)
    source.UpdatePipeline()
    arrays = source.PointData.keys() or source.CellData.keys()
    if not arrays:
        raise SystemExit("pbvr_picture.py: %s has no point or cell array to show" % args.file)
    def varies(name):
        data = source.PointData if name in source.PointData.keys() else source.CellData
        lo, hi = data[name].GetRange()
        return hi > lo
    array = args.array or next((a for a in arrays if varies(a)), arrays[0])
else:
    source, array = marschner_lobb()
t_open = time.time()
source.UpdatePipeline()
association = "POINTS" if array in source.PointData.keys() else "CELLS"
if array not in source.PointData.keys() and array not in source.CellData.keys():
    raise SystemExit("pbvr_picture.py: no array %s (point arrays: %s; cell arrays: %s)"
                     % (array, ", ".join(source.PointData.keys()), ", ".join(source.CellData.keys())))
cells = source.GetDataInformation().GetNumberOfCells()

P = args.resolution or 512
view = CreateRenderView()
view.ViewSize = [P, P]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.15]
display = Show(source, view)
ColorBy(display, (association, array))
display.RescaleTransferFunctionToDataRange(True)
display.SetRepresentationType("PBVR")
if args.method:
    display.SamplingMethod = args.method
if args.repeat:
    display.RepeatLevel = args.repeat
if args.resolution:
    display.ImageResolution = args.resolution
if args.everywhere:
    display.RefineByRegion = 0
bounds = source.GetDataInformation().GetBounds()
centre = [0.5 * (bounds[2 * k] + bounds[2 * k + 1]) for k in range(3)]
view.CameraFocalPoint = centre
view.CameraPosition = [centre[0] + 0.6, centre[1] - 1.2, centre[2] + 0.8]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
# The first picture (the kept passes alone), then the finished one: the
# progressive passes added to it until the noise target is met.
t0 = time.time()
display.Refine = 0
Render(view)
first = time.time() - t0
display.UpdatePropertyInformation()
get = lambda name: display.GetProperty(name).GetData()
print("%s: %d cells, %s by %s, %s sampling, %d passes kept of at most %d, P = %d: %d particles; "
      "first picture %.2f s from Show (frame %.2f s)"
      % (args.file or "Marschner-Lobb 48^3 (embedded)", cells, association.lower(), array,
         display.SamplingMethod, get("SampledRepeatLevel"), display.RepeatLevel,
         get("SampledImageResolution"), get("ParticleCount"), first, get("LastRenderSeconds")))
display.Refine = 1
Render(view)
finished = time.time() - t0
display.UpdatePropertyInformation()
print("finished picture %.2f s from Show: %d passes drawn, noise left %.2f levels (target %.1f)"
      % (finished, get("DrawnPasses"), get("NoiseLeft"), display.NoiseTarget))
t0 = time.time()
SaveScreenshot(args.out, view, ImageResolution=[P, P])
print("wrote %s (%d x %d; screenshot %.2f s)" % (args.out, P, P, time.time() - t0))
Delete(view)
