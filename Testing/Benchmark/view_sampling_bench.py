"""The view deciding what PBVR samples, timed and measured: CSV on stdout.

  pvbatch view_sampling_bench.py PLUGIN.so MESH ARRAY [--runs N] [--size S]
          [--region X,Y] [--budget B] [--opacity-scale F] [--chart OUT.png]

The mesh shown with PBVR and every default (512 x 512 unless --size), the
camera reset, then zoomed 2 and 4 times about a point of the view (--region:
fractions of its width and height, default 0.5,0.5, the centre), each zoom a
half (a quarter) of the view's height, then back to the full view (zoom 1
again: sampled again with the mesh already read, the fair baseline of a
zoom's time). For every view, in one invocation:

  view_sampled  the still frame with Sample For View (the default): its wall
                time from the camera change to the picture (sampling and
                drawing; the first picture's from Show, the file read), the particles, R, the particle sides in view in
                pixels, the fraction of cells sampled;
  whole_grid    the same camera with Sample For View off (the particle side
                l = D / P of the full view, the whole grid): its picture's
                time once sampled, and its particles' side in pixels (the
                full view's side times the zoom);
  brightness    with no budget (R = 144 at every zoom): the mean of the
                zoomed picture over the mean of the same region of the
                unzoomed picture (1: the zoom keeps the brightness);
  eighth        views of one eighth of the mesh: looking down -z, the
                view's square at the focal plane (the box's middle) one
                eighth of the box's x-y cross-section, centred on the box's
                centre and on the centres of its four quarters (zoom 0 to 4
                names them), with the default View Margin of 0.25 and
                with none: the fraction of cells sampled.

--budget sets the Particle Budget of the timed views (default: the
representation's, 4,000,000); --opacity-scale F makes the opacity a
ramp from 0 to F over the array's range (default 1, ParaView's default
ramp; lower it where R = 144 would pass the filter's 200 M particles). Repeated --runs times (default 3), the runs interleaved. --chart draws seconds and particles against the zoom.
"""
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pbvr_bench_options import option  # noqa: E402

import numpy as np  # noqa: E402
from paraview.simple import *  # noqa: E402,F403
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

args = sys.argv[1:]
runs = int(option(args, "--runs", "3"))
size = int(option(args, "--size", "512"))
region = [float(v) for v in option(args, "--region", "0.5,0.5").split(",")]
budget = option(args, "--budget", None)
chart = option(args, "--chart", None)
opacity_scale = float(option(args, "--opacity-scale", "1"))
plugin, mesh, array = args[:3]
LoadPlugin(plugin, remote=False, ns=globals())  # noqa: F405
name = os.path.splitext(os.path.basename(mesh))[0]
shots = "/tmp/pbvr-view-bench-%d" % os.getpid()
os.makedirs(shots, exist_ok=True)


def info(d, prop):
    d.UpdatePropertyInformation()
    return d.GetPropertyValue(prop)


def picture(view, tag):
    path = os.path.join(shots, tag + ".png")
    SaveScreenshot(path, view, ImageResolution=[size, size])  # noqa: F405
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(size, size, -1)[:, :, :3].astype(float)


def setup(follow, no_budget):
    view = CreateRenderView()  # noqa: F405
    view.ViewSize = [size, size]
    view.OrientationAxesVisibility = 0
    view.UseFXAA = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0, 0, 0]
    reader = OpenDataFile(mesh)  # noqa: F405
    setup.reader = reader
    t0 = time.time()  # from Show: picking PBVR may already sample
    d = Show(reader, view)  # noqa: F405
    ColorBy(d, ("POINTS", array))  # noqa: F405
    d.RescaleTransferFunctionToDataRange(True)
    d.SetRepresentationType("PBVR")
    lo, hi = reader.PointData[array].GetRange()
    pwf = GetOpacityTransferFunction(array)  # noqa: F405 (one a session: set anew each time)
    pwf.Points = [lo, 0.0, 0.5, 0.0, hi, opacity_scale, 0.5, 0.0]
    d.SampleForView = follow
    if no_budget:
        d.ParticleBudget = 0
    elif budget is not None:
        d.ParticleBudget = float(budget)
    view.ResetCamera()
    Render(view)  # noqa: F405
    return view, d, time.time() - t0


def aim(view, k):
    """Zoom by k about the region's point: the view's height divided by k,
    the camera turned to look at the point (its view angle kept tan-exact)."""
    cam = view.GetActiveCamera()
    base = view.__dict__.setdefault("_pbvr_base", (cam.GetPosition(), cam.GetFocalPoint(), cam.GetViewAngle()))
    cam.SetPosition(*base[0])
    cam.SetFocalPoint(*base[1])
    cam.SetViewAngle(base[2])
    half = math.tan(math.radians(base[2] / 2))
    # the point's direction from the eye, in the reset view's frame
    cam.Yaw(-math.degrees(math.atan((region[0] - 0.5) * 2 * half)))
    cam.Pitch(math.degrees(math.atan((region[1] - 0.5) * 2 * half)))
    cam.SetViewAngle(2 * math.degrees(math.atan(half / k)))


