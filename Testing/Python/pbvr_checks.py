"""What the Python tests share: a PASS or FAIL line a check, the failed
ones kept in `failures` (the test fails when it is not empty), and the RMSE
of two pictures."""
import numpy as np

failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def rmse(a, b):
    return float(np.sqrt(((np.asarray(a, float) - np.asarray(b, float)) ** 2).mean()))


def png_rgb(png):
    """A PNG's RGB, a row a pixel (from the bottom row, as VTK reads it), 0 .. 1."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    r = vtkPNGReader()
    r.SetFileName(png)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float) / 255
