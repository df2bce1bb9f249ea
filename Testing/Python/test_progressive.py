"""The progressive passes of the PBVR representation, as a script drives them.

  pvpython test_progressive.py PLUGIN.so OUT_DIR [CPU|OpenGL]

On a tetrahedralised Wavelet (made here), on the path named (CPU by
default; the OpenGL path sums in float on the GPU), 128 x 128:
  - one-shot: ParticleBudget 0, RepeatLevel 24, Progressive Passes off: the
    24 passes kept and drawn at once;
  - progressive: a budget that keeps 3 passes, RepeatLevel 24, Noise Target
    0: Render() draws the 3 kept passes and samples the 21 others in chunks,
    not kept; the picture is pixel for pixel the one-shot picture;
  - a camera move starts again from the kept passes and finishes again;
  - with the default Noise Target the passes stop where the noise left is
    at most the target (or at RepeatLevel), and the noise falls with the
    passes;
  - region by region (Refine By Region, on by default; the CPU path
    alone): to Noise Target 3 both with it and without it reach the
    target; with it, the frame draws at most 0.8 times the particles of the
    frame without it, and the two pictures are within the noise of each
    other (RMSE at most 0.012, 3 levels, over the pixels); on the OpenGL
    path it changes nothing (the same passes, the same picture);
  - memory does not grow with R: RepeatLevel 4096 (1024 on the OpenGL
    path) drawn progressively holds at most 200 MiB more than RepeatLevel
    24 did (a chunk of passes; kept, the 4096 passes would take 2 GiB).
Prints PASS or FAIL lines; exits 1 on a failure.
"""
import sys

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

plugin, out = sys.argv[1], sys.argv[2]
PATH = sys.argv[3] if len(sys.argv) > 3 else "CPU"
LoadPlugin(plugin, remote=False, ns=globals())
failures = []
SIZE = 128


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def shot(view, name):
    path = "%s/progressive-%s-%s.png" % (out, PATH, name)
    SaveScreenshot(path, view, ImageResolution=[SIZE, SIZE])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).astype(int)


def info(display, name):
    display.UpdatePropertyInformation()
    return display.GetProperty(name).GetData()


