"""The PBVR Layered Sampling filter as a pvpython or pvbatch user drives it.

  pvpython test_filter.py PLUGIN.so PBVR_BENCH DATA_DIR

The synthetic part (ParaView's Wavelet, tetrahedralised) always runs; the
datasets of DATA_DIR are used where present (a line says which are skipped,
and which check made here tests the same).
Particle counts are compared with the core run directly (pbvr-bench) on the
same cells, transfer function and seed: they must be identical.
"""
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

from paraview.simple import *
from paraview import servermanager as sm
from pbvr_messages import messages
from vtkmodules.util.numpy_support import vtk_to_numpy

plugin, bench, data = sys.argv[1], sys.argv[2], sys.argv[3]
LoadPlugin(plugin, remote=False, ns=globals())

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def field(d, name, i=0):
    a = d.GetFieldData().GetAbstractArray(name)
    return a.GetValue(i) if a is not None else None


def peak_points(lo, hi, width=0.02, alpha=0.6):
    """A triangular opacity peak at the centre of [lo, hi] (x, a, mid, sharp)."""
    c, w = 0.5 * (lo + hi), width * (hi - lo)
    xs = [lo, c - w / 2, c, c + w / 2, hi]
    alphas = [0.0, 0.0, alpha, 0.0, 0.0]
    pts = []
    for x, a in zip(xs, alphas):
        pts += [x, a, 0.5, 0.0]
    return pts


def bench_count(vtu, array, points, method, extra=()):
    """The core run directly on a .vtu of tets with the same TF."""
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump([{"Name": "test", "Points": points, "RGBPoints": [points[0], 1, 1, 1, points[-4], 1, 1, 1]}], f)
        preset = f.name
    out = subprocess.run([bench, "--input", vtu, "--array", array, "--tf", preset, "--method", method,
                          "--reference", "exact", *extra], check=True, capture_output=True, text=True).stdout
    os.unlink(preset)
    return list(csv.DictReader(io.StringIO(out)))[0]


def sample(source, array, points, association="POINTS", **props):
    pwf = CreatePiecewiseFunction(Points=points)
    lut = GetColorTransferFunction(array)
    f = PBVRLayeredSampling(Input=source)
    f.Scalars = [association, array]
    f.OpacityFunction = pwf
    f.LookupTable = lut
    for k, v in props.items():
        setattr(f, k, v)
    f.UpdatePipeline()
    return f, pwf


def split_to_tets(grid, path, cell_array=None):
    """The cells of `grid` split into linear tets the way the filter does
    (vtkCell::Triangulate), written to `path` for the core to read. With a
    cell array, every tet gets four points of its own carrying the cell's
    value (as the filter samples cell data)."""
    from vtkmodules.vtkCommonCore import vtkDoubleArray, vtkIdList, vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkGenericCell, vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter
    out = vtkUnstructuredGrid()
    ids, pts, cell = vtkIdList(), vtkPoints(), vtkGenericCell()
    tets = []
    for c in range(grid.GetNumberOfCells()):
        grid.GetCell(c, cell)
        if cell.GetCellDimension() != 3:
            continue
        if cell.GetCellType() == 10:  # VTK_TETRA: as it is
            tets.append((c, [cell.GetPointId(k) for k in range(4)]))
            continue
        cell.Triangulate(0, ids, pts)
        for k in range(0, ids.GetNumberOfIds() - 3, 4):
            tets.append((c, [ids.GetId(k + j) for j in range(4)]))
    values = vtkDoubleArray()
    values.SetName("value")
    points = vtkPoints()
    points.SetDataTypeToDouble()
    if cell_array is None:
        points.DeepCopy(grid.GetPoints())
        src = grid.GetPointData().GetArray(0)
        for i in range(grid.GetNumberOfPoints()):
            values.InsertNextValue(src.GetComponent(i, 0))
        for _, t in tets:
            out.InsertNextCell(10, 4, t)
    else:
        src = grid.GetCellData().GetArray(cell_array)
        for c, t in tets:
            first = points.GetNumberOfPoints()
            for p in t:
                points.InsertNextPoint(grid.GetPoint(p))
                values.InsertNextValue(src.GetComponent(c, 0))
            out.InsertNextCell(10, 4, [first, first + 1, first + 2, first + 3])
    out.SetPoints(points)
    out.GetPointData().AddArray(values)
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(out)
    w.Write()


