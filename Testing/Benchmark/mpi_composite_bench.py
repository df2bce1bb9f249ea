"""Opacity edits and frames of the PBVR representation under MPI, gathered
against composited, as a user runs it in pvbatch: CSV on stdout.

    mpiexec -np N pvbatch mpi_composite_bench.py PLUGIN CASE [options]

CASE is "wavelet" (ParaView's Wavelet source on 64^3 points, split by
extent among the ranks as ParaView does, tetrahedralised: 1.25 M tets),
"wavelet-corner" (the Wavelet on [0, 64]^3: its largest values, and nearly
all the particles, on the rank holding the low corner) or a
.pvtu of pbvr-make-mesh (its array "scalar"). The grid is shown with the
PBVR representation, coloured by its array: Exact, R = --repeat (144), no
particle budget, on a --size (512) square view, with a ramp of opacity over
the array's range from 0 to --alpha (0.023: about 9.5 M particles on the
Wavelet), starting at --ramp-from (a fraction of the range, default 0). Then --runs (5) opacity edits (the ramp's top moved between
alpha and 1.04 alpha, so each is a data change: sampling and drawing
again), each timed to the next still picture, and as many still frames
without a change. --mode forces Parallel Rendering (Automatic, Gather or
Composite; default Automatic); --unit-distance U (default 0: the
representation's own) fixes the opacity's unit distance. Set
OMP_NUM_THREADS for the threads of each rank.

One CSV row: case, ranks, threads, mode, chosen (1 gather, 2 composite, 0
one rank), particles (all ranks), most_held (the most particles a rank
held to draw), composite_mib (the most a rank's compositing held beside its
particles and sums), first_s (opening to the first picture), edit_min_s,
edit_median_s, edit_sampling_s and edit_drawing_s (the first rank's
sampling and the mapper's frame within an edit, medians), frame_min_s,
frame_median_s.
"""
import os
import statistics
import sys
import time

from paraview.simple import *
from paraview import servermanager as sm

from pbvr_bench_options import option


args = sys.argv[1:]
mode = option(args, "--mode", "Automatic")
runs = int(option(args, "--runs", "5"))
size = int(option(args, "--size", "512"))
repeat = int(option(args, "--repeat", "144"))
unit = float(option(args, "--unit-distance", "0"))
alpha = float(option(args, "--alpha", "0.023"))
ramp_from = float(option(args, "--ramp-from", "0"))
header = "--no-header" not in args
args = [a for a in args if a != "--no-header"]
if len(args) != 2:
    sys.exit(__doc__)
plugin, case = args
LoadPlugin(plugin, remote=False, ns=globals())
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
threads = int(os.environ.get("OMP_NUM_THREADS", os.cpu_count()))

t0 = time.perf_counter()
wavelets = {"wavelet": [-32, 31] * 3, "wavelet-corner": [0, 64] * 3}
if case in wavelets:
    source, array = Wavelet(WholeExtent=wavelets[case]), "RTData"
else:
    source, array = XMLPartitionedUnstructuredGridReader(FileName=[case]), "scalar"
grid = Tetrahedralize(Input=source) if case in wavelets else source
view = CreateRenderView()
view.ViewSize = [size, size]
view.OrientationAxesVisibility = 0
display = Show(grid, view)
ColorBy(display, ("POINTS", array))
lo, hi = grid.PointData[array].GetRange()
lut = GetColorTransferFunction(array)
lut.RescaleTransferFunction(lo, hi)
pwf = GetOpacityTransferFunction(array)
top = [alpha, alpha * 1.04]
start = lo + ramp_from * (hi - lo)
ramp = lambda a: ([lo, 0.0, 0.5, 0.0] if start > lo else []) + [start, 0.0, 0.5, 0.0, hi, a, 0.5, 0.0]
pwf.Points = ramp(top[0])
display.SetRepresentationType("PBVR")
display.SamplingMethod = "Exact"
display.RepeatLevel = repeat
display.ParticleBudget = 0
display.ParallelRendering = mode
if unit > 0:
    display.ScalarOpacityUnitDistance = unit
view.ResetCamera()
Render(view)
first = time.perf_counter() - t0


def info(name):
    display.UpdatePropertyInformation()
    return display.GetProperty(name).GetData()


edits, frames, sampling, drawing = [], [], [], []
for k in range(runs):
    pwf.Points = ramp(top[(k + 1) % 2])
    t0 = time.perf_counter()
    Render(view)
    edits.append(time.perf_counter() - t0)
    sampling.append(info("LastSamplingSeconds"))
    drawing.append(info("LastRenderSeconds"))
for k in range(runs):
    view.CameraPosition = view.CameraPosition  # a still frame, nothing changed
    t0 = time.perf_counter()
    view.StillRender()
    frames.append(time.perf_counter() - t0)
particles = info("LastParticleCount")
if header:
    print("case,ranks,threads,mode,chosen,particles,most_held,composite_mib,first_s,edit_min_s,"
          "edit_median_s,edit_sampling_s,edit_drawing_s,frame_min_s,frame_median_s")
print("%s,%d,%d,%s,%d,%d,%d,%.1f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f" % (
    os.path.basename(case), ranks, threads, mode, info("LastParallelRendering"),
    info("ParticleCount"),
    info("MostHeldParticles"), info("LastCompositeBytes") / 1048576.0, first, min(edits),
    statistics.median(edits), statistics.median(sampling), statistics.median(drawing), min(frames),
    statistics.median(frames)))
