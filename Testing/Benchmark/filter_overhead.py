"""The filter's overhead over the core: pvpython filter_overhead.py PLUGIN.so BENCH DATA [TRIALS]

Prints CSV: dataset, method, threads, the filter's conversion, sampling and
packing seconds (its PBVRSeconds record), its whole UpdatePipeline, the
core's own seconds (pbvr-bench, same cells, TF and seed, run in the same
invocation), and overhead = (conversion + packing) / sampling. Medians of
TRIALS (default 5) runs. Also bytes per particle of the output's arrays.
"""
import csv
import io
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

from paraview.simple import *
from paraview import servermanager as sm

plugin, bench, data = sys.argv[1:4]
trials = int(sys.argv[4]) if len(sys.argv) > 4 else 5
LoadPlugin(plugin, remote=False, ns=globals())
print("dataset,method,threads,normals,particles,convert_s,sample_s,pack_s,update_s,core_s,overhead,bytes_per_particle")
for name, array in (("bluntfin_tets.vtu", "Density"), ("spx.vtu", "density")):
    path = os.path.join(data, name)
    r = XMLUnstructuredGridReader(FileName=[path])
    r.UpdatePipeline()
    lo, hi = r.PointData[array].GetRange()
    c, w = 0.5 * (lo + hi), 0.01 * (hi - lo)
    points = [lo, 0, .5, 0, c - w / 2, 0, .5, 0, c, .5, .5, 0, c + w / 2, 0, .5, 0, hi, 0, .5, 0]
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump([{"Name": "peak", "Points": points}], f)
    for method in ("Exact", "Layered"):
        for normals in (0, 1):
            flt = PBVRLayeredSampling(Input=r, Scalars=["POINTS", array], SamplingMethod=method,
                                      OpacityFunction=CreatePiecewiseFunction(Points=points),
                                      NumberOfThreads=2, ComputeNormals=normals)
            rows = []
            for t in range(trials):
                flt.Seed = t + 1
                t0 = time.time()
                flt.UpdatePipeline()
                update = time.time() - t0
                d = sm.Fetch(flt)
                secs = [d.GetFieldData().GetArray("PBVRSeconds").GetValue(k) for k in range(3)]
                rows.append(secs + [update])
            med = [statistics.median(x[k] for x in rows) for k in range(4)]
            n = d.GetNumberOfPoints()
            size = d.GetPoints().GetData().GetActualMemorySize() + sum(
                d.GetPointData().GetArray(k).GetActualMemorySize() for k in range(d.GetPointData().GetNumberOfArrays()))
            out = subprocess.run([bench, "--input", path, "--array", array, "--tf", f.name, "--method", method.lower(),
                                  "--threads", "2", "--trials", str(trials), "--reference", "exact"],
                                 check=True, capture_output=True, text=True).stdout
            core = statistics.median(float(x["seconds"]) for x in csv.DictReader(io.StringIO(out)))
            print("%s,%s,2,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f,%.2f" % (
                name, method, normals, n, med[0], med[1], med[2], med[3], core, (med[0] + med[2]) / med[1],
                1024.0 * size / max(n, 1)), flush=True)
            Delete(flt)
    os.unlink(f.name)
