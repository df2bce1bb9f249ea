"""Bad input to the PBVR filter, as a pvpython user meets it: each case gets
an error or a warning whose text is asserted here, never a crash or a hang,
and never a partial output presented as complete (an error leaves the
output empty; a composite's failed blocks are empty, named in the error,
and its good blocks are sampled in full).

  pvpython test_bad_input.py PLUGIN.so
"""
import sys

from paraview.simple import *
from paraview import servermanager as sm
from pbvr_messages import messages
from vtkmodules.vtkCommonCore import vtkFloatArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_TETRA, vtkCompositeDataSet, vtkMultiBlockDataSet,
                                           vtkUnstructuredGrid)

LoadPlugin(sys.argv[1], remote=False, ns=globals())
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def tets(n=3, value=lambda x, y, z: x + y + z, bad_id=False, nan_at=None, inf_at=None):
    """n^3 cubes of 6 tets over [0, 1]^3 with a point array "s"."""
    g = vtkUnstructuredGrid()
    pts = vtkPoints()
    s = vtkFloatArray()
    s.SetName("s")
    m = n + 1
    for k in range(m):
        for j in range(m):
            for i in range(m):
                x, y, z = i / n, j / n, k / n
                pts.InsertNextPoint(x, y, z)
                s.InsertNextValue(value(x, y, z))
    split = [(0, 1, 3, 7), (0, 1, 5, 7), (0, 2, 3, 7), (0, 2, 6, 7), (0, 4, 5, 7), (0, 4, 6, 7)]
    for k in range(n):
        for j in range(n):
            for i in range(n):
                corner = [((k + (b >> 2 & 1)) * m + j + (b >> 1 & 1)) * m + i + (b & 1) for b in range(8)]
                for t in split:
                    g.InsertNextCell(VTK_TETRA, 4, [corner[v] for v in t])
    if bad_id:
        g.InsertNextCell(VTK_TETRA, 4, [0, 1, 2, m ** 3 + 5])
    if nan_at is not None:
        s.SetValue(nan_at, float("nan"))
    if inf_at is not None:
        p = list(pts.GetPoint(inf_at))
        p[0] = float("inf")
        pts.SetPoint(inf_at, p)
    g.SetPoints(pts)
    g.GetPointData().AddArray(s)
    return g


def producer(data):
    p = PVTrivialProducer()
    p.GetClientSideObject().SetOutput(data)
    return p


def run(data, array="s", **props):
    f = PBVRLayeredSampling(Input=producer(data))
    f.SamplingMethod = "Exact"
    f.RepeatLevel = 4
    f.ImageResolution = 128
    f.ScalarOpacityUnitDistance = 0.2  # fixed: not from the cell count, which a broken block changes
    if array is not None:
        f.Scalars = ["POINTS", array]
    f.OpacityFunction = CreatePiecewiseFunction(Points=[0, 0.1, 0.5, 0, 3, 0.6, 0.5, 0])
    for k, v in props.items():
        setattr(f, k, v)
    text = messages(f.UpdatePipeline)
    return f, text, sm.Fetch(f)


def points(d):
    if d.IsA("vtkCompositeDataSet"):
        it = d.NewIterator()
        it.InitTraversal()
        n = 0
        while not it.IsDoneWithTraversal():
            n += it.GetCurrentDataObject().GetNumberOfPoints()
            it.GoToNextItem()
        return n
    return d.GetNumberOfPoints()


good_count = points(run(tets())[2])
check(good_count > 1000, "the good grid samples (%d particles)" % good_count)

_, text, d = run(vtkUnstructuredGrid())
check("has no cells: there is nothing to sample" in text and points(d) == 0,
      "an empty grid: warning, empty output: " + text.strip()[-80:])

bare = tets()
bare.GetPointData().RemoveArray("s")
_, text, d = run(bare, array=None)
check("the input has no point or cell array: there is nothing to sample" in text and points(d) == 0,
      "no arrays: error, no output: " + text.strip()[-100:])

