"""Composite data as PBVR input, as a pvpython user opens it:

  pvpython test_composite.py PLUGIN.so OUT_DIR exodus DATA_DIR
  pvpython test_composite.py PLUGIN.so OUT_DIR vtpc   MESH.vtu
  pvpython test_composite.py PLUGIN.so OUT_DIR mixed  MESH.vtu

exodus: DATA_DIR/disk_out_ref.ex2 opened with OpenDataFile (ParaView's IOSS
  reader: a vtkPartitionedDataSetCollection) and with the legacy
  ExodusIIReader (a vtkMultiBlockDataSet), each shown as PBVR, coloured by
  Temp: 'PBVR' is offered, the two pictures agree within MAX_RMSE (measured:
  identical), and the filter's particles of the two are the same, in the
  same order (the readers number the points differently but give the same
  cells, and the particles depend on the cells' points only). The filter's
  output has its input's form (a collection for a collection). Exits 77
  (skip) without the file.
vtpc: MESH.vtu (make_meshes.py's peak-16.vtu) written here as a .vtpc (2
  partitioned datasets of 2 partitions) and a .vtpd (4 partitions), read
  back with OpenDataFile and shown as PBVR: the picture of the plain grid
  (measured: identical), and the filter makes the plain grid's particles.
mixed: a nested multiblock of the mesh's cells in two blocks at different
  depths beside a grid of triangles only and one of vertices only: the
  picture of the tets alone (u fixed), and exactly one warning, naming the 2
  blocks of 4 skipped. With a polydata sphere too (ParaView's Geometry
  representation, not the grid's, with PBVR's default sampling settings):
  PBVR draws the grids with the array's opacity function. The filter and the
  representation each warn once, naming the 3 blocks of 5.
Every picture: Exact, R = 32, P = 256, no budget, the view not deciding,
256 x 256 over black. Prints PASS or FAIL lines; exits 1 on a failure.
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_messages import messages
from pbvr_pieces import partitions, write_collection
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

plugin, out, case, where = sys.argv[1:5]
LoadPlugin(plugin, remote=False, ns=globals())
os.makedirs(out, exist_ok=True)
MAX_RMSE = 0.01  # against the same data as one grid or another reader's
SKIPPED = "blocks have no 3D cell"
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def output_of(proxy):
    proxy.UpdatePipeline()
    return proxy.GetClientSideObject().GetOutputDataObject(0)


def leaves(data):
    if not data.IsA("vtkCompositeDataSet"):
        return [data]
    it = data.NewIterator()
    it.InitTraversal()
    found = []
    while not it.IsDoneWithTraversal():
        found.append(it.GetCurrentDataObject())
        it.GoToNextItem()
    return found


def picture(source, array, name, **settings):
    """The PBVR picture of a source coloured by a point array, its particle
    count, the representation types offered and what was logged from Show
    to the picture."""
    view = CreateRenderView(ViewSize=[256, 256])
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    shown = {}

    def show():
        display = shown["display"] = Show(source, view)
        shown["offered"] = display.GetProperty("Representation").Available
        ColorBy(display, ("POINTS", array))
        display.SetRepresentationType("PBVR")
        settings.update(SamplingMethod="Exact", RepeatLevel=32, ImageResolution=256, ParticleBudget=0,
                        SampleForView=0, Seed=1)
        for k, v in settings.items():
            setattr(display, k, v)
        view.ResetCamera()
        Render(view)

    log = messages(show)
    display, offered = shown["display"], shown["offered"]
    png = os.path.join(out, name + ".png")
    SaveScreenshot(png, view, ImageResolution=[256, 256])
    display.UpdatePropertyInformation()
    count = display.GetProperty("ParticleCount").GetData()
    Delete(view)
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    image = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float) / 255
    return image, count, offered, log


def rmse(a, b):
    return float(np.sqrt(((a - b) ** 2).mean()))


def particles(source, array):
    """The filter's particle positions, block after block."""
    f = PBVRLayeredSampling(Input=source, Scalars=["POINTS", array], SamplingMethod="Exact",
                            RepeatLevel=4, ImageResolution=256)
    data = output_of(f)
    points = [vtk_to_numpy(x.GetPoints().GetData()) for x in leaves(data) if x and x.GetNumberOfPoints()]
    return data, (np.concatenate(points) if points else np.zeros((0, 3)))


def same_picture(a, b, what):
    (ia, na, offered, _), (ib, nb, _, _) = a, b
    check("PBVR" in offered, "%s: 'PBVR' is offered" % what)
    lit = (ia.max(axis=1) > 0).mean()
    check(na == nb and na > 0 and lit > 0.05 and rmse(ia, ib) <= MAX_RMSE,
          "%s: %d and %d particles, %.0f %% of the view lit, RMSE %.4f <= %.2f%s"
          % (what, na, nb, 100 * lit, rmse(ia, ib), MAX_RMSE, " (identical)" if np.array_equal(ia, ib) else ""))


def exodus():
    path = os.path.join(where, "disk_out_ref.ex2")
    if not os.path.exists(path):
        print("SKIP: %s absent" % path)
        sys.exit(77)
    ioss, legacy = OpenDataFile(path), ExodusIIReader(FileName=[path])
    check(output_of(ioss).IsA("vtkPartitionedDataSetCollection") and output_of(legacy).IsA("vtkMultiBlockDataSet"),
          "OpenDataFile gives a %s, ExodusIIReader a %s" % (output_of(ioss).GetClassName(), output_of(legacy).GetClassName()))
    same_picture(picture(ioss, "Temp", "exodus-ioss"), picture(legacy, "Temp", "exodus-legacy"),
                 "disk_out_ref.ex2 by the IOSS reader against ExodusIIReader")
    (di, pi), (_, pl) = particles(ioss, "Temp"), particles(legacy, "Temp")
    check(di.IsA("vtkPartitionedDataSetCollection"), "the filter's output of a collection is a %s" % di.GetClassName())
    check(len(pi) > 0 and np.array_equal(pi, pl), "the filter's %d and %d particles are the same, in order" % (len(pi), len(pl)))


