"""A time series of a static mesh through the PBVR filter: the points and
cells stay, the arrays change, the reader hands a new grid each step.

  pvpython test_static_mesh.py PLUGIN OUT_DIR

Writes .pvd series and reads them with the PVD reader (new arrays each
step, compared by their hash), and runs a Calculator whose function
changes on one grid (the same point and cell arrays: the fast path):
  - tets: a tetrahedralised Wavelet, Layered, smooth normals; five steps,
    the fourth with its points moved (the same connectivity);
  - hex: a grid of hexahedra, Exact, the particles carrying a second array
    (the colour array), three steps;
  - image: image data, Exact, three steps;
  - calculator: a Calculator over one tetrahedralised Wavelet, Exact,
    three functions;
  - cell data: the same with a cell array, which gives each tet points of
    its own: converted at every step (a limit, docs/static-mesh.md).
Checks, for each: the first step converts the mesh (PBVRMeshReused 0,
PBVRMeshStructureKept 0), the later steps keep its structure
(PBVRMeshStructureKept 1, PBVRMeshReused 0), the moved step converts again
and the step after it keeps the moved structure; and every step's
particles (positions, scalars, colours, normals, field counts) are bit for
bit those of a fresh filter on that step's data alone, with the same seed,
the index's ranges culling most tets. Going back from a tets step to
another, the arrays borrowed of the grid before are released.
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_checks import check, failures
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import (VTK_HEXAHEDRON, vtkCellArray, vtkDataObject, vtkImageData,
                                           vtkUnstructuredGrid)
from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLUnstructuredGridWriter

plugin, out = sys.argv[1:3]
os.makedirs(out, exist_ok=True)
LoadPlugin(plugin, remote=False, ns=globals())
PARTICLE_ARRAYS = ("f", "g", "Colors", "Normals")


def with_values(grid, step, moved=False):
    """A new grid on `grid`'s cells, its point array f (and g) for `step`;
    `moved`: its points moved (scaled by 1.05 about the origin)."""
    g = grid.NewInstance()
    g.DeepCopy(grid)
    if moved:
        xyz = vtk_to_numpy(grid.GetPoints().GetData()) * np.float32(1.05)
        pts = vtkPoints()
        pts.SetData(numpy_to_vtk(xyz.astype(np.float32), deep=True))
        g.SetPoints(pts)
    xyz = np.array([g.GetPoint(i) for i in range(g.GetNumberOfPoints())])
    r = np.sqrt((xyz ** 2).sum(axis=1)) / np.abs(xyz).max()
    for name, values in (("f", np.cos(3 * r - 0.4 * step) + 0.1 * step * xyz[:, 0] / np.abs(xyz).max()),
                         ("g", np.sin(2 * xyz[:, 1] / np.abs(xyz).max() + step))):
        a = numpy_to_vtk(values.astype(np.float32), deep=True)
        a.SetName(name)
        g.GetPointData().AddArray(a)
    return g


def tets_grid():
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-8, 8, -8, 8, -8, 8)
    split = vtkDataSetTriangleFilter()
    split.SetInputConnection(src.GetOutputPort())
    split.Update()
    grid = vtkUnstructuredGrid()
    grid.ShallowCopy(split.GetOutput())
    grid.GetPointData().Initialize()
    return grid


def hex_grid(n=12):
    """n^3 hexahedra over [-1, 1]^3, float64 points."""
    ax = np.linspace(-1.0, 1.0, n + 1)
    z, y, x = np.meshgrid(ax, ax, ax, indexing="ij")
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.column_stack([x.ravel(), y.ravel(), z.ravel()]), deep=True))
    i, j, k = [a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")]
    p = lambda di, dj, dk: (k + dk) * (n + 1) ** 2 + (j + dj) * (n + 1) + (i + di)  # noqa: E731
    conn = np.column_stack([p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0),
                            p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1)]).astype(np.int64)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(np.arange(0, 8 * n ** 3 + 1, 8, dtype=np.int64), deep=True,
                               array_type=16), numpy_to_vtk(conn.ravel(), deep=True, array_type=16))
    grid = vtkUnstructuredGrid()
    grid.SetPoints(pts)
    grid.SetCells(VTK_HEXAHEDRON, cells)
    return grid


def image_grid():
    image = vtkImageData()
    image.SetExtent(0, 16, 0, 14, 0, 12)
    image.SetOrigin(-1.0, -0.9, -0.7)
    image.SetSpacing(0.125, 0.125, 0.125)
    return image


def write_series(name, grids):
    """A .pvd of one file per step; the steps' file names."""
    image = isinstance(grids[0], vtkImageData)
    files = []
    with open(os.path.join(out, name + ".pvd"), "w") as pvd:
        pvd.write('<VTKFile type="Collection" version="0.1"><Collection>\n')
        for k, g in enumerate(grids):
            files.append(os.path.join(out, "%s%d.%s" % (name, k, "vti" if image else "vtu")))
            w = vtkXMLImageDataWriter() if image else vtkXMLUnstructuredGridWriter()
            w.SetInputData(g)
            w.SetFileName(files[-1])
            w.SetDataModeToBinary()
            w.Write()
            pvd.write('<DataSet timestep="%d" file="%s"/>\n' % (k, os.path.basename(files[-1])))
        pvd.write("</Collection></VTKFile>\n")
    return files