def leaves(d):
    if d.IsA("vtkPolyData"):
        return [d]
    it = d.NewIterator()
    out = []
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        out.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return out


def check_record(d, name, R):
    n = d.GetNumberOfPoints()
    check(field(d, "PBVRGeneratedCount") == n, "%s: PBVRGeneratedCount equals the points (%d)" % (name, n))
    expected = field(d, "PBVRExpectedCount")
    check(abs(n - expected) <= 5 * math.sqrt(max(expected, 1.0)) + 1,
          "%s: generated %d against expected %.1f" % (name, n, expected))
    off = d.GetFieldData().GetArray("PBVRPassOffsets")
    check(off.GetNumberOfTuples() == R + 1 and off.GetValue(0) == 0 and off.GetValue(R) == n,
          "%s: PBVRPassOffsets has R + 1 entries from 0 to the count" % name)
    check(all(off.GetValue(r) <= off.GetValue(r + 1) for r in range(R)), "%s: pass offsets increase" % name)
    colors = d.GetPointData().GetArray("Colors")
    check(colors is not None and colors.GetNumberOfComponents() == 3 and colors.GetDataTypeAsString() == "unsigned char",
          "%s: Colors are uint8 RGB" % name)
    check(d.GetPoints().GetData().GetDataTypeAsString() == "float", "%s: float32 points" % name)


# ---- synthetic: ParaView's Wavelet, tetrahedralised --------------------------
wavelet = Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])
tets = Tetrahedralize(Input=wavelet)
tets.UpdatePipeline()
grid = sm.Fetch(tets)
lo, hi = grid.GetPointData().GetArray("RTData").GetRange()
pts = peak_points(lo, hi)
ncells = grid.GetNumberOfCells()
bounds = grid.GetBounds()
D = math.sqrt(sum((bounds[2 * k + 1] - bounds[2 * k]) ** 2 for k in range(3)))

f, pwf = sample(tets, "RTData", pts, SamplingMethod="Exact")
d = sm.Fetch(f)
check(d.IsA("vtkPolyData"), "an unstructured grid gives a vtkPolyData")
check_record(d, "wavelet", 144)
check(field(d, "PBVRMethod") == "Exact", "the record names the method")
check(abs(field(d, "PBVRParticleSide") - D / 512) < 1e-12 * D, "l = D / ImageResolution")
check(abs(field(d, "PBVRUnitDistance") - D / ncells ** (1 / 3)) < 1e-9 * D, "u defaults to D / cbrt(cells)")
check(field(d, "PBVRRepeatLevel") == 144 and field(d, "PBVRSeed") == 1, "R and the seed are recorded")
normals = d.GetPointData().GetNormals()
check(normals is not None and abs(math.sqrt(sum(normals.GetComponent(0, c) ** 2 for c in range(3))) - 1) < 1e-5,
      "unit Normals by default")
n_exact = d.GetNumberOfPoints()
# The ranges ParaView shows (set by the filter, not scanned) are the arrays' own.
import numpy as np
for name in ("Colors", "Normals"):
    values = vtk_to_numpy(d.GetPointData().GetArray(name)).astype(np.float64)
    info = f.PointData[name]
    shown = [info.GetRange(c) for c in range(3)] + [info.GetRange(-1)]
    want = [(values[:, c].min(), values[:, c].max()) for c in range(3)]
    norms = np.sqrt((values ** 2).sum(axis=1))
    want.append((norms.min(), norms.max()))
    check(all(abs(a - b) <= 1e-6 * max(1.0, abs(b)) for r, w in zip(shown, want) for a, b in zip(r, w)),
          "%s: the ranges in the data information are the array's (%s, want %s)" % (name, shown, want))
xyz = vtk_to_numpy(d.GetPoints().GetData())
bounds_shown = f.GetDataInformation().GetBounds()
check(all(abs(bounds_shown[2 * c] - xyz[:, c].min()) < 1e-6 and abs(bounds_shown[2 * c + 1] - xyz[:, c].max()) < 1e-6
          for c in range(3)), "the bounds in the data information are the particles'")

