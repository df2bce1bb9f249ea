"""The PBVR representation as a user meets it, timed: CSV on stdout.

  pvbatch representation_bench.py PLUGIN.so DATA_DIR [RUNS]

For each dataset of DATA_DIR that is there (SPX, Blunt Fin, the oxygen post,
the combustor): open the file, colour by the array, pick PBVR with every
default, render (512 x 512): the time from opening to the first complete
picture, and what the defaults gave (R, P, particles). Then on Blunt Fin
with Exact, R = 144 and no budget: a colour-map edit (a preset) and an
opacity edit (one point moved), each to the next still picture, with the
frame time (with the particles' upload), the sampling time and whether it
sampled; both edits start from the same functions in every run. RUNS
repeats (default 3).
"""
import os
import sys
import time

from paraview.simple import *

plugin, data = sys.argv[1], sys.argv[2]
runs = int(sys.argv[3]) if len(sys.argv) > 3 else 3
LoadPlugin(plugin, remote=False, ns=globals())
datasets = [("spx", "spx.vtu", "density"), ("combustor", "combustor_tets.vtu", "Density"),
            ("bluntfin", "bluntfin_tets.vtu", "Density"),
            ("oxygen_post", "oxygen_post_tets.vtu", "Pressure")]


def info(d, name):
    d.UpdatePropertyInformation()
    return d.GetProperty(name).GetData()


def view512():
    v = CreateRenderView()
    v.ViewSize = [512, 512]
    v.OrientationAxesVisibility = 0
    return v


print("case,dataset,run,seconds,sampling_seconds,frame_seconds,upload_seconds,sampled,R,P,particles")
for run in range(runs):
    for name, fname, array in datasets:
        path = os.path.join(data, fname)
        if not os.path.exists(path):
            continue
        view = view512()
        t0 = time.time()
        reader = XMLUnstructuredGridReader(FileName=[path])
        d = Show(reader, view)
        ColorBy(d, ("POINTS", array))
        d.RescaleTransferFunctionToDataRange(True)
        d.SetRepresentationType("PBVR")
        view.ResetCamera()  # paraview.simple resets the camera on a session's first render only
        Render(view)
        t = time.time() - t0
        print("first_picture,%s,%d,%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%d" % (name, run, t,
              info(d, "LastSamplingSeconds"), info(d, "LastRenderSeconds"),
              info(d, "LastUploadSeconds"),
              info(d, "NumberOfSamplings"), info(d, "SampledRepeatLevel"), info(d, "SampledImageResolution"),
              info(d, "LastParticleCount")))
        sys.stdout.flush()
        if name == "bluntfin":
            d.SamplingMethod = "Exact"
            d.RepeatLevel = 144
            d.ParticleBudget = 0
            lut = GetColorTransferFunction(array)
            pwf = GetOpacityTransferFunction(array)
            lo, hi = reader.PointData[array].GetRange()
            lut.ApplyPreset("Cool to Warm", True)  # the same start in every run
            pwf.Points = [lo, 0.0, 0.5, 0.0, hi, 0.5, 0.5, 0.0]
            Render(view)
            for case, edit in (("colour_edit", lambda: lut.ApplyPreset("Viridis (matplotlib)", True)),
                               ("opacity_edit", lambda: pwf.SetPropertyWithName(
                                   "Points", [lo, 0.0, 0.5, 0.0, hi, 0.4, 0.5, 0.0]))):
                n = info(d, "NumberOfSamplings")
                t0 = time.time()
                edit()
                Render(view)
                t = time.time() - t0
                print("%s,%s,%d,%.3f,%.3f,%.3f,%.3f,%d,%d,%d,%d" % (case, name, run, t,
                      info(d, "LastSamplingSeconds") if case == "opacity_edit" else 0.0,
                      info(d, "LastRenderSeconds"),
                      info(d, "LastUploadSeconds"),
                      info(d, "NumberOfSamplings") - n, info(d, "SampledRepeatLevel"),
                      info(d, "SampledImageResolution"), info(d, "LastParticleCount")))
                sys.stdout.flush()
        Delete(view)
        Delete(reader)
