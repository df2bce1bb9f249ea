"""The main job: sample a mesh with the PBVR filter and write a PNG.

  pvbatch pbvr_picture.py PLUGIN.so OUT.png [FILE [ARRAY]] [--method M] [--repeat R] [--resolution P]

Without FILE it samples the embedded default: the Marschner-Lobb function
(f_M = 6, a = 0.25) on a 48^3 grid over [-1, 1]^3, tetrahedralised. The
transfer function is a sharp opacity peak (alpha 0.95, 3 % of the range wide)
at the middle of the array's range, over the Jet colour map.

Until the PBVR mapper exists this script does the ensemble averaging
itself: each pass's particles are drawn as one-pixel opaque points (l is
one pixel of a P x P image when the view is D high, in parallel
projection), with depth test, over a dark background, and the R pass
images are averaged in floating point.
"""
import argparse
import math
import time

import numpy as np
from paraview.simple import *
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkImageData, vtkPolyData
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer, vtkRenderWindow,
                                         vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL back end)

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
data = sm.Fetch(pbvr)
leaves = [data]
if not data.IsA("vtkPolyData"):  # a composite input: one particle block per input block
    it = data.NewIterator()
    it.InitTraversal()
    leaves = []
    while not it.IsDoneWithTraversal():
        leaves.append(it.GetCurrentDataObject())
        it.GoToNextItem()
parts = []  # (positions, colours, pass offsets) of each block
expected = 0.0
for d in leaves:
    if d is None or d.GetNumberOfPoints() == 0:
        continue
    parts.append((vtk_to_numpy(d.GetPoints().GetData()), vtk_to_numpy(d.GetPointData().GetArray("Colors")),
                  vtk_to_numpy(d.GetFieldData().GetArray("PBVRPassOffsets"))))
    expected += d.GetFieldData().GetArray("PBVRExpectedCount").GetValue(0)
R = args.repeat
count = sum(len(x) for x, _, _ in parts)
print("%s: %d cells, %s sampling, R = %d, P = %d: %d particles (expected %.1f) in %.2f s"
      % (args.file or "Marschner-Lobb 48^3 (embedded)", source.GetDataInformation().GetNumberOfCells(),
         args.method, R, args.resolution, count, expected, sampling))

# Ensemble averaging, one pass at a time.
b = source.GetDataInformation().GetBounds()
center = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
D = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
P = args.resolution
ren = vtkRenderer()
ren.SetBackground(0.1, 0.1, 0.15)
win = vtkRenderWindow()
win.SetOffScreenRendering(1)
win.SetSize(P, P)
win.AddRenderer(ren)
cam = ren.GetActiveCamera()
cam.ParallelProjectionOn()
cam.SetParallelScale(D / 2)  # the view is D high: a pixel is D / P = l
cam.SetFocalPoint(*center)
cam.SetPosition(center[0] + 0.6 * D, center[1] - 1.2 * D, center[2] + 0.8 * D)
cam.SetViewUp(0, 0, 1)
cam.SetClippingRange(0.01 * D, 10 * D)
mapper = vtkPolyDataMapper()
mapper.SetColorModeToDirectScalars()
mapper.ScalarVisibilityOn()
actor = vtkActor()
actor.SetMapper(mapper)
actor.GetProperty().SetPointSize(1)
actor.GetProperty().LightingOff()
ren.AddActor(actor)
grab = vtkWindowToImageFilter()
grab.SetInput(win)
grab.ReadFrontBufferOff()
accum = np.zeros((P, P, 3), np.float64)
for r in range(R):
    xyz = np.concatenate([x[o[r]:o[r + 1]] for x, _, o in parts] or [np.zeros((0, 3), np.float32)])
    rgb = np.concatenate([c[o[r]:o[r + 1]] for _, c, o in parts] or [np.zeros((0, 3), np.uint8)])
    n = len(xyz)
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(xyz), deep=True))
    pd.SetPoints(pts)
    verts = vtkCellArray()  # one vertex cell per particle
    verts.SetData(numpy_to_vtk(np.arange(0, n + 1, dtype=np.int64), deep=True),
                  numpy_to_vtk(np.arange(n, dtype=np.int64), deep=True))
    pd.SetVerts(verts)
    col = numpy_to_vtk(np.ascontiguousarray(rgb), deep=True)
    col.SetName("Colors")
    pd.GetPointData().SetScalars(col)
    mapper.SetInputData(pd)
    win.Render()
    grab.Modified()
    grab.Update()
    img = grab.GetOutput()
    accum += vtk_to_numpy(img.GetPointData().GetScalars()).reshape(P, P, -1)[:, :, :3]
mean = np.clip(np.rint(accum / R), 0, 255).astype(np.uint8)
out = vtkImageData()
out.SetDimensions(P, P, 1)
arr = numpy_to_vtk(mean.reshape(-1, 3), deep=True)
out.GetPointData().SetScalars(arr)
writer = vtkPNGWriter()
writer.SetFileName(args.out)
writer.SetInputData(out)
writer.Write()
print("wrote %s (%d x %d, the mean of %d passes)" % (args.out, P, P, R))