# Editing the transfer function re-executes the filter on the mesh it kept
# (PBVRMeshReused): the same particles as a fresh filter's.
check(field(d, "PBVRMeshReused") == 0 and field(d, "PBVRMeshStructureKept") == 0, "the first execution converts the mesh")
first_xyz = vtk_to_numpy(d.GetPoints().GetData()).copy()
pwf.Points = peak_points(lo, hi, width=0.04)
f.UpdatePipeline()
wider = sm.Fetch(f)
n_wider = wider.GetNumberOfPoints()
check(n_wider > 1.5 * n_exact, "a wider opacity peak (TF edit) re-executes: %d -> %d particles" % (n_exact, n_wider))
check(field(wider, "PBVRMeshReused") == 1, "a TF edit reuses the converted mesh and its index")
pwf.Points = pts
f.UpdatePipeline()
back = sm.Fetch(f)
check(back.GetNumberOfPoints() == n_exact and field(back, "PBVRMeshReused") == 1 and
      (vtk_to_numpy(back.GetPoints().GetData()) == first_xyz).all(),
      "restoring the TF restores the particles, bit for bit, from the kept mesh")
# A change of the data on the same points and cells (a new grid from
# Tetrahedralize) keeps the converted structure and reads the array again
# (PBVRMeshStructureKept; docs/static-mesh.md).
wavelet.Maximum = 300.0
f.UpdatePipeline()
changed = sm.Fetch(f)
check(field(changed, "PBVRMeshReused") == 0 and field(changed, "PBVRMeshStructureKept") == 1,
      "new data on the same cells: the array is read again, the structure kept")
wavelet.Maximum = 255.0
f.UpdatePipeline()
check(field(sm.Fetch(f), "PBVRMeshReused") == 0 and field(sm.Fetch(f), "PBVRMeshStructureKept") == 1 and
      (vtk_to_numpy(sm.Fetch(f).GetPoints().GetData()) == first_xyz).all(),
      "the data restored: the structure kept, the same particles bit for bit")

# Same count as the core run directly, for every method.
tmp = tempfile.mkdtemp()
vtu = os.path.join(tmp, "wavelet_tets.vtu")
SaveData(vtu, proxy=tets)
for method in ("Exact", "Layered", "Previous", "Metropolis"):
    f.SamplingMethod = method
    f.UpdatePipeline()
    n = sm.Fetch(f).GetNumberOfPoints()
    row = bench_count(vtu, "RTData", pts, method.lower())
    check(int(row["particles"]) == n, "%s: filter %d particles, core %s" % (method, n, row["particles"]))
f.SamplingMethod = "Exact"

# Two threads give the same particles as one.
f.NumberOfThreads = 1
f.UpdatePipeline()
one = sm.Fetch(f)
f.NumberOfThreads = 2
f.UpdatePipeline()
two = sm.Fetch(f)
same = one.GetNumberOfPoints() == two.GetNumberOfPoints() and all(
    one.GetPoint(i) == two.GetPoint(i) for i in range(0, one.GetNumberOfPoints(), 97))
check(same, "1 and 2 threads give the same particles")

# Composite input: per-block output, and the total of the merged grid.
ids = GenerateIds(Input=tets, GenerateCellIds=1, GeneratePointIds=0)  # point ids would replace RTData
ids.UpdatePipeline()
half = ncells // 2
a = Threshold(Input=ids, Scalars=["CELLS", "CellIds"], LowerThreshold=0, UpperThreshold=half - 1)
b = Threshold(Input=ids, Scalars=["CELLS", "CellIds"], LowerThreshold=half, UpperThreshold=ncells)
group = GroupDatasets(Input=[a, b])
g, _ = sample(group, "RTData", pts, SamplingMethod="Exact")
out = sm.Fetch(g)
blocks = leaves(out)
check(out.IsA("vtkMultiBlockDataSet") and len(blocks) == 2, "a multiblock gives a multiblock of 2 particle blocks")
check(all(x.GetNumberOfPoints() > 0 for x in blocks), "both blocks have particles")
total = sum(x.GetNumberOfPoints() for x in blocks)
check(total == n_exact, "blocks total %d, the merged grid %d" % (total, n_exact))