def vtpc():
    from vtkmodules.vtkCommonDataModel import vtkPartitionedDataSet
    from vtkmodules.vtkIOParallelXML import vtkXMLPartitionedDataSetWriter
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    collection = write_collection(where, os.path.join(out, "mesh.vtpc"), 2, 2)
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(where)
    reader.Update()
    parts = vtkPartitionedDataSet()
    for i, part in enumerate(partitions(reader.GetOutput(), 4)):
        parts.SetPartition(i, part)
    writer = vtkXMLPartitionedDataSetWriter()
    writer.SetInputData(parts)
    writer.SetFileName(os.path.join(out, "mesh.vtpd"))
    writer.Write()
    grid = XMLUnstructuredGridReader(FileName=[where])
    plain = picture(grid, "scalar", "plain")
    _, plain_particles = particles(grid, "scalar")
    order = lambda p: p[np.lexsort(p.T[::-1])]
    for name, kind in (("mesh.vtpc", "vtkPartitionedDataSetCollection"), ("mesh.vtpd", "vtkPartitionedDataSet")):
        source = OpenDataFile(os.path.join(out, name))
        data = output_of(source)
        check(data.IsA(kind) and len(leaves(data)) == 4, "%s reads as a %s of 4 partitions" % (name, data.GetClassName()))
        same_picture(picture(source, "scalar", name.replace(".", "-")), plain, "%s against the plain grid" % name)
        _, p = particles(source, "scalar")
        check(len(p) > 0 and np.array_equal(order(p), order(plain_particles)),
              "%s: the filter makes the plain grid's %d particles (%d)" % (name, len(plain_particles), len(p)))


def geometry_picture(source):
    """Grids beside polydata: ParaView's Geometry representation, whose PBVR
    samples the grids at its default settings with the array's opacity
    function. What was logged."""
    view = CreateRenderView(ViewSize=[256, 256])
    shown = {}

    def show():
        display = shown["display"] = Show(source, view)
        ColorBy(display, ("POINTS", "scalar"))
        display.SetRepresentationType("PBVR")
        Render(view)

    log = messages(show)
    display = shown["display"]
    display.UpdatePropertyInformation()
    count = display.GetProperty("ParticleCount").GetData()
    check(display.GetXMLName() == "GeometryRepresentation" and count > 0 and
          display.ScalarOpacityFunction.SMProxy == GetOpacityTransferFunction("scalar").SMProxy,
          "grids beside polydata: %s draws PBVR (%d particles) with the array's opacity function"
          % (display.GetXMLName(), count))
    Delete(view)
    return log


def mixed():
    from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    from vtkmodules.vtkFiltersCore import vtkAppendFilter, vtkTriangleFilter
    from vtkmodules.vtkFiltersGeneral import vtkVertexGlyphFilter
    from vtkmodules.vtkFiltersSources import vtkPlaneSource, vtkSphereSource
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(where)
    reader.Update()
    a, b = partitions(reader.GetOutput(), 2)
    sphere = vtkSphereSource()
    sphere.SetRadius(0.5)
    plane, split, dots = vtkPlaneSource(), vtkTriangleFilter(), vtkVertexGlyphFilter()
    split.SetInputConnection(plane.GetOutputPort())
    dots.SetInputConnection(sphere.GetOutputPort())
    grids = []  # inside the mesh: a grid of triangles only, a grid of vertices only
    for s in (split, dots):
        g = vtkAppendFilter()
        g.SetInputConnection(s.GetOutputPort())
        g.Update()
        grids.append(g.GetOutput())
    sphere.Update()

    def tree(*extra):
        inner, last, top = vtkMultiBlockDataSet(), vtkMultiBlockDataSet(), vtkMultiBlockDataSet()
        for k, block in enumerate((a, grids[0])):
            inner.SetBlock(k, block)
        last.SetBlock(0, b)
        for k, block in enumerate((inner, grids[1], last) + extra):
            top.SetBlock(k, block)
        source = PVTrivialProducer()
        source.GetClientSideObject().SetOutput(top)
        return source

    tets = XMLUnstructuredGridReader(FileName=[where])
    # u fixed: ParaView's default, as for Volume, counts every block's cells
    # (with it the pictures differ by an RMSE of 0.0007).
    shown = picture(tree(), "scalar", "mixed", ScalarOpacityUnitDistance=0.05)
    same_picture(shown, picture(tets, "scalar", "tets", ScalarOpacityUnitDistance=0.05),
                 "a nested multiblock with grids of triangles and of vertices against its tets alone")
    f = PBVRLayeredSampling(Input=tree(sphere.GetOutput()), Scalars=["POINTS", "scalar"], RepeatLevel=4,
                            ImageResolution=128)
    geometry = geometry_picture(tree(sphere.GetOutput()))
    for what, log, told in (("the representation", shown[3], "2 of 4 blocks"),
                            ("the filter, with a polydata block too", messages(f.UpdatePipeline), "3 of 5 blocks"),
                            ("the representation, with a polydata block too", geometry, "3 of 5 blocks")):
        check(log.count(SKIPPED) == 1 and told in log and "not 3D" not in log,
              "%s warns once: %s" % (what, log.strip().splitlines()[-1:] if log.strip() else "nothing"))


{"exodus": exodus, "vtpc": vtpc, "mixed": mixed}[case]()
print("FAIL " + "; ".join(failures) if failures else "PBVR_COMPOSITE_OK")
sys.exit(1 if failures else 0)
