"""The view decides what the PBVR representation samples, as a pvpython user sees it.

  pvpython test_view_sampling.py PLUGIN.so OUT_DIR [DATA_DIR]

On a tetrahedralised Wavelet (made here), shown with PBVR at 256 x 256:
  - the first picture samples once, the whole grid (SampledCellFraction 1);
  - an orbit of 360 degrees in 30-degree steps, a still frame at each step,
    does not sample again (the particles stay within Resample Factor pixels),
    after the first sampling and after one sized for the camera;
  - zoomed 4 times (a quarter of the view's height): the still frame samples
    again, a fraction of the cells (those outside the view are left out),
    its particles measure 0.7 to 1.5 pixels (ParticlePixels), and frames
    while the camera moves (InteractiveRender) sample nothing;
  - zoomed there, panned away and back: the picture and the particle count
    are those of the first visit, pixel for pixel (the particles depend on
    the camera, not on its history);
  - a camera framing one eighth of the grid samples at most 45 % of its
    cells (the view's column through the grid, with its margin);
  - a budget that R = 1 cannot meet in a zoomed view: the particles are made
    coarser with a warning that says so, and the next still frames (the
    same camera, a slight turn) do not sample again;
  - the camera close in (particles of several levels): the OpenGL and the
    CPU pictures agree within RMSE 0.01;
  - Sample For View off: the whole grid, and the zoom samples nothing.
With DATA_DIR/spx.vtu (the SPX mesh; skipped with a message without it):
zoomed 2 and 4 times at R = 144, the region's mean brightness is within 2 %
of the same region of the unzoomed picture (measured 0.0 % and 0.3 %), and
the particles measure 0.7 to 1.5 pixels. Prints PASS or FAIL lines; exits 1
on a failure.
"""
import math
import os
import sys

import numpy as np
from paraview.simple import *
from pbvr_messages import messages
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

plugin, out = sys.argv[1], sys.argv[2]
data = sys.argv[3] if len(sys.argv) > 3 else ""
LoadPlugin(plugin, remote=False, ns=globals())
failures = []
S = 256
BRIGHTNESS_TOLERANCE = 0.02


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def make_view():
    view = CreateView("RenderView")
    view.ViewSize = [S, S]
    view.UseFXAA = 0
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    return view


def shot(view, name):
    path = "%s/view-%s.png" % (out, name)
    SaveScreenshot(path, view, ImageResolution=[S, S])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(S, S, -1)[:, :, :3].astype(float)


def info(d, name):
    d.UpdatePropertyInformation()
    return d.GetPropertyValue(name)


def zoom(cam, k):
    """A zoom by k about the view's centre: the view's height divided by k."""
    half = math.tan(math.radians(cam.GetViewAngle() / 2))
    cam.SetViewAngle(2 * math.degrees(math.atan(half / k)))


def show(source, array, view):
    d = Show(source, view)
    d.SetRepresentationType("PBVR")
    ColorBy(d, ("POINTS", array))
    view.ResetCamera()
    Render(view)
    return d


# ---- the Wavelet ---------------------------------------------------------
wavelet = Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])
tets = Tetrahedralize(Input=wavelet)
tets.UpdatePipeline()
view = make_view()
d = show(tets, "RTData", view)
d.RepeatLevel = 32
Render(view)
cam = view.GetActiveCamera()
n0 = info(d, "NumberOfSamplings")
check(info(d, "SampledCellFraction") == 1.0, "the first sampling takes the whole grid")
for step in range(12):
    cam.Azimuth(30)
    Render(view)
sides = info(d, "ParticlePixels")
print("orbit: samplings %d, particle sides %.2f to %.2f pixels" % (info(d, "NumberOfSamplings") - n0, sides[0], sides[1]))
check(info(d, "NumberOfSamplings") == n0, "an orbit of 360 degrees samples nothing again")
check(0.5 <= sides[0] <= sides[1] <= 2.0, "the orbit's particles stay within 2 pixels")