# No opacity function: ParaView's default ramp over the array's range.
ramp = PBVRLayeredSampling(Input=tets, Scalars=["POINTS", "RTData"], SamplingMethod="Exact", RepeatLevel=1,
                           OpacityFunction=None)
ramp.UpdatePipeline()
rd = sm.Fetch(ramp)
rr = [rd.GetFieldData().GetArray("PBVRScalarRange").GetValue(k) for k in range(2)]
check(rd.GetNumberOfPoints() > 0 and abs(rr[0] - lo) < 1e-6 * (hi - lo) and abs(rr[1] - hi) < 1e-6 * (hi - lo),
      "without an opacity function: a ramp over the data range [%g, %g], %d particles" % (rr[0], rr[1], rd.GetNumberOfPoints()))
Delete(ramp)

# ParticleBudget: R lowered so that the expected count fits, recorded in the
# field data. The budget is 10.5 passes of one pass's particles: R = 10.
one = PBVRLayeredSampling(Input=tets, Scalars=["POINTS", "RTData"], SamplingMethod="Exact", RepeatLevel=1,
                          ImageResolution=128, OpacityFunction=None)
one.UpdatePipeline()
per_pass = one.GetDataInformation().GetNumberOfPoints()
Delete(one)
limit = int(10.5 * per_pass)
budget = PBVRLayeredSampling(Input=tets, Scalars=["POINTS", "RTData"], SamplingMethod="Exact", RepeatLevel=64,
                             ImageResolution=128, OpacityFunction=None, ParticleBudget=limit)
budget.UpdatePipeline()
bd = sm.Fetch(budget)
bR = bd.GetFieldData().GetArray("PBVRRepeatLevel").GetValue(0)
bReq = bd.GetFieldData().GetArray("PBVRRequestedRepeatLevel").GetValue(0)
check(bReq == 64 and bR == 10 and abs(bd.GetNumberOfPoints() - 10 * per_pass) < 0.01 * 10 * per_pass,
      "ParticleBudget %d: R %d of %d, %d particles (10 passes of %d)" % (limit, bR, bReq, bd.GetNumberOfPoints(), per_pass))
check(field(bd, "PBVRBudgetCount") == 1, "the budget's count comes from the cell hierarchy (PBVRBudgetCount %s)"
      % field(bd, "PBVRBudgetCount"))
Delete(budget)
# Where the hierarchy cannot bin (a single value over the scene) the budget
# falls back to Exact's counting pass, and says so; without a budget there
# is no count.
flat = Calculator(Input=tets, ResultArrayName="flat", Function="1.5")
flat_tf = GetOpacityTransferFunction("flat")
flat_tf.Points = [1.0, 0.3, 0.5, 0.0, 2.0, 0.3, 0.5, 0.0]
fb = PBVRLayeredSampling(Input=flat, Scalars=["POINTS", "flat"], SamplingMethod="Exact", RepeatLevel=4,
                         ImageResolution=128, OpacityFunction=flat_tf, ParticleBudget=10000000)
fb.UpdatePipeline()
fd = sm.Fetch(fb)
check(fd.GetNumberOfPoints() > 0 and field(fd, "PBVRBudgetCount") == 0,
      "a single-valued field: the budget counts by Exact's counting pass (PBVRBudgetCount %s, %d particles)"
      % (field(fd, "PBVRBudgetCount"), fd.GetNumberOfPoints()))
fb.ParticleBudget = 0
fb.UpdatePipeline()
check(field(sm.Fetch(fb), "PBVRBudgetCount") == -1, "no budget: no count (PBVRBudgetCount %s)"
      % field(sm.Fetch(fb), "PBVRBudgetCount"))
Delete(fb)
Delete(flat)

# The memory guard: a clear error, no output.
f.MaximumNumberOfParticles = 10
text = messages(f.UpdatePipeline)
check("would make" in text and "MaximumNumberOfParticles = 10" in text, "over the maximum: the error says so")
check(sm.Fetch(f).GetNumberOfPoints() == 0, "over the maximum: no output")
f.MaximumNumberOfParticles = 200000000

