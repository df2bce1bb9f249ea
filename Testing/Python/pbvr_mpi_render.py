"""mpi_render.py under `mpiexec -np N pvbatch`, for the tests that compare
pictures across rank counts (test_composite_mpi.py, test_mpi_progressive.py)."""
import os
import subprocess

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "mpi_render.py")
# pvpython initialised MPI itself: its Open MPI variables must not reach mpiexec.
ENV = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}


def mpi_render(mpiexec, pvbatch, plugin, mesh, array, ranks, png, modes, seed=1):
    """Runs mpi_render.py on `ranks` ranks into png (an old one removed
    first); returns its stdout, or None (with its output printed) when it
    failed or wrote no picture."""
    if os.path.exists(png):
        os.remove(png)
    run = subprocess.run([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", str(ranks), pvbatch,
                          SCRIPT, plugin, mesh, array, str(seed), png, modes],
                         capture_output=True, text=True, timeout=300, env=ENV)
    if run.returncode != 0 or not os.path.exists(png):
        print(run.stdout[-2000:], run.stderr[-2000:])
        return None
    return run.stdout


def picture(png):
    """A PNG's RGB, one row a pixel, integers 0 .. 255."""
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