rows = []


def report(case, run, k, seconds, d, sides, brightness):
    row = (case, name, run, k, seconds, info(d, "LastSamplingSeconds"), info(d, "LastRenderSeconds"),
           info(d, "ParticleCount"), info(d, "SampledRepeatLevel"), sides[0], sides[1],
           info(d, "SampledCellFraction"), brightness)
    rows.append(row)
    print("%s,%s,%d,%d,%.3f,%.3f,%.3f,%d,%d,%.3f,%.3f,%.4f,%.4f" % row)
    sys.stdout.flush()


print("case,mesh,run,zoom,seconds,sampling_seconds,frame_seconds,particles,R,side_min_px,side_max_px,cells_sampled,brightness_ratio")
for run in range(runs):
    for follow in (1, 0):
        view, d, first = setup(follow, False)
        case = "view_sampled" if follow else "whole_grid"
        for step, k in enumerate((1, 2, 4, 1)):
            if step > 0:
                aim(view, k)
                t0 = time.time()
                Render(view)  # noqa: F405
                seconds = time.time() - t0
            else:
                seconds = first
            sides = info(d, "ParticlePixels")
            if follow and step == 0:  # the first picture's particles are l = D / P, as whole_grid's
                full_sides = list(sides)
            if not follow:  # the full view's particles, seen k times larger
                sides = [k * v for v in full_sides]
            report(case if step < 3 else case + "_again", run, k, seconds, d, sides, float("nan"))
        Delete(d)  # noqa: F405
        Delete(view)  # noqa: F405
    # brightness across zooms at R = 144
    view, d, first = setup(1, True)
    full = picture(view, "full")
    for k in (1, 2, 4):
        if k > 1:
            aim(view, k)
            Render(view)  # noqa: F405
        img = picture(view, "zoom%d" % k)
        n = size // k
        x0 = int(round(region[0] * size - n / 2))
        y0 = int(round((1 - region[1]) * size - n / 2))  # image rows run downwards
        ref = full[y0:y0 + n, x0:x0 + n].mean()
        sides = info(d, "ParticlePixels")
        report("brightness", run, k, float("nan"), d, sides, img.mean() / ref)
    Delete(d)  # noqa: F405
    Delete(view)  # noqa: F405

# Views of one eighth: the fraction of cells sampled.
view, d, first = setup(1, False)
b = setup.reader.GetDataInformation().GetBounds()
cx, cy, cz = (b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2
side = math.sqrt((b[1] - b[0]) * (b[3] - b[2]) / 8)
cam = view.GetActiveCamera()
cam.SetViewAngle(30)
cam.SetViewUp(0, 1, 0)
distance = side / 2 / math.tan(math.radians(15))
for margin in (0.25, 0.0):
    d.ViewMargin = margin
    for i, (fx, fy) in enumerate(((0.5, 0.5), (0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75))):
        x, y = b[0] + fx * (b[1] - b[0]), b[2] + fy * (b[3] - b[2])
        cam.SetFocalPoint(x, y, cz)
        cam.SetPosition(x, y, cz + distance)
        t0 = time.time()
        Render(view)  # noqa: F405
        report("eighth_margin_%g" % margin, 0, i, time.time() - t0, d, info(d, "ParticlePixels"), float("nan"))
Delete(d)  # noqa: F405
Delete(view)  # noqa: F405

if chart:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    for case, style in (("view_sampled", "o-"), ("whole_grid", "s--"), ("view_sampled_again", "x"),
                        ("whole_grid_again", "+")):
        for run in range(runs):
            sel = [r for r in rows if r[0] == case and r[2] == run]
            ax[0].plot([r[3] for r in sel], [r[4] for r in sel], style, color="C0" if case.startswith("view") else "C1",
                       label=case if run == 0 else None)
            ax[1].plot([r[3] for r in sel], [r[10] for r in sel], style, color="C0" if case.startswith("view") else "C1",
                       label=case if run == 0 else None)
    ax[0].set_xlabel("zoom")
    ax[0].set_ylabel("seconds to the still picture")
    ax[0].set_title("zoom 1: the first picture (file read); x, +: back at zoom 1", fontsize=8)
    ax[1].set_xlabel("zoom")
    ax[1].set_ylabel("largest particle side in view, pixels")
    for a in ax:
        a.set_xticks([1, 2, 4])
        a.legend()
    fig.suptitle("%s, %d x %d" % (name, size, size))
    fig.tight_layout()
    fig.savefig(chart, dpi=90)
