"""A time series played twice, as a user plays it: CSV on stdout.

  pvbatch time_series_bench.py PLUGIN.so OUT_DIR CASE [CASE ...] [--steps N]

CASE is NAME=FILE:ARRAY: a mesh ParaView reads (.vtu, .pvtu), of which
OUT_DIR/NAME/ gets a series of N steps (default 6) written as a .pvd: the
same points and cells each step, the point array moved by a wave along x
a little further each step (ARRAY + k / N * (range / 4) * sin(2 pi x'), x'
the point's x over the bounds' width). Or NAME=FILE.pvd:ARRAY: a series as
it is. For each case, in one process, a 512 x 512 view, Cool to Warm and
the opacity tent of progressive_bench.py, every other setting default:
  - read: the reader alone, each step read (the time to read a step).
  - pbvr: PBVR with Progressive Passes off (the frames a play shows),
    ParaView's animation cache off (its default): the series played twice
    through the animation scene, then three still frames on the last step
    (Render with nothing changed: a still frame's time).
  - pvcache: the same with ParaView's "Cache Geometry For Animation" on
    (put back afterwards).
Rows: case,mode,play,step,wall_s,sampling_s,convert_s,from_cache,rss_mib
  wall_s     setting the time: the animation scene updates and renders its
             views, a frame of Play (a still frame: Render with nothing changed)
  sampling_s the representation's last sampling (0 when it did not sample)
  convert_s  its mesh conversion (LastConversionSeconds: 0 where kept)
  from_cache 1 when the step came from the kept steps
  rss_mib    the process's resident memory after the step
"""
import os
import sys
import time

import numpy as np
from paraview.simple import *
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader, vtkXMLUnstructuredGridWriter

from pbvr_bench_options import option
from progressive_bench import rss_mib

SIZE = 512


def write_series(path, array, folder, steps):
    """The mesh's series of `steps` steps in folder/series.pvd (written once)."""
    pvd = os.path.join(folder, "series.pvd")
    if os.path.exists(pvd):
        return pvd
    os.makedirs(folder, exist_ok=True)
    reader = vtkXMLPUnstructuredGridReader() if path.endswith(".pvtu") else vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    x = vtk_to_numpy(grid.GetPoints().GetData())[:, 0].astype(np.float64)
    x = (x - x.min()) / max(x.max() - x.min(), 1e-30)
    base = vtk_to_numpy(grid.GetPointData().GetArray(array)).astype(np.float64)
    amplitude = (base.max() - base.min()) / 4
    with open(pvd + ".part", "w") as out:
        out.write('<VTKFile type="Collection" version="0.1"><Collection>\n')
        for k in range(steps):
            value = numpy_to_vtk((base + k / steps * amplitude * np.sin(2 * np.pi * x)).astype(np.float32), deep=True)
            value.SetName(array)
            grid.GetPointData().RemoveArray(array)
            grid.GetPointData().AddArray(value)
            writer = vtkXMLUnstructuredGridWriter()
            writer.SetInputData(grid)
            writer.SetCompressorTypeToNone()
            writer.SetFileName(os.path.join(folder, "step%d.vtu" % k))
            writer.Write()
            out.write('<DataSet timestep="%d" file="step%d.vtu"/>\n' % (k, k))
        out.write("</Collection></VTKFile>\n")
    os.rename(pvd + ".part", pvd)
    return pvd


def info(d, name):
    d.UpdatePropertyInformation()
    return d.GetProperty(name).GetData()


def report(d, sampled_before):
    """The step's sampling seconds, conversion seconds and from_cache."""
    sampled = info(d, "NumberOfSamplings") > sampled_before
    if not sampled:
        return 0.0, 0.0, int(info(d, "StepFromCache"))
    return info(d, "LastSamplingSeconds"), info(d, "LastConversionSeconds"), int(info(d, "StepFromCache"))


def set_up(source, array):
    view = CreateRenderView()
    view.ViewSize = [SIZE, SIZE]
    view.OrientationAxesVisibility = 0
    lo, hi = source.PointData[array].GetRange()
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pwf = GetOpacityTransferFunction(array)
    pwf.Points = [lo, 0, 0.5, 0, lo + 0.25 * (hi - lo), 0, 0.5, 0, lo + 0.5 * (hi - lo), 0.6, 0.5, 0,
                  lo + 0.75 * (hi - lo), 0, 0.5, 0, hi, 0, 0.5, 0]
    return view, lut, pwf


def play(name, mode, number, d, scene, times, rows):
    for k, t in enumerate(times):
        before = info(d, "NumberOfSamplings")
        t0 = time.time()
        scene.AnimationTime = t  # the scene's tick updates and renders its views, as Play does
        wall = time.time() - t0
        rows.append((name, mode, number, k, wall) + report(d, before) + (rss_mib(),))


def still(name, mode, view, d, rows, step, frames=3):
    """Still frames with nothing changed, as Render() draws them: each a row."""
    for _ in range(frames):
        t0 = time.time()
        Render(view)
        rows.append((name, mode, "still", step, time.time() - t0, 0.0, 0.0, int(info(d, "StepFromCache")), rss_mib()))


def run_case(name, pvd, array, rows):
    reader = PVDReader(FileName=pvd)
    times = list(reader.TimestepValues)
    for k, t in enumerate(times):
        t0 = time.time()
        reader.UpdatePipeline(t)
        rows.append((name, "read", 1, k, time.time() - t0, 0.0, 0.0, 0, rss_mib()))
    settings = GetSettingsProxy("GeneralSettings")
    users = settings.CacheGeometryForAnimation
    for mode, cache in (("pbvr", 0), ("pvcache", 1)):
        settings.CacheGeometryForAnimation = cache
        scene = GetAnimationScene()
        scene.UpdateAnimationUsingDataTimeSteps()
        scene.AnimationTime = times[0]
        view, lut, pwf = set_up(reader, array)
        d = Show(reader, view)
        ColorBy(d, ("POINTS", array))
        d.LookupTable, d.ScalarOpacityFunction = lut, pwf
        d.SetRepresentationType("PBVR")
        d.Refine = 0
        view.ResetCamera()
        Render(view)
        for number in (1, 2):
            play(name, mode, number, d, scene, times, rows)
        still(name, mode, view, d, rows, len(times) - 1)
        Delete(d)
        Delete(view)
    settings.CacheGeometryForAnimation = users
    Delete(reader)


def main(args):
    steps = int(option(args, "--steps", "6"))
    plugin, out, cases = args[0], args[1], args[2:]
    LoadPlugin(plugin, remote=False, ns=globals())
    print("case,mode,play,step,wall_s,sampling_s,convert_s,from_cache,rss_mib")
    for case in cases:
        name, spec = case.split("=", 1)
        path, array = spec.rsplit(":", 1)
        pvd = path if path.endswith(".pvd") else write_series(path, array, os.path.join(out, name), steps)
        rows = []
        run_case(name, pvd, array, rows)
        for row in rows:
            print("%s,%s,%s,%d,%.4f,%.4f,%.4f,%d,%.0f" % row)
        sys.stdout.flush()


if __name__ == "__main__":
    main(sys.argv[1:])
