"""Meshes of higher-order and polyhedral cells made for the tests, and the
finely refined linear meshes they are compared with.

Every mesh covers u in [0, B]^3 (B blocks of unit cubes a side), bent by
bend(u) = (u0, u1, u2 + BEND (u0 - B/2)^2), and carries a point array
"f" = field(u) at its nodes, field one of the polynomials below. The bend is
quadratic and each field a polynomial of degree at most its cells' order in
u, so the cells' own interpolation reproduces both exactly: the mesh's field
is the analytic one, and a fine linear mesh of the same bend and field
(reference()) is the truth to compare pictures with.

  higher_order(cell_type, order, blocks, field)  cells of one VTK type
  reference(cells_per_side, blocks, field)        a structured grid of linear hexes
  hexes(n, field), polyhedra(n, field, split)     n^3 hexes, as hexes or polyhedra
"""
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIdList, vtkPoints
from vtkmodules.vtkCommonDataModel import (
    VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON, VTK_BIQUADRATIC_QUADRATIC_WEDGE, VTK_HEXAHEDRON, VTK_POLYHEDRON,
    VTK_QUADRATIC_LINEAR_WEDGE, VTK_TRIQUADRATIC_HEXAHEDRON, vtkBiQuadraticQuadraticHexahedron,
    vtkBiQuadraticQuadraticWedge, vtkCellArray, vtkQuadraticLinearWedge, vtkStructuredGrid,
    vtkTriQuadraticHexahedron, vtkUnstructuredGrid)
from vtkmodules.vtkFiltersSources import vtkCellTypeSource

BEND = 0.15


def chebyshev4(u, blocks):
    """Degree 4 in u (each axis's T4 over [-1, 1] across the blocks), in
    [0, 1]: a trough and a crest inside each of 2 blocks a side."""
    t = 2 * u / blocks - 1
    return ((8 * t ** 4 - 8 * t ** 2 + 1).sum(axis=1) + 3) / 6


def quadratic(u, blocks):
    """Degree 2 in u: a bowl, 1 at the centre, 0 at the corners."""
    t = 2 * u / blocks - 1
    return 1 - (t ** 2).sum(axis=1) / 3


def quadratic_xy(u, blocks):
    """Degree 2 across the wedges' triangles, linear along their axis (z):
    what a quadratic-linear wedge reproduces."""
    t = 2 * u / blocks - 1
    return 0.75 * (1 - (t[:, :2] ** 2).sum(axis=1) / 2) + 0.125 * (t[:, 2] + 1)


FIELDS = {"chebyshev4": chebyshev4, "quadratic": quadratic, "quadratic_xy": quadratic_xy}


def bend(u, blocks):
    x = u.copy()
    x[:, 2] += BEND * (u[:, 0] - blocks / 2) ** 2
    return x


def _finish(grid, u, blocks, field):
    """Points bent from u, and the field at them."""
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(bend(u, blocks), deep=True))
    grid.SetPoints(pts)
    f = numpy_to_vtk(FIELDS[field](u, blocks).astype(np.float64), deep=True)
    f.SetName("f")
    grid.GetPointData().SetScalars(f)
    return grid


def _from_templates(cell_type, blocks):
    """Cells that vtkCellTypeSource does not make, from their nodes'
    parametric coordinates: hexahedra one a block, wedges two (the second
    turned half a turn about the block's vertical axis); nodes shared by
    their position."""
    template = {VTK_TRIQUADRATIC_HEXAHEDRON: vtkTriQuadraticHexahedron,
                VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON: vtkBiQuadraticQuadraticHexahedron,
                VTK_QUADRATIC_LINEAR_WEDGE: vtkQuadraticLinearWedge,
                VTK_BIQUADRATIC_QUADRATIC_WEDGE: vtkBiQuadraticQuadraticWedge}[cell_type]()
    n = template.GetNumberOfPoints()
    pc = np.array(template.GetParametricCoords()).reshape(n, 3)
    shapes = [pc] if cell_type in (VTK_TRIQUADRATIC_HEXAHEDRON, VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON) \
        else [pc, np.column_stack([1 - pc[:, 0], 1 - pc[:, 1], pc[:, 2]])]
    ids, nodes, cells = {}, [], []
    for k in range(blocks):
        for j in range(blocks):
            for i in range(blocks):
                for shape in shapes:
                    cell = []
                    for p in shape + (i, j, k):
                        key = tuple(np.round(p * 6).astype(int))
                        if key not in ids:
                            ids[key] = len(nodes)
                            nodes.append(p)
                        cell.append(ids[key])
                    cells.append(cell)
    grid = vtkUnstructuredGrid()
    conn = vtkCellArray()
    conn.SetData(n, numpy_to_vtkIdTypeArray(np.array(cells, dtype=np.int64).ravel(), deep=True))
    grid.SetCells(cell_type, conn)
    return grid, np.array(nodes)


