"""The meshes the synthetic variants of the MPI and GUI tests read in place of
SPX and Blunt Fin:

  pvpython make_meshes.py PBVR_MAKE_MESH OUT_DIR

pbvr-make-mesh makes Testing/Synthetic's mesh (n^3 cubes over [-1, 1]^3, 6
tets each) with the Marschner-Lobb field; here its point array "scalar"
becomes that field times a Gaussian peak at the centre, exp(-r^2 / w^2),
scaled to [0, 1]: like SPX's density, most of the volume lies near the
minimum, so an opacity ramp over the range makes a few hundred thousand
particles rather than millions (the plain field fills the cube), and the
GUI test's custom range, 0.3 to 0.8, keeps the peak's core.

  OUT_DIR/peak-16.vtu  16^3 cubes (24,576 tets), w = 0.4: the MPI tests'
                       rendered mesh (4 pieces) and the GUI tests' mesh
  OUT_DIR/peak-10.vtu  10^3 cubes (6,000 tets), w = 0.5: the MPI tests'
                       second mesh (3 pieces)
  OUT_DIR/peak-16.vtpc peak-16.vtu as a partitioned dataset collection of 2
                       datasets of 2 partitions each (the cells in order):
                       the composite GUI and MPI tests' file
  OUT_DIR/peak-16-position.vtu peak-16.vtu with a second point array,
                       "position", (x + 1) / 2 (0 to 1 along x): colour by
                       position and opacity by scalar, the separate opacity
                       array's tests (not negative: ParaView's Volume colours
                       by the magnitude there)
  OUT_DIR/peak-16-series.pvd six steps of peak-16.vtu's mesh (the same
                       points and cells), the peak at x = -0.5 + 0.2 k in
                       step k (peak-16-step{k}.vtu): the time-series tests'

ctest runs it as the fixture synthetic.meshes; the files are made again each time.
"""
import os
import subprocess
import sys

import numpy as np
from pbvr_pieces import write_collection
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter



def write_series(grid, xyz, ml, width, steps=6):
    """The peak moved along x, a step each, with the mesh unchanged."""
    step_grid = grid.NewInstance()
    step_grid.ShallowCopy(grid)  # its own point data: grid keeps its scalars
    with open(os.path.join(out, "peak-16-series.pvd"), "w") as pvd:
        pvd.write('<VTKFile type="Collection" version="0.1"><Collection>\n')
        for k in range(steps):
            centre = np.array([-0.5 + 0.2 * k, 0.0, 0.0])
            peak = ml * np.exp(-((xyz - centre) ** 2).sum(axis=1) / width ** 2)
            value = numpy_to_vtk((peak / peak.max()).astype(np.float32), deep=True)
            value.SetName("scalar")
            step_grid.GetPointData().SetScalars(value)
            writer = vtkXMLUnstructuredGridWriter()
            writer.SetInputData(step_grid)
            writer.SetFileName(os.path.join(out, "peak-16-step%d.vtu" % k))
            if not writer.Write():
                sys.exit("FAIL cannot write peak-16-step%d.vtu" % k)
            pvd.write('<DataSet timestep="%d" file="peak-16-step%d.vtu"/>\n' % (k, k))
        pvd.write("</Collection></VTKFile>\n")


make_mesh, out = sys.argv[1:3]
os.makedirs(out, exist_ok=True)
for name, n, width in (("peak-16", 16, 0.4), ("peak-10", 10, 0.5)):
    pvtu = os.path.join(out, name + "-ml.pvtu")
    run = subprocess.run([make_mesh, pvtu, str(n), "1", "marschner-lobb"], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit("FAIL pbvr-make-mesh %s exited %d: %s" % (name, run.returncode, run.stderr))
    piece = pvtu.replace(".pvtu", "_0.vtu")
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(piece)
    reader.Update()
    grid = reader.GetOutput()
    xyz = vtk_to_numpy(grid.GetPoints().GetData()).astype(np.float64)
    ml = vtk_to_numpy(grid.GetPointData().GetArray("scalar")).astype(np.float64)
    peak = ml * np.exp(-(xyz ** 2).sum(axis=1) / width ** 2)
    value = numpy_to_vtk((peak / peak.max()).astype(np.float32), deep=True)
    value.SetName("scalar")
    grid.GetPointData().RemoveArray("scalar")
    grid.GetPointData().SetScalars(value)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetInputData(grid)
    writer.SetFileName(os.path.join(out, name + ".vtu"))
    if not writer.Write():
        sys.exit("FAIL cannot write %s.vtu" % name)
    if name == "peak-16":
        write_series(grid, xyz, ml, width)
        position = numpy_to_vtk(((xyz[:, 0] + 1) / 2).astype(np.float32), deep=True)
        position.SetName("position")
        grid.GetPointData().AddArray(position)
        writer.SetFileName(os.path.join(out, name + "-position.vtu"))
        if not writer.Write():
            sys.exit("FAIL cannot write %s-position.vtu" % name)
        grid.GetPointData().RemoveArray("position")
    os.remove(piece)
    os.remove(pvtu)
    lo, hi = value.GetRange()
    print("%s.vtu: %d^3 cubes, %d tets, scalar in [%.4f, %.4f]" % (name, n, grid.GetNumberOfCells(), lo, hi))
write_collection(os.path.join(out, "peak-16.vtu"), os.path.join(out, "peak-16.vtpc"), 2, 2)
print("peak-16.vtpc: peak-16.vtu in 2 partitioned datasets of 2 partitions")
print("PBVR_MESHES_OK")