# Progress: the filter's progress reaches 1; an abort leaves no output.
algo = f.GetClientSideObject()
seen = []
tag = algo.AddObserver("ProgressEvent", lambda o, e: seen.append(o.GetProgress()))
f.Seed = 2
f.UpdatePipeline()
algo.RemoveObserver(tag)
check(len(seen) >= 3 and max(seen) == 1.0 and seen == sorted(seen),
      "progress is reported, rises and reaches 1 (%d events)" % len(seen))
tag = algo.AddObserver("ProgressEvent", lambda o, e: o.SetAbortExecute(1) if o.GetProgress() > 0.2 else None)
f.Seed = 3
f.UpdatePipeline()
algo.RemoveObserver(tag)
aborted = algo.GetOutputDataObject(0).GetNumberOfPoints()  # not Fetch: it would re-execute
algo.SetAbortExecute(0)
check(aborted == 0, "an aborted run leaves no particles (%d)" % aborted)
f.Seed = 1

# Every 3D cell type of ParaView's Unstructured Cell Types source, split into tets.
for kind in ("Tet", "Hex", "Wedge", "Pyramid", "Quadratic Tet", "Quadratic Hex", "Quadratic Wedge",
             "Quadratic Pyramid", "Lagrange Hexahedron", "Bezier Tetrahedron"):
    src = UnstructuredCellTypes(CellType=kind, BlocksDimensions=[4, 4, 4])
    src.UpdatePipeline()
    lo, hi = src.PointData["DistanceToCenter"].GetRange()
    s_, _ = sample(src, "DistanceToCenter", peak_points(lo, hi, width=0.3, alpha=0.5), SamplingMethod="Exact",
                   RepeatLevel=4, ImageResolution=128)
    d = sm.Fetch(s_)
    check(d.GetNumberOfPoints() > 0, "%s cells: %d particles" % (kind, d.GetNumberOfPoints()))
    check_record(d, kind, 4)
    Delete(s_)

# Voxels: an image turned into an unstructured grid; the core on the same split.
vox = MergeBlocks(Input=Wavelet(WholeExtent=[-6, 6, -6, 6, -6, 6]))
vox.UpdatePipeline()
vgrid = sm.Fetch(vox)
check(vgrid.GetCellType(0) == 11, "MergeBlocks of an image gives voxels")
vlo, vhi = vgrid.GetPointData().GetArray("RTData").GetRange()
vp = peak_points(vlo, vhi, width=0.05)
vs, _ = sample(vox, "RTData", vp, SamplingMethod="Exact", RepeatLevel=16)
vd = sm.Fetch(vs)
vtu = os.path.join(tmp, "voxel_tets.vtu")
split_to_tets(vgrid, vtu)
row = bench_count(vtu, "value", vp, "exact", ("--repeat", "16", "--unit-distance",
                                                "%.17g" % field(vd, "PBVRUnitDistance")))
check(vd.GetNumberOfPoints() > 0 and int(row["particles"]) == vd.GetNumberOfPoints(),
      "voxels: filter %d particles, core on the same tets %s" % (vd.GetNumberOfPoints(), row["particles"]))

# Cell data, as on the quadratic-tet mesh below, on a mesh made here: the
# Wavelet's tets with its values moved to the cells.
cgrid = PointDatatoCellData(Input=Tetrahedralize(Input=Wavelet(WholeExtent=[-5, 5, -5, 5, -5, 5])))
cgrid.UpdatePipeline()
clo, chi = cgrid.CellData["RTData"].GetRange()
cp = peak_points(clo, chi, width=0.2, alpha=0.3)
cs, _ = sample(cgrid, "RTData", cp, association="CELLS", SamplingMethod="Exact", RepeatLevel=4)
cd = sm.Fetch(cs)
check(cd.GetNumberOfPoints() > 0, "Wavelet tets with cell data: %d particles" % cd.GetNumberOfPoints())
check_record(cd, "Wavelet cell data", 4)
vtu = os.path.join(tmp, "wavelet_cell_tets.vtu")
split_to_tets(sm.Fetch(cgrid), vtu, cell_array="RTData")
row = bench_count(vtu, "value", cp, "exact", ("--repeat", "4", "--unit-distance", "%.17g" % field(cd, "PBVRUnitDistance")))
check(int(row["particles"]) == cd.GetNumberOfPoints(),
      "Wavelet cell data (each tet its own points): filter %d particles, core %s" % (cd.GetNumberOfPoints(), row["particles"]))
