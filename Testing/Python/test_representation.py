"""The PBVR representation as a pvpython/pvbatch user drives it.

  pvpython test_representation.py PLUGIN.so OUT_DIR

On a tetrahedralised Wavelet (made here): Show(pbvr), SetRepresentationType('PBVR'),
SaveScreenshot, and checks that
  - 'PBVR' is among the representation types and the PBVR properties exist;
  - the picture shows the volume (the centre differs from the background) and
    is reproducible (a second screenshot is identical);
  - RepeatLevel 1 gives a different, noisier picture than the full R;
  - an opaque sphere in front of the particles occludes them: its pixels are
    the same with the particles shown or hidden;
  - a point selection over the view selects particles of the PBVR output.
Prints PASS or FAIL lines; exits 1 on a failure.
"""
import sys

import numpy as np
from paraview.simple import *
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

plugin, out = sys.argv[1], sys.argv[2]
LoadPlugin(plugin, remote=False, ns=globals())
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def shot(view, name):
    path = "%s/%s.png" % (out, name)
    SaveScreenshot(path, view, ImageResolution=[256, 256])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(256, 256, -1)[:, :, :3].astype(float)


wavelet = Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])
tets = Tetrahedralize(Input=wavelet)
tets.UpdatePipeline()
lo, hi = tets.PointData["RTData"].GetRange()
pwf = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, hi, 0.4, 0.5, 0])
lut = GetColorTransferFunction("RTData")
lut.RescaleTransferFunction(lo, hi)
pbvr = PBVRLayeredSampling(Input=tets)
pbvr.Scalars = ["POINTS", "RTData"]
pbvr.OpacityFunction = pwf
pbvr.LookupTable = lut
pbvr.RepeatLevel = 64
pbvr.ImageResolution = 256
pbvr.ComputeNormals = 1

view = CreateRenderView()
view.ViewSize = [256, 256]
view.OrientationAxesVisibility = 0
view.Background = [0, 0, 0]
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
display = Show(pbvr, view)
types = display.GetProperty("Representation").Available
check("PBVR" in types, "'PBVR' is a representation type (%s)" % ", ".join(types))
display.SetRepresentationType("PBVR")
check(display.Representation == "PBVR", "SetRepresentationType('PBVR')")
for name in ("RepeatLevel", "InteractiveRepeatLevel", "Shading", "LambertAmbient", "LambertDiffuse"):
    check(display.GetProperty(name) is not None, "property %s" % name)
view.ResetCamera()
full = shot(view, "pbvr-full")
again = shot(view, "pbvr-again")
centre = full[96:160, 96:160]
check(centre.mean() > 10, "the volume is drawn (centre mean %.1f of 255)" % centre.mean())
check(np.array_equal(full, again), "a second screenshot is identical")

display.RepeatLevel = 1
one = shot(view, "pbvr-r1")
rough = lambda a: np.abs(np.diff(a, axis=1)).mean()
check(not np.array_equal(one, full) and rough(one) > rough(full),
      "RepeatLevel 1 is noisier (mean neighbour difference %.2f vs %.2f)" % (rough(one), rough(full)))
display.RepeatLevel = 0

# An opaque sphere between the camera and the volume.
cam = view.GetActiveCamera()
pos, focal = np.array(cam.GetPosition()), np.array(cam.GetFocalPoint())
centre3 = focal + 0.55 * (pos - focal)
sphere = Sphere(Center=list(centre3), Radius=2.0, ThetaResolution=32, PhiResolution=32)
sdisp = Show(sphere, view)
sdisp.AmbientColor = sdisp.DiffuseColor = [0.2, 0.9, 0.3]
with_particles = shot(view, "sphere-front")
Hide(pbvr, view)
without = shot(view, "sphere-alone")
Show(pbvr, view)
green = (without[:, :, 1] > 60) & (without[:, :, 1] > 1.5 * without[:, :, 0])
for axis in (0, 1):  # away from the anti-aliased rim: 3 pixels in
    for shift in (-3, 3):
        green = green & np.roll(green, shift, axis=axis)
diff = np.abs(with_particles - without).max(axis=2)[green]
check(green.sum() > 200 and diff.max() == 0,
      "the sphere in front occludes the particles (%d sphere pixels, largest difference %d)"
      % (green.sum(), diff.max() if diff.size else -1))

Hide(sphere, view)

# Hardware selection through the representation.
SetActiveView(view)
SetActiveSource(pbvr)
SelectSurfacePoints(Rectangle=[64, 64, 192, 192], View=view)
selection = pbvr.GetSelectionInput(0)
picked = ExtractSelection(Input=pbvr)
picked.UpdatePipeline()
n = picked.GetDataInformation().GetNumberOfPoints()
check(n > 0, "a point selection over the view picks %d particles" % n)

# Delete the view before the interpreter exits: without it pvbatch ends with
# "GLXBadContext" after this sequence of screenshots and selections, with
# ParaView's own representations too (checked with "Points").
Delete(view)
print("FAILED" if failures else "PBVR_REPRESENTATION_OK")
sys.exit(1 if failures else 0)
