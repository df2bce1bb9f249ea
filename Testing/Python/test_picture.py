"""The main job's picture script runs and draws the particles.

  pvpython test_picture.py PVBATCH PLUGIN.so OUTDIR

Runs pbvr_picture.py under pvbatch on the embedded mesh (R = 8, P = 128)
and checks the PNG: its size, and that the particles cover between 5 % and
80 % of it (the background is 0.1, 0.1, 0.15).
"""
import os
import subprocess
import sys

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

pvbatch, plugin, outdir = sys.argv[1:4]
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "pbvr_picture.py")
png = os.path.join(outdir, "test_picture.png")
if os.path.exists(png):
    os.remove(png)
run = subprocess.run([pvbatch, script, plugin, png, "--repeat", "8", "--resolution", "128"],
                     capture_output=True, text=True)
print(run.stdout)
print(run.stderr[-2000:])
failures = 0
if run.returncode != 0 or not os.path.exists(png):
    print("FAIL pbvr_picture.py exited %d without a picture" % run.returncode)
    sys.exit(1)
reader = vtkPNGReader()
reader.SetFileName(png)
reader.Update()
img = reader.GetOutput()
dims = img.GetDimensions()
pixels = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(-1, img.GetNumberOfScalarComponents())[:, :3]
background = (26, 26, 38)  # 0.1, 0.1, 0.15 in 8 bits
covered = float(((abs(pixels.astype(int) - background)).max(axis=1) > 8).mean())
print("picture %dx%d, particles cover %.1f %%" % (dims[0], dims[1], 100 * covered))
ok = dims[:2] == (128, 128) and 0.05 < covered < 0.8
print("ok" if ok else "FAIL")
sys.exit(0 if ok else 1)