v = cd.GetPointData().GetNormals()
check(v is not None and max(abs(v.GetComponent(i, c)) for i in range(min(50, cd.GetNumberOfPoints())) for c in range(3)) == 0.0,
      "Wavelet cell data: constant per cell, zero normals")

# Cells that are not 3D beside tets, as in uGridEx below: a vertex, a line and
# a triangle added to the Wavelet's tets are skipped, and the filter says so.
from vtkmodules.vtkCommonDataModel import VTK_LINE, VTK_TRIANGLE, VTK_VERTEX, vtkUnstructuredGrid
mixed = vtkUnstructuredGrid()
mixed.DeepCopy(sm.Fetch(Tetrahedralize(Input=Wavelet(WholeExtent=[-4, 4, -4, 4, -4, 4]))))
ntets = mixed.GetNumberOfCells()
for kind, ids in ((VTK_VERTEX, [0]), (VTK_LINE, [0, 1]), (VTK_TRIANGLE, [0, 1, 2])):
    mixed.InsertNextCell(kind, len(ids), ids)
mixed_source = TrivialProducer()
mixed_source.GetClientSideObject().SetOutput(mixed)
mlo, mhi = mixed.GetPointData().GetArray("RTData").GetRange()
made = []
text = messages(lambda: made.append(sample(mixed_source, "RTData", [mlo, 0.3, 0.5, 0.0, mhi, 0.3, 0.5, 0.0],
                                           SamplingMethod="Exact", RepeatLevel=8, ImageResolution=256)[0]))
md = sm.Fetch(made[0])
check(md.GetNumberOfPoints() > 0 and "cells that are not 3D" in text,
      "%d tets and a vertex, a line, a triangle: %d particles, the skipped cells reported: %s"
      % (ntets, md.GetNumberOfPoints(), text.strip()[:120]))

# ---- the shared datasets ------------------------------------------------------
# Without a dataset, what the checks on it test is tested above on a mesh made here.
COVERED = {
    "spx.vtu": "the filter against the core on tets: the Wavelet's",
    "bluntfin_tets.vtu": "the filter against the core on tets: the Wavelet's",
    "disk_out_ref.ex2": "hexahedra and multiblocks: Unstructured Cell Types' and the Wavelet's two blocks",
    "kiefer_quadratic_tets.vtu": "cell data and quadratic tets: the Wavelet's cell data and Unstructured Cell Types'",
    "uGridEx.vtk": "the skipped 0D/1D/2D cells reported: the Wavelet's tets with a vertex, a line and a triangle",
    "PentaHexa.vtk": "wedges and hexahedra: Unstructured Cell Types'",
}


def dataset(name):
    path = os.path.join(data, name)
    if not os.path.exists(path):
        print("SKIP %s: not in %s (checked above on a mesh made here: %s)" % (name, data, COVERED[name]))
        return None
    return path


for name, array in (("spx.vtu", "density"), ("bluntfin_tets.vtu", "Density")):
    path = dataset(name)
    if not path:
        continue
    r = XMLUnstructuredGridReader(FileName=[path])
    r.UpdatePipeline()
    lo, hi = r.PointData[array].GetRange()
    p = peak_points(lo, hi, width=0.01, alpha=0.5)
    for method in ("Layered", "Exact"):
        s, _ = sample(r, array, p, SamplingMethod=method)
        d = sm.Fetch(s)
        check_record(d, "%s %s" % (name, method), 144)
        row = bench_count(path, array, p, method.lower())
        check(int(row["particles"]) == d.GetNumberOfPoints(),
              "%s %s: filter %d particles, core %s" % (name, method, d.GetNumberOfPoints(), row["particles"]))

