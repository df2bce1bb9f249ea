"""Seconds of the PBVR filter on step 2 of a time series of a static mesh,
with the structure kept and without (docs/static-mesh.md).

  pvpython static_mesh_bench.py PLUGIN OUT_DIR [--tets N] [--hexes N] [--repeat K]

Writes two-step .pvd series (raw appended .vtu, no compression) of two
meshes over [-1, 1]^3: N^3 cubes split into 6 tets each (tets-only, float32
points, default N = 55: 998,250 tets) and N^3 hexahedra (float64 points,
default N = 80: 512,000 hexahedra, 2,560,000 tets once split), each step's
float32 point array "f" another. The filter (Exact, R = 1, P = 256, a
narrow opacity peak, both cores, seed 1) runs on step 1 after step 2 and
back, the reader's output read before the clock starts; medians of K
(default 5) executions each:
  - kept: a step after another, the structure kept (the new grid's arrays
    hashed, the scalars re-read, the index's ranges recomputed);
  - same arrays: the same, the new grid sharing the old one's point and
    cell arrays (a Calculator over the reader's output whose function
    changes): no hash, so kept minus this is the hash's cost;
  - converted: a fresh filter on step 2, what every step cost before the
    structure was kept (cells converted, the index built, plus the hash).
Prints one CSV row per mesh and case: mesh, cells, tets, case,
PBVRMeshStructureKept, wall seconds of UpdatePipeline, the filter's
conversion, sampling and packing seconds (PBVRSeconds), particles.
"""
import argparse
import os
import statistics
import time

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_HEXAHEDRON, VTK_TETRA, vtkCellArray, vtkUnstructuredGrid
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

ap = argparse.ArgumentParser()
ap.add_argument("plugin")
ap.add_argument("out")
ap.add_argument("--tets", type=int, default=55)
ap.add_argument("--hexes", type=int, default=80)
ap.add_argument("--repeat", type=int, default=5)
args = ap.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
os.makedirs(args.out, exist_ok=True)

# The 6 tets of a cube around its diagonal 0-7 (corner bits x 1, y 2, z 4):
# the same split in every cube, so neighbours share their faces' diagonals.
KUHN = [(0, 1, 3, 7), (0, 1, 5, 7), (0, 2, 3, 7), (0, 2, 6, 7), (0, 4, 5, 7), (0, 4, 6, 7)]
HEX = (0, 1, 3, 2, 4, 5, 7, 6)  # VTK's hexahedron order of the corners


def cube_grid(n, cell_type, dtype):
    ax = np.linspace(-1.0, 1.0, n + 1)
    z, y, x = np.meshgrid(ax, ax, ax, indexing="ij")
    xyz = np.column_stack([x.ravel(), y.ravel(), z.ravel()]).astype(dtype)
    k, j, i = [a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), np.arange(n), indexing="ij")]
    corner = [((k + (c >> 2)) * (n + 1) + j + ((c >> 1) & 1)) * (n + 1) + i + (c & 1) for c in range(8)]
    if cell_type == VTK_TETRA:
        conn = np.stack([np.column_stack([corner[c] for c in tet]) for tet in KUHN], axis=1).reshape(-1, 4)
    else:
        conn = np.column_stack([corner[c] for c in HEX])
    size = conn.shape[1]
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtk(np.arange(0, conn.size + 1, size, dtype=np.int64), deep=True, array_type=16),
                  numpy_to_vtk(conn.astype(np.int64).ravel(), deep=True, array_type=16))
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(xyz, deep=True))
    grid = vtkUnstructuredGrid()
    grid.SetPoints(pts)
    grid.SetCells(cell_type, cells)
    return grid, xyz


