"""Higher-order and polyhedral cells as PBVR input, as a pvpython user shows
them:

  pvpython test_higher_order.py PLUGIN.so OUT_DIR CASE

The meshes are made here (pbvr_higher_order.py): 2 x 2 x 2 blocks, bent
(a quadratic shear), with a point field the cells reproduce exactly, so that
the picture of the same bend and field on a structured grid of 64^3 linear
hexahedra is the truth.
lagrange: VTK_LAGRANGE_HEXAHEDRON, _TETRAHEDRON and _WEDGE of order 4 with a
  field of degree 4 (a trough and a crest inside every cell): each picture
  equals the fine mesh's within MAX_RMSE_LAGRANGE (measured 0.0171 to
  0.0177, the fine mesh's two seeds 0.0171 apart; split at their nodes
  alone, as before, they were 0.062 to 0.092 off), and the cells were
  subdivided (the hexahedra at level 16: 8 x 6 x 16^3 tets).
quadratic, quadratic-wedge-pyramid: every quadratic 3D type VTK has (tetra,
  hexahedron, triquadratic and biquadratic-quadratic hexahedra; wedge,
  quadratic-linear and biquadratic-quadratic wedges, triquadratic pyramid
  and pyramid) with a field quadratic across z and linear along it (what the
  quadratic-linear wedge reproduces): within MAX_RMSE_QUADRATIC (measured
  0.0102 to 0.0107, the fine mesh's two seeds 0.0098 apart), except VTK's
  13-node pyramid, whose functions do not reproduce a quadratic field (3 %
  of its range off inside the cell), within MAX_RMSE_PYRAMID (measured
  0.023). Quadratic tets with a cell array sample too.
polyhedra: 12^3 hexahedra written as VTK_POLYHEDRON cells, whole (6 faces)
  and cut into two triangular prisms each (5 faces), against the same cells
  as VTK_HEXAHEDRON: within MAX_RMSE_POLYHEDRA (measured 0.0182 and 0.0196,
  the hexahedra's two seeds 0.0195 apart: VTK splits a polyhedron by the
  Delaunay tets of its points, other tets than a hexahedron's 5).
Every picture: Exact, R = 144, no budget, seed 7, the same opacity band,
Cool to Warm, shading off, 256 x 256 over black. Prints PASS or FAIL lines
with the figures (RMSE 0 to 1 per channel); exits 1 on a failure.
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_higher_order import higher_order, hexes, polyhedra, reference
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules import vtkCommonDataModel as dm
from pbvr_checks import check, failures, rmse, png_rgb

plugin, out, case = sys.argv[1:4]
LoadPlugin(plugin, remote=False, ns=globals())
os.makedirs(out, exist_ok=True)
MAX_RMSE_LAGRANGE = 0.025
MAX_RMSE_QUADRATIC = 0.015
MAX_RMSE_PYRAMID = 0.035
MAX_RMSE_POLYHEDRA = 0.025
BLOCKS = 2
REFERENCE_CELLS = 48

view = CreateRenderView(ViewSize=[256, 256])
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
Render(view)  # the first render resets the camera: the camera is set after it
lut = GetColorTransferFunction("f")
pwf = GetOpacityTransferFunction("f")


def producer(grid):
    p = TrivialProducer()
    p.GetClientSideObject().SetOutput(grid)
    return p


def picture(source, name, camera, seed=7):
    """The PBVR picture of `source` coloured by f, with an opacity band over
    [0.55, 0.9] (a shell around the field's crests)."""
    display = Show(source, view)
    ColorBy(display, ("POINTS", "f"))
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(0, 1)
    pwf.Points = [0, 0, 0.5, 0, 0.55, 0, 0.5, 0, 0.75, 0.9, 0.5, 0, 0.9, 0, 0.5, 0, 1, 0, 0.5, 0]
    display.SetRepresentationType("PBVR")
    display.ScalarOpacityUnitDistance = 0.05 * camera[3]
    display.Shading = 0
    display.SamplingMethod = "Exact"
    display.RepeatLevel = 144
    display.ParticleBudget = 0
    display.Seed = seed
    view.CameraPosition = camera[0]
    view.CameraFocalPoint = camera[1]
    view.CameraViewUp = camera[2]
    view.CameraViewAngle = 30
    png = os.path.join(out, name + ".png")
    SaveScreenshot(png, view, ImageResolution=[256, 256])
    Hide(source, view)
    return png_rgb(png)


def sampled(source, association="POINTS"):
    """The filter's tets and particles (Exact, R = 1, P = 64)."""
    sampler = PBVRLayeredSampling(Input=source, Scalars=[association, "f"], SamplingMethod="Exact",
                                  RepeatLevel=1, ImageResolution=64)
    data = servermanager.Fetch(sampler)
    counts = data.GetFieldData().GetArray("PBVRCellCounts")
    Delete(sampler)
    return (int(counts.GetValue(0)) if counts else 0), data.GetNumberOfPoints()


BENT = ([5.5, -4.0, 5.0], [1, 1, 1.3], [0, 0, 1], 2.0)  # position, focal point, up, size
UNIT = ([2.6, -1.6, 2.2], [0.5, 0.5, 0.5], [0, 0, 1], 1.0)


def against_reference(field, cells, bound, name):
    """Each (type, order, expected tets or None, bound) of `cells`, made with
    `field`, against the fine linear mesh of the same field."""
    fine = producer(reference(REFERENCE_CELLS, BLOCKS, field))
    truth = picture(fine, "reference-" + field, BENT)
    check((truth.max(axis=1) > 0.03).mean() > 0.1, "%s: the fine mesh's picture shows the volume (its noise: "
          "RMSE %.4f to seed 8's)" % (field, rmse(truth, picture(fine, "reference-seed-8", BENT, 8))))
    for cell_type, order, expected, limit in cells:
        label = "%s of order %d" % (dm.vtkCellTypes.GetClassNameFromTypeId(cell_type), order)
        mesh = higher_order(cell_type, order, BLOCKS, field)
        source = producer(mesh)
        tets, particles = sampled(source)
        if expected is not None:
            check(tets == expected, "%s: %d cells subdivided into %d tets (expected %d)"
                  % (label, mesh.GetNumberOfCells(), tets, expected))
        e = rmse(picture(source, "%s-%d" % (name, cell_type), BENT), truth)
        check(e <= (limit or bound), "%s: %d cells, %d tets, against %d^3 linear hexahedra: RMSE %.4f <= %.3f"
              % (label, mesh.GetNumberOfCells(), tets, REFERENCE_CELLS, e, limit or bound))


if case == "lagrange":
    against_reference("chebyshev4", [(dm.VTK_LAGRANGE_HEXAHEDRON, 4, 8 * 6 * 16 ** 3, None),
                                     (dm.VTK_LAGRANGE_TETRAHEDRON, 4, 96 * 16 ** 3, None),
                                     (dm.VTK_LAGRANGE_WEDGE, 4, 16 * 3 * 16 ** 3, None)], MAX_RMSE_LAGRANGE, "lagrange")
elif case == "quadratic":
    against_reference("quadratic_xy", [(t, 2, None, None) for t in (
        dm.VTK_QUADRATIC_TETRA, dm.VTK_QUADRATIC_HEXAHEDRON, dm.VTK_TRIQUADRATIC_HEXAHEDRON,
        dm.VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON)], MAX_RMSE_QUADRATIC, "quadratic")
    mesh = higher_order(dm.VTK_QUADRATIC_TETRA, 2, BLOCKS, "quadratic_xy")
    values = np.linspace(0, 1, mesh.GetNumberOfCells())
    a = numpy_to_vtk(values, deep=True)
    a.SetName("f")
    mesh.GetPointData().Initialize()
    mesh.GetCellData().SetScalars(a)
    tets, particles = sampled(producer(mesh), "CELLS")
    check(tets >= 8 * mesh.GetNumberOfCells() and particles > 0,
          "quadratic tets with a cell array: %d cells as %d tets, %d particles" % (mesh.GetNumberOfCells(), tets, particles))
elif case == "quadratic-wedge-pyramid":
    against_reference("quadratic_xy", [(t, 2, None, None) for t in (
        dm.VTK_QUADRATIC_WEDGE, dm.VTK_QUADRATIC_LINEAR_WEDGE, dm.VTK_BIQUADRATIC_QUADRATIC_WEDGE,
        dm.VTK_TRIQUADRATIC_PYRAMID)] + [(dm.VTK_QUADRATIC_PYRAMID, 2, None, MAX_RMSE_PYRAMID)],
        MAX_RMSE_QUADRATIC, "quadratic")
elif case == "polyhedra":
    cells = producer(hexes(12, "chebyshev4"))
    truth = picture(cells, "hexahedra", UNIT)
    check((truth.max(axis=1) > 0.03).mean() > 0.1, "12^3 hexahedra: the picture shows the volume (its noise: "
          "RMSE %.4f to seed 8's)" % rmse(truth, picture(cells, "hexahedra-seed-8", UNIT, 8)))
    for split, what in ((False, "whole (6 faces)"), (True, "cut into 2 prisms each (5 faces)")):
        mesh = polyhedra(12, "chebyshev4", split)
        source = producer(mesh)
        tets, _ = sampled(source)
        e = rmse(picture(source, "polyhedra-%d" % split, UNIT), truth)
        check(mesh.GetCellType(0) == dm.VTK_POLYHEDRON and e <= MAX_RMSE_POLYHEDRA,
              "12^3 hexahedra as %d polyhedra %s, %d tets, against the same cells as hexahedra: RMSE %.4f <= %.3f"
              % (mesh.GetNumberOfCells(), what, tets, e, MAX_RMSE_POLYHEDRA))
else:
    sys.exit("test_higher_order.py: no case %s" % case)

Delete(view)
print("FAILED" if failures else "PBVR_HIGHER_ORDER_OK")
sys.exit(1 if failures else 0)