# The same orbit after the full view was sampled for the camera (a zoom in
# and out samples it sized by depth): particles from the far side come
# nearer, still within the factor.
zoom(cam, 4)
Render(view)
zoom(cam, 0.25)
Render(view)
n_sized = info(d, "NumberOfSamplings")
largest = 0.0
for step in range(12):
    cam.Azimuth(30)
    Render(view)
    largest = max(largest, info(d, "ParticlePixels")[1])
print("orbit after a sampling sized for the camera: samplings %d, particles up to %.2f pixels"
      % (info(d, "NumberOfSamplings") - n_sized, largest))
check(info(d, "NumberOfSamplings") == n_sized and largest <= 2.0,
      "an orbit of the camera-sized full view samples nothing again")
n0 = info(d, "NumberOfSamplings")

zoom(cam, 4)
view.SMProxy.InteractiveRender()
check(info(d, "NumberOfSamplings") == n0, "a frame while the camera moves samples nothing")
Render(view)
sides = info(d, "ParticlePixels")
fraction = info(d, "SampledCellFraction")
print("zoom 4: samplings %d (%s), cells sampled %.3f, particle sides %.2f to %.2f pixels"
      % (info(d, "NumberOfSamplings") - n0, info(d, "LastSamplingReason"), fraction, sides[0], sides[1]))
check(info(d, "NumberOfSamplings") == n0 + 1, "the still frame after a zoom by 4 samples again")
check("pixels" in info(d, "LastSamplingReason"), "the reason names the particles' size")
check(0.7 <= sides[0] <= sides[1] <= 1.5, "the zoomed particles measure 0.7 to 1.5 pixels")
check(fraction < 0.6, "the zoomed view leaves out the cells outside it")
first = shot(view, "zoom-a")
count = info(d, "ParticleCount")
focal, position = list(cam.GetFocalPoint()), list(cam.GetPosition())
for axis_shift in (6.0, -6.0):  # far past the margin, then back
    cam.SetFocalPoint(focal[0] + axis_shift, focal[1], focal[2])
    cam.SetPosition(position[0] + axis_shift, position[1], position[2])
    Render(view)
    cam.SetFocalPoint(*focal)
    cam.SetPosition(*position)
    Render(view)
again = shot(view, "zoom-a-again")
print("there and back: samplings %d, count %d then %d, %d pixels differ"
      % (info(d, "NumberOfSamplings") - n0, count, info(d, "ParticleCount"), int((first != again).any(axis=2).sum())))
check(info(d, "NumberOfSamplings") >= n0 + 3, "the pans sampled again")
check(info(d, "ParticleCount") == count and (first == again).all(),
      "back at the first camera: the same particles and the same picture")

# A view of one eighth of the grid: from the front, centred on a quadrant,
# the view's height at the focal plane 20 / sqrt(8), so that the image holds
# one eighth of the grid's cross-section (a column through its depth).
cam.SetViewAngle(30)
cam.SetViewUp(0, 1, 0)
cam.SetFocalPoint(5, 5, 0)
distance = (20 / math.sqrt(8)) / 2 / math.tan(math.radians(15))
cam.SetPosition(5, 5, distance)
Render(view)
fraction = info(d, "SampledCellFraction")
print("a view of one eighth: cells sampled %.3f" % fraction)
check(fraction <= 0.30, "a view of one eighth samples at most 30 %% of the cells (%.1f %%)" % (100 * fraction))

# A budget that R = 1 cannot meet in the zoomed view: the particles are made
# coarser, a warning says how much, and the still frames after it (the same
# camera, then a slight turn) do not sample again.
d.ParticleBudget = 20000
view.ResetCamera()
Render(view)
zoom(cam, 4)
text = messages(lambda: Render(view))
sides = info(d, "ParticlePixels")
n3 = info(d, "NumberOfSamplings")
print("zoom 4 under a budget of 20,000: R %d, particles %.2f to %.2f pixels; %s"
      % (info(d, "SampledRepeatLevel"), sides[0], sides[1], text.strip().splitlines()[-1:] if text else "no warning"))
