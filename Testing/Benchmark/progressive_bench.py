"""Picture error over time since Show: PBVR's progressive passes beside
ParaView's own Volume (Projected tetra, Bunyk ray cast, Resample To Image)
on the same grid, transfer functions and camera. CSV on stdout.

  pvbatch progressive_bench.py PLUGIN.so OUT_DIR CASE [CASE ...]

CASE is NAME=FILE:ARRAY (a mesh ParaView reads), e.g.
oxygen=../shared/data/oxygen_post_tets.vtu:Pressure. For each: a 512 x 512
view, the camera reset to the grid, Cool to Warm over the array's range, an
opacity tent from a quarter to three quarters of the range peaking at 0.6
at its middle, unit distance D / 64 (D the bounds' diagonal), no shading.
  - Each Volume mapper: the time from Show to its first picture, the picture.
  - PBVR with every other default, from its Show: the first picture
    (Progressive Passes off), then the progressive passes on, stopped at
    noise targets 16, 8, 6, 4 (the default), 3 and 2 levels in turn
    (PBVR_BENCH_TARGETS, e.g. "16,8,6,4") (each
    Render goes on from the last): time since Show, passes, noise left,
    memory (VmRSS); by region (Refine By Region, the default) and then,
    from a Show of its own, with every pass everywhere ("PBVR progressive
    everywhere"; PBVR_BENCH_EVERYWHERE=0 leaves it out).
  - PBVR with every pass kept and sampled at once, R = 144 (PBVR_BENCH_KEPT;
    0 leaves it out), no budget.
  - PBVR's reference: RepeatLevel REF (1024; PBVR_BENCH_REF sets it)
    passes of seed 2 (independent of the others' seed 1), drawn
    progressively to the end, every pass everywhere.
Each picture's RMSE (0 .. 1 a channel, over all pixels) against Bunyk's
and against PBVR's reference. The pictures are written to OUT_DIR.
Columns: case,method,seconds,passes,noise,rmse_bunyk,rmse_reference,rss_mib
"""
import os
import sys
import time

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

REF = int(os.environ.get("PBVR_BENCH_REF", "1024"))
TARGETS = [float(t) for t in os.environ.get("PBVR_BENCH_TARGETS", "16,8,6,4,3,2").split(",")]
KEPT = int(os.environ.get("PBVR_BENCH_KEPT", "144"))
EVERYWHERE = os.environ.get("PBVR_BENCH_EVERYWHERE", "1") != "0"
SIZE = 512


def rss_mib():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def picture(view, path):
    SaveScreenshot(path, view, ImageResolution=[SIZE, SIZE])
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(float) / 255.0


def rmse(a, b):
    return float(np.sqrt(((a - b) ** 2).mean())) if a is not None and b is not None else float("nan")


def info(d, name):
    d.UpdatePropertyInformation()
    return d.GetProperty(name).GetData()


def set_up(source, array):
    view = CreateRenderView()
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.15]
    lo, hi = source.PointData[array].GetRange()
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pwf = GetOpacityTransferFunction(array)
    b = source.GetDataInformation().GetBounds()
    diagonal = float(np.linalg.norm([b[1] - b[0], b[3] - b[2], b[5] - b[4]]))
    return view, lut, pwf, (lo, hi), diagonal


def show(source, view, array, lut, pwf, rng, diagonal, representation):
    lo, hi = rng
    d = Show(source, view)
    ColorBy(d, ("POINTS", array))
    pwf.Points = [lo, 0, 0.5, 0, lo + 0.25 * (hi - lo), 0, 0.5, 0, lo + 0.5 * (hi - lo), 0.6, 0.5, 0,
                  lo + 0.75 * (hi - lo), 0, 0.5, 0, hi, 0, 0.5, 0]
    d.LookupTable, d.ScalarOpacityFunction = lut, pwf
    d.ScalarOpacityUnitDistance = diagonal / 64.0
    d.SetRepresentationType(representation)
    return d