def rss_mib():
    """The process's resident memory now (VmRSS)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


wavelet = Wavelet(WholeExtent=[-10, 10, -10, 10, -10, 10])
tets = Tetrahedralize(Input=wavelet)
tets.UpdatePipeline()
lo, hi = tets.PointData["RTData"].GetRange()
view = CreateRenderView()
view.ViewSize = [SIZE, SIZE]
view.OrientationAxesVisibility = 0
if hasattr(view, "UseColorPaletteForBackground"):
    view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.15]
display = Show(tets, view)
ColorBy(display, ("POINTS", "RTData"))
display.SetRepresentationType("PBVR")
lut = GetColorTransferFunction("RTData")
lut.RescaleTransferFunction(lo, hi)
pwf = GetOpacityTransferFunction("RTData")
pwf.Points = [lo, 0, 0.5, 0, hi, 0.5, 0.5, 0]
display.RenderPath = PATH
display.SamplingMethod = "Exact"
display.ImageResolution = 96
display.SampleForView = 0
view.ResetCamera()

# One-shot: every pass kept.
display.ParticleBudget = 0
display.RepeatLevel = 24
display.Refine = 0
Render(view)
one_shot = shot(view, "one-shot")
kept = info(display, "SampledRepeatLevel")
particles = info(display, "ParticleCount")
check(kept == 24 and info(display, "DrawnPasses") == 24,
      "one-shot: 24 passes kept and drawn (%d, %d)" % (kept, info(display, "DrawnPasses")))
per_pass = particles / 24.0

# Shading off (the default): the particles carry no normals; turning it
# on samples once more, with them, and shades the picture.
samplings = info(display, "NumberOfSamplings")
display.Shading = 1
Render(view)
shaded = shot(view, "shaded")
check(info(display, "NumberOfSamplings") == samplings + 1 and np.abs(shaded - one_shot).max() > 0,
      "Shading on samples again, with normals, and shades (%d samplings, from %d)"
      % (info(display, "NumberOfSamplings"), samplings))
display.Shading = 0
Render(view)
check(np.array_equal(shot(view, "unshaded"), one_shot),
      "Shading off again: the unshaded picture, pixel for pixel")

# Progressive: 3 kept, 21 sampled and drawn without being kept.
display.ParticleBudget = 3.5 * per_pass
display.Refine = 1
display.NoiseTarget = 0
Render(view)
progressive = shot(view, "progressive")
check(info(display, "SampledRepeatLevel") == 3,
      "progressive: the budget keeps 3 passes (%d)" % info(display, "SampledRepeatLevel"))
check(info(display, "DrawnPasses") == 24 and info(display, "Refining") == 0,
      "progressive: 24 passes drawn, finished (%d, refining %d)"
      % (info(display, "DrawnPasses"), info(display, "Refining")))
diff = np.abs(progressive - one_shot)
check(diff.max() == 0, "progressive == one-shot at R = 24, pixel for pixel (%d pixels differ, by up to %d)"
      % (int((diff.max(axis=1) > 0).sum()), diff.max()))
noise24 = info(display, "NoiseLeft")
rss24 = rss_mib()

# A camera move: the kept passes again, then finished again.
view.CameraPosition = [p + 5.0 for p in view.CameraPosition]
Render(view)
moved = shot(view, "moved")
check(info(display, "DrawnPasses") == 24 and np.abs(moved - one_shot).max() > 0,
      "a camera move draws the 24 passes again, of the new view (%d)" % info(display, "DrawnPasses"))

# The default target: stops at the target (after 16 passes at least) or at R.
display.RepeatLevel = 1024
display.NoiseTarget = 3.0
Render(view)
drawn, noise = info(display, "DrawnPasses"), info(display, "NoiseLeft")
particles_by_region = info(display, "LastParticleCount")
check(16 <= drawn and (noise <= 3.0 or drawn == 1024),
      "Noise Target 3: %d passes drawn, noise left %.2f levels" % (drawn, noise))
check(noise < noise24, "the noise falls with the passes (%.2f at 24, %.2f at %d)" % (noise24, noise, drawn))
by_region = shot(view, "by-region")

# Every pass everywhere, the same target.
display.RefineByRegion = 0
Render(view)
drawn_all, noise_all = info(display, "DrawnPasses"), info(display, "NoiseLeft")
particles_all = info(display, "LastParticleCount")
everywhere = shot(view, "everywhere")
check(16 <= drawn_all and (noise_all <= 3.0 or drawn_all == 1024),
      "Refine By Region off: %d passes drawn, noise left %.2f levels" % (drawn_all, noise_all))
rmse = float(np.sqrt((((by_region - everywhere) / 255.0) ** 2).mean()))
if PATH == "CPU":
    check(particles_by_region <= 0.8 * particles_all,
          "by region: %.0f particles drawn, against %.0f without (%.2f)"
          % (particles_by_region, particles_all, particles_by_region / particles_all))
    check(rmse <= 0.012, "by region and everywhere within the noise: RMSE %.4f" % rmse)
else:
    check(rmse == 0.0 and drawn_all == drawn, "OpenGL path: the same picture without it (RMSE %.4f, %d and %d passes)"
          % (rmse, drawn, drawn_all))
display.RefineByRegion = 1

# Memory does not grow with R.
most = 4096 if PATH == "CPU" else 1024  # llvmpipe's OpenGL: slower passes
display.RepeatLevel = most
display.NoiseTarget = 0
Render(view)
grown = rss_mib() - rss24
check(info(display, "DrawnPasses") == most,
      "RepeatLevel %d: %d passes drawn" % (most, info(display, "DrawnPasses")))
# At most the bound above the kept set: a chunk of passes (about
# 8 M particles, some 20 bytes each while sampled and drawn; on the OpenGL
# path also its GPU buffers, in Mesa's host memory here), flat in R.
bound = 200.0
check(grown <= bound, "RepeatLevel %d held %.1f MiB more than R = 24 (at most %.0f; %.0f particles a pass)"
      % (most, grown, bound, per_pass))

check(info(display, "LastRenderPath") == {"OpenGL": 1, "CPU": 2}[PATH],
      "drawn on the %s path (LastRenderPath %d)" % (PATH, info(display, "LastRenderPath")))

if failures:
    print("%d checks failed" % len(failures))
    sys.exit(1)
print("PBVR_PROGRESSIVE_OK")