def sampler(source, method, carried):
    f = PBVRLayeredSampling(Input=source, Scalars=["POINTS", "f"], SamplingMethod=method, RepeatLevel=3,
                            ImageResolution=96, Seed=5, NumberOfThreads=2)
    # A peak: most cells lie outside its support, culled by the index's ranges.
    f.OpacityFunction = CreatePiecewiseFunction(Points=[-1.5, 0, 0.5, 0, 0.0, 0, 0.5, 0, 0.3, 0.8, 0.5, 0,
                                                        0.6, 0, 0.5, 0, 1.5, 0, 0.5, 0])
    lut = CreateLookupTable(RGBPoints=[-1.5, 0, 0, 1, 1.5, 1, 0, 0])
    f.LookupTable = lut
    if carried:
        f.GetClientSideObject().SetInputArrayToProcess(1, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "g")
    return f


def run(f, time=None):
    """The particles' arrays and the two fields of one execution."""
    if time is None:
        f.UpdatePipeline()
    else:
        f.UpdatePipeline(time)
    d = f.GetClientSideObject().GetOutputDataObject(0)
    arrays = {"points": vtk_to_numpy(d.GetPoints().GetData()).copy()}
    for name in PARTICLE_ARRAYS:
        a = d.GetPointData().GetArray(name)
        if a is not None:
            arrays[name] = vtk_to_numpy(a).copy()
    fd = d.GetFieldData()
    arrays["counts"] = vtk_to_numpy(fd.GetArray("PBVRCellCounts")).copy()  # tets, culled, outside
    fields = (fd.GetArray("PBVRMeshReused").GetValue(0), fd.GetArray("PBVRMeshStructureKept").GetValue(0))
    return arrays, fields


def same(a, b):
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def check_series(name, steps, expected, fresh, method, carried=False, cells=False):
    """`steps`: one callable a step, running the series' filter there;
    `fresh`: a callable giving a fresh filter's source on step k alone."""
    for k, (step, want) in enumerate(zip(steps, expected)):
        got, fields = step()
        f = sampler(fresh(k), method, carried)
        if cells:
            f.Scalars = ["CELLS", "f"]
        alone, alone_fields = run(f)
        Delete(f)
        check(fields == want, "%s step %d: PBVRMeshReused, PBVRMeshStructureKept = %s (want %s)"
              % (name, k, fields, want))
        check(alone_fields == (0, 0), "%s step %d: a fresh filter converts" % (name, k))
        culled = got["counts"][1] / got["counts"][0]
        check(culled > 0.3, "%s step %d: %.0f %% of the tets culled by the index's ranges" % (name, k, 100 * culled))
        check(len(got["points"]) > 1000 and same(got, alone),
              "%s step %d: %d particles (%s), bit for bit a fresh filter's on the step alone (%d)"
              % (name, k, len(got["points"]), ", ".join(sorted(got)), len(alone["points"])))


