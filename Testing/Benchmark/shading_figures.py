"""Shading of the PBVR representation, beside ParaView's own Volume.

  PBVR_PROGRESSIVE=off pvbatch shading_figures.py PLUGIN.so OUT_DIR [SIZE]

For the oxygen post (Pressure) and Blunt Fin (Density) of ../shared/data,
renders with one colour map, opacity function, unit distance and camera:
  - PBVR, Shading on, Normals Flat (each tet's own gradient);
  - PBVR, Shading on, Normals Smooth (interpolated from the points' gradients);
  - PBVR, Shading off;
  - ParaView's Volume representation, unshaded (its default), with VTK's
    Bunyk ray caster and with projected tetrahedra;
and prints, for each picture, its RMSE against each Volume picture (in
[0, 1] units, of 4 x 4 pixel means, which average out PBVR's ensemble
noise), the mean brightness of the covered pixels relative to the
unshaded PBVR picture, and the seconds of the screenshot (sampling
included where the normals changed). Writes OUT_DIR/shading-<data>-<case>.png
(SIZE x SIZE, default 320) and OUT_DIR/shading-<data>.png, the flat, smooth,
unshaded and Volume pictures (the scene's reference mapper) as a 2 x 2
mosaic, each SIZE / 2.
The Bunyk ray caster is the reference on the oxygen post; on Blunt Fin its
picture differs from both PBVR's and projected tetrahedra's (which agree),
so projected tetrahedra are the reference there.
"""
import os
import sys
import time

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.util.numpy_support import numpy_to_vtk

plugin, out = sys.argv[1], sys.argv[2]
size = int(sys.argv[3]) if len(sys.argv) > 3 else 320
data = os.environ.get("PBVR_DATA", os.path.join(os.path.dirname(__file__), "../../../shared/data"))
LoadPlugin(plugin, remote=False, ns=globals())  # noqa: F405

# name, file, array, opacity (fractions of the range, opacity), azimuth, elevation, reference
SCENES = [
    ("oxygen-post", "oxygen_post_tets.vtu", "Pressure",
     [(0.0, 0.0), (0.5, 0.0), (0.6, 0.5), (0.7, 0.0), (1.0, 0.0)], 30, 35, "bunyk"),
    ("bluntfin", "bluntfin_tets.vtu", "Density",
     [(0.0, 0.0), (0.2, 0.0), (0.3, 0.5), (0.4, 0.0), (1.0, 0.0)], -40, 25, "pt"),
]
CASES = [("flat", "PBVR", 1, "Flat"), ("smooth", "PBVR", 1, "Smooth"), ("off", "PBVR", 0, "Smooth"),
         ("bunyk", "Volume", 0, "Bunyk ray cast"), ("pt", "Volume", 0, "Projected tetra")]


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


def write_png(path, a):
    h, w, _ = a.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    img.GetPointData().SetScalars(numpy_to_vtk(a.reshape(-1, 3).astype(np.uint8), deep=1))
    wr = vtkPNGWriter()
    wr.SetFileName(path)
    wr.SetInputData(img)
    wr.Write()


def rmse(a, b):
    return float(np.sqrt(((a - b) ** 2).mean())) / 255.0


def blocks(a):
    h, w, _ = a.shape
    return a[: h // 4 * 4, : w // 4 * 4].reshape(h // 4, 4, w // 4, 4, 3).mean(axis=(1, 3))


def half(a):
    h, w, _ = a.shape
    return a[: h // 2 * 2, : w // 2 * 2].reshape(h // 2, 2, w // 2, 2, 3).mean(axis=(1, 3))


def mosaic(pictures, reference):
    """flat | smooth over unshaded | reference (rows bottom-up, as VTK's)."""
    top = np.concatenate([half(pictures["flat"]), half(pictures["smooth"])], axis=1)
    bottom = np.concatenate([half(pictures["off"]), half(pictures[reference])], axis=1)
    return np.concatenate([bottom, top], axis=0)


def scene(name, fname, array, opacity, azimuth, elevation, reference):
    reader = XMLUnstructuredGridReader(FileName=[os.path.join(data, fname)])  # noqa: F405
    reader.UpdatePipeline()
    lo, hi = reader.PointData[array].GetRange()
    b = reader.GetDataInformation().GetBounds()
    diag = float(np.linalg.norm([b[1] - b[0], b[3] - b[2], b[5] - b[4]]))
    view = CreateRenderView()  # noqa: F405
    view.ViewSize = [size, size]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.32, 0.34, 0.43]  # ParaView's default
    d = Show(reader, view)  # noqa: F405
    ColorBy(d, ("POINTS", array))  # noqa: F405 (it rescales: set the functions after it)
    lut = GetColorTransferFunction(array)  # noqa: F405
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pwf = GetOpacityTransferFunction(array)  # noqa: F405
    pts = []
    for f, a in opacity:
        pts += [lo + f * (hi - lo), a, 0.5, 0.0]
    pwf.Points = pts
    d.ScalarOpacityUnitDistance = diag / 64.0
    d.SetRepresentationType("PBVR")
    d.RenderPath = "CPU"
    d.ImageResolution = 0
    d.RepeatLevel = 256
    d.ParticleBudget = 0
    d.Shading = 0
    Render(view)  # noqa: F405 (the first render resets the camera: set it after)
    view.ResetCamera()
    cam = view.GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    view.ResetCamera()
    cam.Zoom(1.3)
    pictures, seconds = {}, {}
    for case, rep, shading, normals in CASES:
        d.SetRepresentationType(rep)
        if rep == "Volume":
            d.SelectMapper = normals
        else:
            d.Shading = shading
            d.Normals = normals
        t0 = time.time()
        path = os.path.join(out, "shading-%s-%s.png" % (name, case))
        SaveScreenshot(path, view, ImageResolution=[size, size])  # noqa: F405
        seconds[case] = time.time() - t0
        pictures[case] = read_png(path)
    write_png(os.path.join(out, "shading-%s.png" % name), mosaic(pictures, reference))
    bg = 255.0 * np.array(view.Background)
    covered = np.abs(blocks(pictures["off"]) - bg).sum(axis=2) > 30
    print("%s (%s, %d x %d, u = D/64, R = 256, Exact, CPU path; reference %s):"
          % (name, array, size, size, reference))
    print("  %-7s %12s %12s %11s %8s" % ("case", "RMSE bunyk", "RMSE pt", "brightness", "seconds"))
    for case, rep, shading, normals in CASES:
        b = blocks(pictures[case])
        bright = b.sum(axis=2)[covered].mean() / blocks(pictures["off"]).sum(axis=2)[covered].mean()
        print("  %-7s %12.4f %12.4f %11.3f %8.1f" % (case, rmse(b, blocks(pictures["bunyk"])),
                                                  rmse(b, blocks(pictures["pt"])), bright, seconds[case]))
    Delete(d)  # noqa: F405
    Delete(reader)  # noqa: F405
    Delete(view)  # noqa: F405


if os.environ.get("PBVR_PROGRESSIVE", "") != "off":
    print("note: PBVR_PROGRESSIVE is not off: the pictures include the progressive passes")
for s in SCENES:
    scene(*s)
