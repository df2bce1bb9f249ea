"""Sampling time and peak memory of the PBVR filter on a big mesh, as a user
runs it: ParaView reads a .pvtu (pbvr-make-mesh), the filter samples it, the
opacity function is edited and the filter re-runs.

    [mpiexec -np N] pvbatch big_mesh_bench.py PLUGIN FILE.pvtu [options]

Options: --method Exact|Layered|Previous|Metropolis (default Exact), --threads T
(per rank, default 0: all cores), --repeat R (144), --resolution P (512),
--unit-distance U (0.03: fixed, so the particle count does not grow with the
mesh; ParaView's default would be D / cbrt(cells)), --tfs NAME,... from
"everywhere" (α from 0.02 at 0 to 0.2 at 1, non-zero on the whole range) and
"narrow" (a peak of α 0.5 at 0.5, non-zero on (0.495, 0.505): 1 % of the
range); default "everywhere,narrow,everywhere": each after the first is a
transfer-function edit, which re-runs the filter on the mesh it keeps.
--no-header.

One CSV row per run: mesh, cells, ranks, threads, method, tf, run (1 for the
first execution), read_s (the reader, all ranks), wall_s (the filter's
update), info_s (ParaView's data information of the output afterwards: its
counts and array ranges, gathered from all ranks), convert_s, sample_s, pack_s (the filter's own split,
PBVRSeconds, the slowest rank), particles (all ranks), reused (1: the filter
kept the mesh from the run before, PBVRMeshReused), rss_mb (peak resident
memory of the busiest rank, this far in the process), tets_per_s_per_core
(cells / wall_s / (ranks * threads)).
"""
import os
import sys
import time

from paraview.simple import *
from paraview import servermanager as sm

from pbvr_bench_options import option

TFS = {
    "everywhere": [0.0, 0.02, 0.5, 0.0, 1.0, 0.2, 0.5, 0.0],
    "narrow": [0.0, 0.0, 0.5, 0.0, 0.495, 0.0, 0.5, 0.0, 0.5, 0.5, 0.5, 0.0,
               0.505, 0.0, 0.5, 0.0, 1.0, 0.0, 0.5, 0.0],
}

# Per rank: the filter's own timings (PBVRSeconds: conversion, sampling,
# packing), whether it reused its mesh, and the peak resident memory, each as
# a one-value field array of an otherwise empty output, so that ParaView's
# data information gives the largest over the ranks.
PER_RANK = """
import resource
from vtkmodules.vtkCommonCore import vtkDoubleArray
_in = self.GetInput().GetFieldData()
_seconds = _in.GetArray("PBVRSeconds")
_reused = _in.GetArray("PBVRMeshReused")
_values = {"RSS": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
           "Reused": _reused.GetValue(0) if _reused else float("nan")}
for _k, _name in enumerate(("Convert", "Sample", "Pack")):
    _values[_name] = _seconds.GetValue(_k) if _seconds else 0.0
for _name, _v in _values.items():
    _a = vtkDoubleArray()
    _a.SetName(_name)
    _a.InsertNextValue(_v)
    self.GetOutput().GetFieldData().AddArray(_a)
"""


def field_max(source, name):
    return source.FieldData[name].GetRange(0)[1]


def main(args):
    header = "--no-header" not in args
    args = [a for a in args if a != "--no-header"]
    method = option(args, "--method", "Exact")
    threads = int(option(args, "--threads", "0"))
    repeat = int(option(args, "--repeat", "144"))
    resolution = int(option(args, "--resolution", "512"))
    unit = float(option(args, "--unit-distance", "0.03"))
    tfs = option(args, "--tfs", "everywhere,narrow,everywhere").split(",")
    if len(args) != 2 or any(t not in TFS for t in tfs):
        sys.exit(__doc__)
    plugin, path = args
    LoadPlugin(plugin, remote=False, ns=globals())
    ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    used_threads = threads if threads > 0 else os.cpu_count()

    reader = XMLPartitionedUnstructuredGridReader(FileName=[path])
    t0 = time.perf_counter()
    reader.UpdatePipeline()
    cells = reader.GetDataInformation().GetNumberOfCells()
    read_s = time.perf_counter() - t0

    pwf = CreatePiecewiseFunction(Points=TFS[tfs[0]])
    pbvr = PBVRLayeredSampling(Input=reader)
    pbvr.Scalars = ["POINTS", "scalar"]
    pbvr.SamplingMethod = method
    pbvr.RepeatLevel = repeat
    pbvr.ImageResolution = resolution
    pbvr.ScalarOpacityUnitDistance = unit
    pbvr.NumberOfThreads = threads
    pbvr.MaximumNumberOfParticles = 2000000000
    pbvr.OpacityFunction = pwf
    per_rank = ProgrammableFilter(Input=pbvr)
    per_rank.Script = PER_RANK
    if header:
        print("mesh,cells,ranks,threads,method,tf,run,read_s,wall_s,info_s,convert_s,sample_s,pack_s,"
              "particles,reused,rss_mb,tets_per_s_per_core")
    for run, tf in enumerate(tfs, 1):
        pwf.Points = TFS[tf]
        t0 = time.perf_counter()
        pbvr.UpdatePipeline()
        wall = time.perf_counter() - t0
        particles = pbvr.GetDataInformation().GetNumberOfPoints()
        info = time.perf_counter() - t0 - wall
        per_rank.UpdatePipeline()
        print("%s,%d,%d,%d,%s,%s,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%d,%d,%.0f,%.4g" % (
            os.path.basename(path), cells, ranks, used_threads, method, tf, run, read_s, wall, info,
            field_max(per_rank, "Convert"), field_max(per_rank, "Sample"),
            field_max(per_rank, "Pack"), particles, field_max(per_rank, "Reused"),
            field_max(per_rank, "RSS"), cells / wall / (ranks * used_threads)))
        sys.stdout.flush()
    Delete(per_rank)
    Delete(pbvr)
    Delete(reader)


main(sys.argv[1:])