path = dataset("disk_out_ref.ex2")
if path:
    r = ExodusIIReader(FileName=[path])
    r.PointVariables = ["Temp"]
    r.UpdatePipeline()
    lo, hi = r.PointData["Temp"].GetRange()
    p = peak_points(lo, hi, width=0.05)
    s, _ = sample(r, "Temp", p, SamplingMethod="Exact")
    out = sm.Fetch(s)
    parts = [x for x in leaves(out) if x is not None]
    n = sum(x.GetNumberOfPoints() for x in parts)
    check(n > 0, "disk_out_ref (hexahedra, multiblock): %d particles" % n)
    for x in parts:
        if x.GetNumberOfPoints():
            check_record(x, "disk_out_ref block", 144)
    merged = MergeBlocks(Input=r)
    merged.UpdatePipeline()
    grid = sm.Fetch(merged)
    grid.GetPointData().SetActiveScalars("Temp")
    vtu = os.path.join(tmp, "disk_tets.vtu")
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    g = vtkUnstructuredGrid()
    g.ShallowCopy(grid)
    for name in [g.GetPointData().GetArrayName(i) for i in range(g.GetPointData().GetNumberOfArrays())]:
        if name != "Temp":
            g.GetPointData().RemoveArray(name)
    split_to_tets(g, vtu)
    # u from the filter's record: its default counts the input's cells, not the tets
    row = bench_count(vtu, "value", p, "exact", ("--unit-distance", "%.17g" % field(parts[0], "PBVRUnitDistance")))
    check(int(row["particles"]) == n, "disk_out_ref: filter %d particles, core on the same tets %s" % (n, row["particles"]))

path = dataset("kiefer_quadratic_tets.vtu")
if path:
    r = XMLUnstructuredGridReader(FileName=[path])
    r.UpdatePipeline()
    arr = r.CellData.keys()[0]
    lo, hi = r.CellData[arr].GetRange()
    s, _ = sample(r, arr, peak_points(lo, hi, width=0.2, alpha=0.3), association="CELLS",
                  SamplingMethod="Exact", RepeatLevel=4)
    d = sm.Fetch(s)
    check(d.GetNumberOfPoints() > 0, "quadratic tets with cell data: %d particles" % d.GetNumberOfPoints())
    check_record(d, "kiefer", 4)
    vtu = os.path.join(tmp, "kiefer_tets.vtu")
    split_to_tets(sm.Fetch(r), vtu, cell_array=arr)
    row = bench_count(vtu, "value", peak_points(lo, hi, width=0.2, alpha=0.3), "exact",
                      ("--repeat", "4", "--unit-distance", "%.17g" % field(d, "PBVRUnitDistance")))
    # Its curved cells are subdivided further (docs/cells.md): other tets than
    # the 8 of vtkCell::Triangulate, the same volume, the count within noise.
    tets = int(d.GetFieldData().GetArray("PBVRCellCounts").GetValue(0))
    core = int(row["particles"])
    check(tets >= 8 * r.GetDataInformation().GetNumberOfCells() and
          abs(core - d.GetNumberOfPoints()) <= 4 * core ** 0.5,
          "kiefer (quadratic tets, cell data): the filter's %d tets, %d particles; the core's on 8 linear tets "
          "per quadratic tet, %d" % (tets, d.GetNumberOfPoints(), core))
    v = d.GetPointData().GetNormals()
    check(v is not None and max(abs(v.GetComponent(i, c)) for i in range(min(50, d.GetNumberOfPoints())) for c in range(3)) == 0.0,
          "cell scalars are constant per cell: zero normals")

for name, array in (("uGridEx.vtk", "scalars"), ("PentaHexa.vtk", "scalar2")):
    path = dataset(name)
    if not path:
        continue
    r = LegacyVTKReader(FileNames=[path])
    r.UpdatePipeline()
    lo, hi = r.PointData[array].GetRange()
    made = []
    text = messages(lambda: made.append(sample(r, array, [lo, 0.3, 0.5, 0.0, hi, 0.3, 0.5, 0.0],
                                               SamplingMethod="Exact", RepeatLevel=8, ImageResolution=256)[0]))
    d = sm.Fetch(made[0])
    check(d.GetNumberOfPoints() > 0, "%s: %d particles" % (name, d.GetNumberOfPoints()))
    if name == "uGridEx.vtk":
        check("cells that are not 3D" in text, "uGridEx: the skipped 0D/1D/2D cells are reported: " + text.strip()[:120])

print("%d failed" % len(failures))
sys.exit(1 if failures else 0)