CONVERTED, KEPT = (0, 0), (0, 1)

# tets: five steps, the fourth (3) moved, the fifth on the moved points.
tets = tets_grid()
tets_steps = [with_values(tets, 0), with_values(tets, 1), with_values(tets, 2), with_values(tets, 3, moved=True)]
tets_steps.append(with_values(tets_steps[3], 4))
files = write_series("tets", tets_steps)
check(all(g.GetCellType(0) == 10 for g in tets_steps), "tets: the grid is of tets (%d)" % tets.GetNumberOfCells())
reader = PVDReader(FileName=os.path.join(out, "tets.pvd"))
f = sampler(reader, "Layered", False)
check_series("tets", [lambda k=k: run(f, k) for k in range(5)], [CONVERTED, KEPT, KEPT, CONVERTED, KEPT],
             lambda k: XMLUnstructuredGridReader(FileName=[files[k]]), "Layered")
# Back to step 3 (the moved points of step 4): the structure kept, and the
# arrays borrowed from step 4's grid (its points, its connectivity, f)
# released: only this script holds them then.
grid = reader.GetClientSideObject().GetOutputDataObject(0)
held = [grid.GetPoints().GetData(), grid.GetCells().GetConnectivityArray(), grid.GetPointData().GetArray("f")]
del grid
_, fields = run(f, 3)
counts = [a.GetReferenceCount() for a in held]
check(fields == KEPT and counts == [1, 1, 1],
      "tets, step 4 then 3: the structure kept, step 4's arrays released (references %s)" % counts)
del held
Delete(f)

# hex (the particles carrying g) and image data: three steps each.
for name, grid, read, carried in (("hex", hex_grid(), XMLUnstructuredGridReader, True),
                                  ("image", image_grid(), XMLImageDataReader, False)):
    files = write_series(name, [with_values(grid, k) for k in range(3)])
    reader = PVDReader(FileName=os.path.join(out, name + ".pvd"))
    f = sampler(reader, "Exact", carried)
    check_series(name, [lambda k=k: run(f, k) for k in range(3)], [CONVERTED, KEPT, KEPT],
                 lambda k, files=files, read=read: read(FileName=[files[k]]), "Exact", carried=carried)
    Delete(f)

# calculator: the same point and cell arrays each step (the fast path).
base = Tetrahedralize(Input=Wavelet(WholeExtent=[-8, 8, -8, 8, -8, 8]))
FUNCTIONS = ["cos(0.02 * RTData)", "cos(0.02 * RTData - 0.5)", "sin(0.03 * RTData) * coordsX / 8"]
calc = Calculator(Input=base, ResultArrayName="f", Function=FUNCTIONS[0])
f = sampler(calc, "Exact", False)


def calc_step(k):
    calc.Function = FUNCTIONS[k]
    return run(f)


check_series("calculator", [lambda k=k: calc_step(k) for k in range(3)], [CONVERTED, KEPT, KEPT],
             lambda k: Calculator(Input=base, ResultArrayName="f", Function=FUNCTIONS[k]), "Exact")
Delete(f)

# The limit: cell data gives each tet points of its own, converted each step.
cbase = PointDatatoCellData(Input=base)
ccalc = Calculator(Input=cbase, AttributeType="Cell Data", ResultArrayName="f", Function="cos(0.02 * RTData)")
f = sampler(ccalc, "Exact", False)
f.Scalars = ["CELLS", "f"]


def cell_step(k):
    ccalc.Function = FUNCTIONS[k]
    return run(f)


def cell_fresh(k):
    return Calculator(Input=cbase, AttributeType="Cell Data", ResultArrayName="f", Function=FUNCTIONS[k])


check_series("cell data", [lambda k=k: cell_step(k) for k in range(2)], [CONVERTED, CONVERTED], cell_fresh,
             "Exact", cells=True)
Delete(f)

if failures:
    print("FAIL %d check(s)" % len(failures))
    sys.exit(1)
print("PBVR_STATIC_MESH_OK")
