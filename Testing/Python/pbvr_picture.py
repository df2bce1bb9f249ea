"""The main job: sample a mesh with the PBVR filter and write a PNG.

  pvbatch pbvr_picture.py PLUGIN.so OUT.png [FILE [ARRAY]] [--method M] [--repeat R] [--resolution P]

Without FILE it samples the embedded default: the Marschner-Lobb function
(f_M = 6, a = 0.25) on a 48^3 grid over [-1, 1]^3, tetrahedralised. The
transfer function is a sharp opacity peak (alpha 0.95, 3 % of the range wide)
at the middle of the array's range, over the Jet colour map.

The particles are shown with the PBVR representation (vtkPBVRParticleMapper:
the mean of the R passes, accumulated in floating point) over a dark
background, in a P x P view reset on the data, and saved with
SaveScreenshot.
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
parser.add_argument("--method", default="Exact", choices=["Layered", "Exact", "Previous", "Metropolis"])
parser.add_argument("--repeat", type=int, default=144)
parser.add_argument("--resolution", type=int, default=512)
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
    reader = OpenDataFile(args.file)
    array = args.array or reader.PointData.keys()[0]
    source = reader
else:
    source, array = marschner_lobb()
source.UpdatePipeline()
lo, hi = source.PointData[array].GetRange()
c, w = 0.5 * (lo + hi), 0.03 * (hi - lo)
pwf = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, c - w / 2, 0, 0.5, 0, c, 0.95, 0.5, 0,
                                      c + w / 2, 0, 0.5, 0, hi, 0, 0.5, 0])
lut = GetColorTransferFunction(array)
lut.ApplyPreset("Jet", True)
lut.RescaleTransferFunction(lo, hi)

pbvr = PBVRLayeredSampling(Input=source)
pbvr.Scalars = ["POINTS", array]
pbvr.OpacityFunction = pwf
pbvr.LookupTable = lut
pbvr.SamplingMethod = args.method
pbvr.RepeatLevel = args.repeat
pbvr.ImageResolution = args.resolution
t0 = time.time()
pbvr.UpdatePipeline()
sampling = time.time() - t0
info = pbvr.GetDataInformation()
count = info.GetNumberOfPoints()
R = args.repeat
print("%s: %d cells, %s sampling, R = %d, P = %d: %d particles in %.2f s"
      % (args.file or "Marschner-Lobb 48^3 (embedded)", source.GetDataInformation().GetNumberOfCells(),
         args.method, R, args.resolution, count, sampling))

# The PBVR representation averages the R passes.
P = args.resolution
view = CreateRenderView()
view.ViewSize = [P, P]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.15]
display = Show(pbvr, view)
display.SetRepresentationType("PBVR")
view.CameraPosition = [0.6, -1.2, 0.8]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()  # the view is about D high: a pixel is about D / P = l
t0 = time.time()
Render(view)
first = time.time() - t0
t0 = time.time()
SaveScreenshot(args.out, view, ImageResolution=[P, P])
print("wrote %s (%d x %d, the mean of %d passes; first frame %.2f s, screenshot %.2f s)"
      % (args.out, P, P, R, first, time.time() - t0))
Delete(view)