check(info(d, "SampledRepeatLevel") == 1 and sides[1] > 1.5 and "times larger (coarser)" in text,
      "the budget coarsens the particles at R = 1, and says so")
Render(view)
cam.Azimuth(2)
Render(view)
check(info(d, "NumberOfSamplings") == n3, "the coarsened particles are not sampled again for their size")
d.ParticleBudget = 4000000

# The camera close in (a dolly of 3 from the full view): the particles come
# in several levels, drawn alike by the CPU and with OpenGL.
view.ResetCamera()
Render(view)
n2 = info(d, "NumberOfSamplings")
cam.Dolly(3)
Render(view)
sides = info(d, "ParticlePixels")
check(info(d, "NumberOfSamplings") == n2 + 1, "a dolly of 3 samples again")
cpu = shot(view, "dolly-cpu")
d.RenderPath = "OpenGL"
Render(view)
gl = shot(view, "dolly-gl")
path = info(d, "LastRenderPath")
d.RenderPath = "Automatic"
diff = float(np.sqrt((((cpu - gl) / 255.0) ** 2).mean()))
print("dolly 3: particles %.2f to %.2f pixels, OpenGL against CPU RMSE %.4f" % (sides[0], sides[1], diff))
check(path == 1 and diff < 0.01, "particles of several levels: the OpenGL and the CPU pictures agree (RMSE %.4f)" % diff)

d.SampleForView = 0
view.ResetCamera()
Render(view)
n1 = info(d, "NumberOfSamplings")
check(info(d, "SampledCellFraction") == 1.0 and info(d, "ParticlePixels")[1] == 0.0,
      "Sample For View off: the whole grid")
zoom(cam, 4)
Render(view)
check(info(d, "NumberOfSamplings") == n1, "Sample For View off: a zoom samples nothing")
Delete(d)
Delete(view)

# ---- SPX: the brightness across zooms -------------------------------------
spx = os.path.join(data, "spx.vtu")
if not os.path.exists(spx):
    print("SKIP the SPX brightness check: needs %s for SPX's measured brightness across zooms "
          "(bench.view_sampling checks it on a synthetic mesh)" % spx)
else:
    reader = XMLUnstructuredGridReader(FileName=[spx])
    view = make_view()
    d = show(reader, "density", view)
    d.ParticleBudget = 0  # R = 144 at every zoom
    d.RepeatLevel = 144
    Render(view)
    cam = view.GetActiveCamera()
    full = shot(view, "spx-1")
    for k in (2, 4):
        angle = cam.GetViewAngle()
        zoom(cam, k)
        Render(view)
        img = shot(view, "spx-%d" % k)
        n = S // k
        a = (S - n) // 2
        ref = full[a:a + n, a:a + n].mean()
        ratio = img.mean() / ref
        sides = info(d, "ParticlePixels")
        print("SPX zoom %d: R %d, region brightness %.3f zoomed against %.3f (ratio %.4f), particle sides %.2f to %.2f pixels"
              % (k, info(d, "SampledRepeatLevel"), img.mean(), ref, ratio, sides[0], sides[1]))
        check(info(d, "SampledRepeatLevel") == 144, "SPX zoom %d: R = 144" % k)
        check(abs(ratio - 1) <= BRIGHTNESS_TOLERANCE, "SPX zoom %d: the region's brightness within 2 %%" % k)
        check(0.7 <= sides[0] <= sides[1] <= 1.5, "SPX zoom %d: particles of 0.7 to 1.5 pixels" % k)
        cam.SetViewAngle(angle)
        Render(view)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("PBVR_VIEW_SAMPLING_OK")
