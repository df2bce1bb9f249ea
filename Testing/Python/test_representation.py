"""The PBVR representation as a pvpython/pvbatch user drives it.

  pvpython test_representation.py PLUGIN.so OUT_DIR

On a tetrahedralised Wavelet (made here): Show(pbvr), SetRepresentationType('PBVR'),
SaveScreenshot, and checks that
  - 'PBVR' is among the representation types and the PBVR properties exist;
  - the picture shows the volume (the centre differs from the background) and
    is reproducible (a second screenshot is identical);
  - RepeatLevel 1 gives a different, noisier picture than the full R;
  - Automatic draws on the CPU under llvmpipe, RenderPath OpenGL with OpenGL,
    and the two pictures agree within RMSE 0.01;
  - an opaque sphere in front of the particles occludes them on both paths:
    its pixels are the same with the particles shown or hidden;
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
# PBVR against the ray caster, RMSE of 4 x 4 pixel means (the ray caster
# draws thin lines along some of the Wavelet's tet faces, and PBVR has its
# ensemble noise; both average out in the blocks): measured 0.028 here
# (0.048 pixel by pixel).
RAYCAST_BOUND = 0.035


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
for name in ("StillRepeatLevel", "InteractiveRepeatLevel", "Shading", "LambertAmbient", "LambertDiffuse"):
    check(display.GetProperty(name) is not None, "property %s" % name)
view.ResetCamera()
full = shot(view, "pbvr-full")
again = shot(view, "pbvr-again")
centre = full[96:160, 96:160]
check(centre.mean() > 10, "the volume is drawn (centre mean %.1f of 255)" % centre.mean())
check(np.array_equal(full, again), "a second screenshot is identical")

display.StillRepeatLevel = 1
one = shot(view, "pbvr-r1")
rough = lambda a: np.abs(np.diff(a, axis=1)).mean()
check(not np.array_equal(one, full) and rough(one) > rough(full),
      "StillRepeatLevel 1 is noisier (mean neighbour difference %.2f vs %.2f)" % (rough(one), rough(full)))
display.StillRepeatLevel = 0

# The path that drew: the CPU under Xvfb's llvmpipe (Automatic), OpenGL
# when asked; the same picture within 0.01.
def info(d, name):
    d.UpdatePropertyInformation()
    return d.GetProperty(name).GetData()


def rmse(a, b):
    return float(np.sqrt(((a - b) ** 2).mean())) / 255.0


check(info(display, "LastRenderPath") == 2,
      "Automatic draws on the CPU under llvmpipe (LastRenderPath %d)" % info(display, "LastRenderPath"))
display.RenderPath = "OpenGL"
gl = shot(view, "pbvr-opengl")
check(info(display, "LastRenderPath") == 1, "RenderPath OpenGL draws with OpenGL")
check(rmse(gl, full) < 0.01, "the OpenGL and the CPU pictures agree (RMSE %.4f < 0.01)" % rmse(gl, full))

# An opaque sphere between the camera and the volume, on both paths.
cam = view.GetActiveCamera()
pos, focal = np.array(cam.GetPosition()), np.array(cam.GetFocalPoint())
centre3 = focal + 0.55 * (pos - focal)
sphere = Sphere(Center=list(centre3), Radius=2.0, ThetaResolution=32, PhiResolution=32)
sdisp = Show(sphere, view)
sdisp.AmbientColor = sdisp.DiffuseColor = [0.2, 0.9, 0.3]
for path in ("OpenGL", "CPU"):
    display.RenderPath = path
    with_particles = shot(view, "sphere-front-" + path)
    Hide(pbvr, view)
    without = shot(view, "sphere-alone")
    Show(pbvr, view)
    green = (without[:, :, 1] > 60) & (without[:, :, 1] > 1.5 * without[:, :, 0])
    for axis in (0, 1):  # away from the anti-aliased rim: 3 pixels in
        for shift in (-3, 3):
            green = green & np.roll(green, shift, axis=axis)
    diff = np.abs(with_particles - without).max(axis=2)[green]
    check(green.sum() > 200 and diff.max() == 0,
          "%s: the sphere in front occludes the particles (%d sphere pixels, largest difference %d)"
          % (path, green.sum(), diff.max() if diff.size else -1))
display.RenderPath = "Automatic"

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

Hide(pbvr, view)

# The representation on the grid itself: it samples the array it is coloured
# by with the array's opacity function.
lut.ApplyPreset("Cool to Warm", True)
grid = Show(tets, view)
ColorBy(grid, ("POINTS", "RTData"))
grid.SetRepresentationType("PBVR")
grid_pwf = GetOpacityTransferFunction("RTData")
grid_pwf.Points = [lo, 0, 0.5, 0, hi, 0.4, 0.5, 0]
check(grid.ScalarOpacityFunction.SMProxy is grid_pwf.SMProxy and grid.LookupTable.SMProxy is lut.SMProxy,
      "the grid's PBVR display has the array's opacity function and colour map")
check(grid.SamplingMethod == "Exact" and grid.RepeatLevel == 1024 and grid.ImageResolution == 0 and
      grid.Refine == 1 and grid.NoiseTarget == 4.0,
      "defaults: Exact, at most 1024 passes, progressive to 4 levels of noise, P from the view "
      "(%s, %d, %d, %d, %g)" % (grid.SamplingMethod, grid.RepeatLevel, grid.ImageResolution, grid.Refine,
                                grid.NoiseTarget))
grid.RepeatLevel = 64
view.ResetCamera()
first = shot(view, "grid-first")
n0 = info(grid, "NumberOfSamplings")
check(n0 >= 1 and info(grid, "SampledImageResolution") == 256,
      "the grid is sampled (%d times) at P = the view's height, 256 (%d)"
      % (n0, info(grid, "SampledImageResolution")))
check(first[96:160, 96:160].mean() > 10, "the grid's PBVR picture shows the volume (centre mean %.1f)"
      % first[96:160, 96:160].mean())
# Two methods' ensemble noise (the filter's Layered, the grid's Exact, R = 64),
# unshaded by default: measured 0.030 (the brighter unshaded picture's noise
# is larger in grey levels than the shaded one's was).
check(rmse(first, full) < 0.035, "it matches the filter's particles shown as PBVR (RMSE %.4f < 0.035)"
      % rmse(first, full))

# A colour edit: a redraw, no sampling.
lut.ApplyPreset("Viridis (matplotlib)", True)
recoloured = shot(view, "grid-viridis")
check(info(grid, "NumberOfSamplings") == n0 and rmse(recoloured, first) > 0.02,
      "a colour preset redraws without sampling (samplings %d -> %d, RMSE to before %.3f)"
      % (n0, info(grid, "NumberOfSamplings"), rmse(recoloured, first)))
lut.RescaleTransferFunction(lo, 0.5 * (lo + hi))
rescaled = shot(view, "grid-rescaled")
check(info(grid, "NumberOfSamplings") == n0 and rmse(rescaled, recoloured) > 0.01,
      "a colour range change redraws without sampling (RMSE to before %.3f)" % rmse(rescaled, recoloured))
lut.RescaleTransferFunction(lo, hi)

# An opacity edit: one sampling more, and a different picture.
grid_pwf.Points = [lo, 0, 0.5, 0, hi, 0.8, 0.5, 0]
opaque = shot(view, "grid-opaque")
check(info(grid, "NumberOfSamplings") == n0 + 1 and rmse(opaque, rescaled) > 0.02,
      "an opacity edit samples once more (%d) and changes the picture (RMSE %.3f)"
      % (info(grid, "NumberOfSamplings"), rmse(opaque, rescaled)))

# The particle size follows the view's height: sampled again when the
# particles would be drawn larger than Resample Factor (2) pixels.
n1 = info(grid, "NumberOfSamplings")
view.ViewSize = [400, 400]
Render(view)
check(info(grid, "NumberOfSamplings") == n1, "a 1.56 times taller view keeps the particles (%.2f to %.2f pixels)"
      % tuple(info(grid, "ParticlePixels")))
view.ViewSize = [640, 640]
Render(view)
sides = info(grid, "ParticlePixels")
check(info(grid, "NumberOfSamplings") == n1 + 1 and 0.7 <= sides[0] <= sides[1] <= 1.5,
      "a 2.5 times taller view samples again, its particles %.2f to %.2f pixels" % tuple(sides))
grid.ImageResolution = 128
Render(view)
check(info(grid, "SampledImageResolution") == 128, "an explicit ImageResolution overrides the view")
view.ViewSize = [256, 256]

# The budget lowers R, and says so in SampledRepeatLevel.
grid.ParticleBudget = 20000
Render(view)
check(0 < info(grid, "SampledRepeatLevel") < 64, "a budget of 20,000 particles lowers R to %d"
      % info(grid, "SampledRepeatLevel"))
Hide(tets, view)

# Solid colour: nothing to sample, and a message that says what to do.
from pbvr_messages import messages
solid = Show(tets, view)
ColorBy(solid, None)
text = messages(lambda: (solid.SetRepresentationType("PBVR"), Render(view)))
check("none is chosen: pick a point or cell array in the Coloring combo box" in text,
      "Solid Color: the message says to colour by an array")

Hide(tets, view)

# Against ParaView's own Volume representation with VTK's ray caster (Bunyk,
# the most faithful of VTK's unstructured volume mappers): the same grid,
# opacity function, colour map, unit distance and camera, shading off.
lut.ApplyPreset("Cool to Warm", True)
lut.RescaleTransferFunction(lo, hi)
grid_pwf.Points = [lo, 0, 0.5, 0, hi, 0.4, 0.5, 0]
grid.ImageResolution = 0
grid.ParticleBudget = 0
grid.RepeatLevel = 144
grid.Shading = 0
grid.ScalarOpacityUnitDistance = 1.0
Show(tets, view)
ColorBy(grid, ("POINTS", "RTData"))  # the Solid Color case above left it uncoloured
grid.SetRepresentationType("PBVR")
view.ResetCamera()
pbvr_picture = shot(view, "grid-vs-raycast-pbvr")
grid.SetRepresentationType("Volume")
grid.SelectMapper = "Bunyk ray cast"
raycast = shot(view, "grid-vs-raycast-volume")
blocks = lambda a: a.reshape(64, 4, 64, 4, 3).mean(axis=(1, 3))
e = rmse(blocks(pbvr_picture), blocks(raycast))
check(e < RAYCAST_BOUND, "the grid's PBVR picture against the ray caster's: RMSE of 4 x 4 means %.4f < %.3f "
      "(pixel by pixel %.4f)" % (e, RAYCAST_BOUND, rmse(pbvr_picture, raycast)))
grid.SetRepresentationType("PBVR")
Hide(tets, view)

# A multiblock of grids: PBVR is offered and samples every block.
shifted = Transform(Input=tets)
shifted.Transform.Translate = [25, 0, 0]
group = GroupDatasets(Input=[tets, shifted])
gdisp = Show(group, view)
ColorBy(gdisp, ("POINTS", "RTData"))
check("PBVR" in gdisp.GetProperty("Representation").Available, "a multiblock of grids offers PBVR")
gdisp.SetRepresentationType("PBVR")
gdisp.RepeatLevel = 16
view.ResetCamera()
both = shot(view, "multiblock")
left, right = both[:, :128], both[:, 128:]
check(info(gdisp, "NumberOfSamplings") >= 1 and left.mean() > 5 and right.mean() > 5,
      "both blocks are sampled and drawn (left mean %.1f, right mean %.1f)" % (left.mean(), right.mean()))
Hide(group, view)

# A constant array: nothing to show, and a message that says so.
const = Calculator(Input=tets, Function="1", ResultArrayName="one")
cdisp = Show(const, view)
ColorBy(cdisp, ("POINTS", "one"))
text = messages(lambda: (cdisp.SetRepresentationType("PBVR"), Render(view)))
check("The array 'one' has one value (1) on this grid: PBVR shows no structure by it" in text,
      "a constant array: the message says so")
Hide(const, view)

# Delete the view before the interpreter exits: without it pvbatch ends with
# "GLXBadContext" after this sequence of screenshots and selections, with
# ParaView's own representations too (checked with "Points").
Delete(view)
print("FAILED" if failures else "PBVR_REPRESENTATION_OK")
sys.exit(1 if failures else 0)