# An array, but none chosen and no active scalars (as on the combustor mesh),
# with an opacity function and with the default ramp, which needs a range.
_, text, d = run(tets(), array="")
check("no array is chosen to sample, and the input has no active scalars" in text and points(d) == 0,
      "an array but none chosen: error, no output: " + text.strip()[-100:])
f = PBVRLayeredSampling(Input=producer(tets()), Scalars=["POINTS", ""], OpacityFunction=None)
text = messages(f.UpdatePipeline)
check("no array is chosen to sample" in text and "has no range" not in text,
      "none chosen, default opacity: says no array is chosen: " + text.strip()[-100:])

_, text, d = run(tets(), array="nosuch")
check("the array 'nosuch' is not in the input's point or cell data" in text and points(d) == 0,
      "a missing array is named: " + text.strip()[-110:])

_, text, d = run(tets(nan_at=21))  # point (1, 1, 1), inside: 24 tets share it
check("cells have a NaN or infinite value or coordinate: they make no particles" in text
      and 0 < points(d) < good_count, "NaN in the scalars: warning with the count, the other cells sampled (%d)" % points(d))
n_nan = int(text.split("Input: ")[-1].split(" cells")[0]) if "Input: " in text else -1
check(n_nan == 24, "the NaN point's 24 cells are counted (%d)" % n_nan)

_, text, d = run(tets(inf_at=13))
check("bounds are not finite" in text and points(d) == 0, "an infinite coordinate: error, no output: " + text.strip()[-100:])

_, text, d = run(tets(bad_id=True))
check("refers to a point that does not exist" in text and points(d) == 0,
      "an out-of-range point id: error, no output: " + text.strip()[-100:])

# A composite with a good block, an empty one and a broken one.
mb = vtkMultiBlockDataSet()
mb.SetBlock(0, tets())
mb.GetMetaData(0).Set(vtkCompositeDataSet.NAME(), "good")
mb.SetBlock(1, vtkUnstructuredGrid())
mb.GetMetaData(1).Set(vtkCompositeDataSet.NAME(), "empty")
mb.SetBlock(2, tets(bad_id=True))
mb.GetMetaData(2).Set(vtkCompositeDataSet.NAME(), "broken")
_, text, d = run(mb)
blocks = [d.GetBlock(b).GetNumberOfPoints() if d.GetBlock(b) else -1 for b in range(3)]
check("Block 3 'broken': a cell refers to a point that does not exist" in text and
      "1 of 3 blocks failed (Block 3 'broken'" in text, "the broken block is named: " + text.strip()[-160:])
check(blocks == [good_count, 0, 0], "the good block is sampled in full, the others are empty: %s" % blocks)

_, text, d = run(tets(), MaximumNumberOfParticles=10)
check("would make" in text and "above MaximumNumberOfParticles = 10" in text and points(d) == 0,
      "over MaximumNumberOfParticles: error with the count, no output")

for res in (0, -5, 100000):
    _, text, d = run(tets(), ImageResolution=res)
    check("ImageResolution %d is outside [1, 16384]" % res in text and points(d) == 0,
          "ImageResolution %d: error, no output" % res)
for R in (0, -3, 70000):
    _, text, d = run(tets(), RepeatLevel=R)
    check("RepeatLevel %d is outside [1, 65535]" % R in text and points(d) == 0,
          "RepeatLevel %d: error, no output" % R)

# The paper's layered sampling on data beyond the TF's range, where the TF's
# end opacity is not zero: its pre-generated particles do not reach there,
# and it says so. Layered's box covers the data: no warning.
for method, warned in (("Layered (paper)", True), ("Layered", False), ("Exact", False)):
    f = PBVRLayeredSampling(Input=producer(tets()), SamplingMethod=method, RepeatLevel=4, ImageResolution=128)
    f.Scalars = ["POINTS", "s"]
    f.OpacityFunction = CreatePiecewiseFunction(Points=[0.5, 0.0, 0.5, 0, 1.5, 0.6, 0.5, 0])
    text = messages(f.UpdatePipeline)
    check(("pre-generates particles over that range only" in text) == warned and
          ("Widen the opacity function's range to the data's [0, 3]" in text) == warned,
          "%s on data beyond the TF's range: %s" % (method, "warned" if warned else "no warning"))

print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