def write_series(name, grid, xyz):
    path = os.path.join(args.out, name + ".pvd")
    with open(path, "w") as pvd:
        pvd.write('<VTKFile type="Collection" version="0.1"><Collection>\n')
        for step in range(2):
            r = np.sqrt((xyz.astype(np.float64) ** 2).sum(axis=1))
            f = numpy_to_vtk((np.cos(6 * r - 0.5 * step) + 0.2 * step * xyz[:, 0]).astype(np.float32), deep=True)
            f.SetName("f")
            grid.GetPointData().AddArray(f)
            w = vtkXMLUnstructuredGridWriter()
            w.SetInputData(grid)
            w.SetFileName(os.path.join(args.out, "%s%d.vtu" % (name, step)))
            w.SetCompressorTypeToNone()
            w.SetDataModeToAppended()
            w.EncodeAppendedDataOff()
            w.SetHeaderTypeToUInt64()
            w.Write()
            pvd.write('<DataSet timestep="%d" file="%s%d.vtu"/>\n' % (step, name, step))
        pvd.write("</Collection></VTKFile>\n")
    return path


def sampler(source):
    f = PBVRLayeredSampling(Input=source, Scalars=["POINTS", "f"], SamplingMethod="Exact", RepeatLevel=1,
                            ImageResolution=256, Seed=1, ComputeNormals=0)
    f.OpacityFunction = CreatePiecewiseFunction(Points=[-1.5, 0, 0.5, 0, 0.4, 0, 0.5, 0, 0.5, 0.5, 0.5, 0,
                                                        0.6, 0, 0.5, 0, 1.5, 0, 0.5, 0])
    return f


def execute(f, source, time_=None):
    """Wall seconds of the filter alone, and its output's record."""
    source.UpdatePipeline(time_) if time_ is not None else source.UpdatePipeline()
    t0 = time.perf_counter()
    f.UpdatePipeline(time_) if time_ is not None else f.UpdatePipeline()
    wall = time.perf_counter() - t0
    d = f.GetClientSideObject().GetOutputDataObject(0)
    fd = d.GetFieldData()
    seconds = [fd.GetArray("PBVRSeconds").GetValue(i) for i in range(3)]
    tets = int(fd.GetArray("PBVRCellCounts").GetValue(0))
    return wall, seconds, fd.GetArray("PBVRMeshStructureKept").GetValue(0), d.GetNumberOfPoints(), tets


def report(name, cells, case, runs):
    walls = [r[0] for r in runs]
    parts = [statistics.median(r[1][i] for r in runs) for i in range(3)]
    kept = {r[2] for r in runs}
    print("%s,%d,%d,%s,%s,%.4f,%.4f,%.4f,%.4f,%d" % (name, cells, runs[0][4], case, "/".join(map(str, kept)),
          statistics.median(walls), parts[0], parts[1], parts[2], runs[0][3]), flush=True)


print("mesh,cells,tets,case,structure_kept,wall_s,conversion_s,sampling_s,packing_s,particles")
for name, n, cell_type, dtype in (("tets", args.tets, VTK_TETRA, np.float32),
                                  ("hex", args.hexes, VTK_HEXAHEDRON, np.float64)):
    grid, xyz = cube_grid(n, cell_type, dtype)
    cells = grid.GetNumberOfCells()
    reader = PVDReader(FileName=write_series(name, grid, xyz))
    del grid
    f = sampler(reader)
    execute(f, reader, 0.0)
    runs = [execute(f, reader, float((k + 1) % 2)) for k in range(2 * args.repeat)]
    report(name, cells, "kept", runs)
    calc = Calculator(Input=reader, ResultArrayName="f", ResultArrayType="Float", Function="f")
    reader.UpdatePipeline(1.0)
    g = sampler(calc)
    execute(g, calc)
    same = []
    for k in range(args.repeat):
        calc.Function = "f + %g" % (0.001 * (k + 1))
        same.append(execute(g, calc))
    report(name, cells, "same arrays", same)
    Delete(g)
    Delete(calc)
    fresh = []
    for k in range(args.repeat):
        h = sampler(reader)
        fresh.append(execute(h, reader, 1.0))
        Delete(h)
    report(name, cells, "converted", fresh)
    Delete(f)
    Delete(reader)