def higher_order(cell_type, order, blocks, field):
    """An unstructured grid of cells of `cell_type` (Lagrange cells of
    `order`) over u in [0, blocks]^3, bent, with the point array f."""
    if cell_type in (VTK_TRIQUADRATIC_HEXAHEDRON, VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON,
                     VTK_QUADRATIC_LINEAR_WEDGE, VTK_BIQUADRATIC_QUADRATIC_WEDGE):
        grid, u = _from_templates(cell_type, blocks)
    else:
        source = vtkCellTypeSource()
        source.SetCellType(cell_type)
        source.SetCellOrder(order)
        source.SetBlocksDimensions(blocks, blocks, blocks)
        source.SetOutputPrecision(1)  # double
        source.Update()
        grid = vtkUnstructuredGrid()
        grid.ShallowCopy(source.GetOutput())
        u = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
        grid.GetPointData().Initialize()
    return _finish(grid, u, blocks, field)


def reference(cells_per_side, blocks, field):
    """The same bend and field on a structured grid of cells_per_side^3
    linear hexahedra."""
    n = cells_per_side + 1
    g = np.linspace(0, blocks, n)
    w, v, s = np.meshgrid(g, g, g, indexing="ij")
    u = np.column_stack([s.ravel(), v.ravel(), w.ravel()])  # x fastest
    grid = vtkStructuredGrid()
    grid.SetDimensions(n, n, n)
    return _finish(grid, u, blocks, field)


def _lattice(n):
    g = np.linspace(0, 1, n + 1)
    w, v, s = np.meshgrid(g, g, g, indexing="ij")
    return np.column_stack([s.ravel(), v.ravel(), w.ravel()])


HEX = ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1))


def _corner_ids(n, i, j, k):
    return [(k + c) * (n + 1) ** 2 + (j + b) * (n + 1) + i + a for a, b, c in HEX]


def hexes(n, field):
    """n^3 linear hexahedra over [0, 1]^3 (u = x, no bend), point array f."""
    grid = vtkUnstructuredGrid()
    conn = [_corner_ids(n, i, j, k) for k in range(n) for j in range(n) for i in range(n)]
    cells = vtkCellArray()
    cells.SetData(8, numpy_to_vtkIdTypeArray(np.array(conn, dtype=np.int64).ravel(), deep=True))
    grid.SetCells(VTK_HEXAHEDRON, cells)
    return _finish_flat(grid, _lattice(n), field)


def _finish_flat(grid, x, field):
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(x, deep=True))
    grid.SetPoints(pts)
    f = numpy_to_vtk(FIELDS[field](x, 1).astype(np.float64), deep=True)
    f.SetName("f")
    grid.GetPointData().SetScalars(f)
    return grid


# The faces of a hexahedron and of the two prisms it is cut into along the
# diagonal plane through its corners 0, 2, 4, 6, by corner number, each
# wound outwards.
HEX_FACES = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))
PRISM_FACES = (((0, 2, 1), (4, 5, 6), (0, 1, 5, 4), (1, 2, 6, 5), (2, 0, 4, 6)),
               ((0, 3, 2), (4, 6, 7), (2, 3, 7, 6), (3, 0, 4, 7), (0, 2, 6, 4)))


def polyhedra(n, field, split):
    """The cells of hexes(n, field) as VTK_POLYHEDRON cells: each hexahedron
    as one polyhedron of 6 faces (split False), or cut into two triangular
    prisms of 5 faces each (split True)."""
    grid = vtkUnstructuredGrid()
    grid.Allocate(2 * n ** 3)
    shapes = PRISM_FACES if split else (HEX_FACES,)
    for k in range(n):
        for j in range(n):
            for i in range(n):
                corners = _corner_ids(n, i, j, k)
                for faces in shapes:
                    stream = vtkIdList()  # the face stream: faces, then each face's size and points
                    stream.InsertNextId(len(faces))
                    for face in faces:
                        stream.InsertNextId(len(face))
                        for c in face:
                            stream.InsertNextId(corners[c])
                    grid.InsertNextCell(VTK_POLYHEDRON, stream)
    return _finish_flat(grid, _lattice(n), field)