def main(plugin, out, cases):
    LoadPlugin(plugin, remote=False, ns=globals())
    os.makedirs(out, exist_ok=True)
    print("case,method,seconds,passes,noise,rmse_bunyk,rmse_reference,rss_mib")
    for name, spec in cases:
        path, array = spec.rsplit(":", 1)
        source = OpenDataFile(path)
        source.UpdatePipeline()
        view, lut, pwf, rng, diagonal = set_up(source, array)
        volume = {}
        for mapper in ("Bunyk ray cast", "Projected tetra", "Resample To Image"):
            t0 = time.time()
            d = show(source, view, array, lut, pwf, rng, diagonal, "Volume")
            d.SelectMapper = mapper
            view.ResetCamera()
            Render(view)
            seconds = time.time() - t0
            volume[mapper] = (seconds, picture(view, "%s/%s-%s.png" % (out, name, mapper.split()[0].lower())))
            Hide(source, view)
        bunyk = volume["Bunyk ray cast"][1]
        rows = [(mapper, seconds, 0, -1, pic, rss_mib()) for mapper, (seconds, pic) in volume.items()]
        # The timelines, each from a Show of its own (the mesh converted in it).
        for by_region in (1, 0) if EVERYWHERE else (1,):
            suffix = "" if by_region else " everywhere"
            tag = "" if by_region else "-everywhere"
            Hide(source, view)
            t0 = time.time()
            d = show(source, view, array, lut, pwf, rng, diagonal, "PBVR")
            d.Shading = 0
            d.RepeatLevel = 1024
            d.RefineByRegion = by_region
            d.Refine = 0
            Render(view)
            seconds = time.time() - t0
            rows.append(("PBVR first picture" + suffix, seconds, info(d, "DrawnPasses"), -1,
                         picture(view, "%s/%s-pbvr-first%s.png" % (out, name, tag)), rss_mib()))
            d.Refine = 1
            for target in TARGETS:
                d.NoiseTarget = target
                Render(view)
                seconds = time.time() - t0
                rows.append(("PBVR progressive" + suffix, seconds, info(d, "DrawnPasses"), info(d, "NoiseLeft"),
                             picture(view, "%s/%s-pbvr-noise%g%s.png" % (out, name, target, tag)), rss_mib()))
        if KEPT > 0:
            # Every pass kept and sampled at once, R = KEPT, no budget (the
            # accurate picture without progressive passes), from a Show of its own.
            Hide(source, view)
            t0 = time.time()
            d = show(source, view, array, lut, pwf, rng, diagonal, "PBVR")
            d.Refine = 0
            d.ParticleBudget = 0
            d.RepeatLevel = KEPT
            Render(view)
            rows.append(("PBVR R = %d kept" % KEPT, time.time() - t0, info(d, "DrawnPasses"), -1,
                         picture(view, "%s/%s-pbvr-r%d.png" % (out, name, KEPT)), rss_mib()))
        # The reference: REF passes of another seed (its noise independent of
        # the pictures measured against it), drawn progressively.
        d.ParticleBudget = 4000000
        d.RefineByRegion = 0
        d.Seed = 2
        d.RepeatLevel = REF
        d.NoiseTarget = 0
        d.Refine = 1
        t0 = time.time()
        Render(view)
        ref = picture(view, "%s/%s-pbvr-reference.png" % (out, name))
        rows.append(("PBVR reference (seed 2)", time.time() - t0, info(d, "DrawnPasses"), info(d, "NoiseLeft"),
                     ref, rss_mib()))
        for method, seconds, passes, noise, pic, rss in rows:
            print("%s,%s,%.3f,%d,%.3f,%.4f,%.4f,%.0f" % (name, method, seconds, passes, noise, rmse(pic, bunyk),
                                                       rmse(pic, ref), rss))
        sys.stdout.flush()
        Delete(d)
        Delete(view)
        Delete(source)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], [c.split("=", 1) for c in sys.argv[3:]])
