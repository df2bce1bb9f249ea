"""Colour by one array, opacity by another, as a pvpython user sets it:

  pvpython test_opacity_array.py PLUGIN.so MESH.vtu OUT_DIR

MESH is make_meshes.py's peak-16-position.vtu: a peak ("scalar", 0 to 1,
high at the centre) and "position" ((x + 1) / 2, 0 to 1 along x). The grid
is coloured by position (Cool to Warm over [0, 1]) with
UseSeparateOpacityArray on and OpacityArrayName = scalar: the opacity
function (the colour array's, as ParaView links it for Volume: 0 at 0.2 to
0.8 at 1 of scalar) sets the density, the colour map colours position.
  - PBVR (Exact, R = 144, no budget) against ParaView's Volume with the
    same settings (projected tetrahedra): RMSE <= MAX_RMSE_VOLUME;
  - the colour follows position: the blob's left half (low x) is bluer than
    its right half, in both pictures;
  - the separate array changes the picture (against the same display with
    it off: RMSE > MIN_CHANGE), and Volume's too (the properties are
    Volume's, shared with PBVR's one way: were the plugin to expose PBVR's
    own under the same names, Volume would no longer see them);
  - with it off again the PBVR picture is the one it was before it was
    ever turned on, pixel for pixel (the particles are bit-identical);
  - an opacity array the grid lacks is warned of and the colour array
    sampled (the picture of the display with the separate array off).
Every picture: unit distance 0.1, shading off, the same camera, 256 x 256
over black. Prints PASS or FAIL lines with the figures (RMSE 0 to 1 a
channel); exits 1 on a failure.
"""
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_checks import check, failures, rmse, png_rgb

plugin, mesh, out = sys.argv[1:4]
LoadPlugin(plugin, remote=False, ns=globals())
os.makedirs(out, exist_ok=True)
MAX_RMSE_VOLUME = 0.05
MIN_CHANGE = 0.1


reader = XMLUnstructuredGridReader(FileName=[mesh])
view = CreateRenderView(ViewSize=[256, 256])
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
Render(view)  # the first render resets the camera: the camera is set after it
display = Show(reader, view)
ColorBy(display, ("POINTS", "position"))
lut = GetColorTransferFunction("position")
pwf = GetOpacityTransferFunction("position")
lut.ApplyPreset("Cool to Warm", True)
display.ScalarOpacityUnitDistance = 0.1
display.Shading = 0
display.SamplingMethod = "Exact"
display.ParticleBudget = 0
display.Seed = 7


SEPARATE_POINTS = [0.2, 0, 0.5, 0, 1.0, 0.8, 0.5, 0]  # over scalar
OFF_POINTS = [0.2, 0, 0.5, 0, 1.0, 0.1, 0.5, 0]  # over position: the whole box at a low opacity


def picture(representation, name, separate, repeat=144, opacity="scalar", points=None):
    """The picture of the display as `representation` with the separate
    opacity array on or off; the opacity function's points are set after
    the array (ParaView rescales the function to the opacity array's range
    when it is chosen)."""
    display.SetRepresentationType(representation)
    display.UseSeparateOpacityArray = int(separate)
    display.OpacityArrayName = ["POINTS", opacity]
    display.RepeatLevel = repeat
    lut.RescaleTransferFunction(0.0, 1.0)
    pwf.Points = points or (SEPARATE_POINTS if separate else OFF_POINTS)
    view.CameraPosition = [0.4, -2.6, 1.6]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 0, 1]
    view.CameraViewAngle = 30
    png = os.path.join(out, name + ".png")
    SaveScreenshot(png, view, ImageResolution=[256, 256])
    return png_rgb(png).reshape(256, 256, 3)


def blueness(image):
    """Blue minus red over the lit pixels of the left and the right half."""
    lit = image.max(axis=2) > 0.1
    halves = []
    for half in (slice(0, 128), slice(128, 256)):
        part, mask = image[:, half], lit[:, half]
        halves.append(float((part[..., 2] - part[..., 0])[mask].mean()) if mask.any() else 0.0)
    return halves


before = picture("PBVR", "pbvr-off-before", False, repeat=16)
pbvr = picture("PBVR", "pbvr-separate", True)
volume = picture("Volume", "volume-separate", True)
e = rmse(pbvr, volume)
check(e <= MAX_RMSE_VOLUME, "PBVR against ParaView's Volume, colour by position, opacity by scalar: RMSE %.4f <= %.2f"
      % (e, MAX_RMSE_VOLUME))
for name, image in (("PBVR", pbvr), ("Volume", volume)):
    left, right = blueness(image)
    check(left > right + 0.1, "%s: the colour follows position, the left half bluer than the right (blue - red %.3f "
          "against %.3f)" % (name, left, right))
volume_off = picture("Volume", "volume-off", False)
e = rmse(volume, volume_off)
check(e > MIN_CHANGE, "Volume with the plugin loaded: the separate array changes its picture (RMSE %.4f against it off)"
      % e)
after = picture("PBVR", "pbvr-off-after", False, repeat=16)
e = rmse(pbvr, after)
check(e > MIN_CHANGE, "PBVR: the separate array changes the picture (RMSE %.4f against it off)" % e)
differ = int((np.abs(after - before) > 0).any(axis=2).sum())
check(differ == 0, "PBVR with the separate array off again: the picture of before it was turned on (%d pixels differ)"
      % differ)
missing = picture("PBVR", "pbvr-missing", True, repeat=16, opacity="nothing", points=OFF_POINTS)
differ = int((np.abs(missing - before) > 0).any(axis=2).sum())
check(differ == 0, "an opacity array the grid lacks: the colour array sampled, as with it off (%d pixels differ)"
      % differ)
Delete(view)
print("FAILED" if failures else "PBVR_OPACITY_ARRAY_OK")
sys.exit(1 if failures else 0)
