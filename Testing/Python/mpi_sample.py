"""Run under `mpiexec -np N pvbatch mpi_sample.py PLUGIN OUT_DIR FILE.pvtu ARRAY [FILE ARRAY ...]`
by test_mpi.py: each rank reads its pieces of every .pvtu and samples
them with the PBVR filter (EXACT and LAYERED, R = 16); rank 0 fetches the
particles of all ranks and writes, per file and method, their sorted
positions to OUT_DIR/<name>-<method>-np<N>.npy, and prints which ranks made
particles."""
import os
import sys

import numpy as np
from paraview.simple import *
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy

# Tags each particle with the rank that made it. (The script runs in this
# interpreter's namespace under pvbatch, after ParaView's own imports, which
# rebind names such as "array": this file avoids them.)
RANK_TAG = """
import numpy
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.util.numpy_support import numpy_to_vtk
self.GetOutput().ShallowCopy(self.GetInput())
_rank_tag = numpy_to_vtk(numpy.full(self.GetInput().GetNumberOfPoints(),
    vtkMultiProcessController.GetGlobalController().GetLocalProcessId(), dtype=numpy.int32), deep=1)
_rank_tag.SetName("Rank")
self.GetOutput().GetPointData().AddArray(_rank_tag)
"""
plugin, out = sys.argv[1:3]
cases = list(zip(sys.argv[3::2], sys.argv[4::2]))
LoadPlugin(plugin, remote=False, ns=globals())
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
for path, array_name in cases:
    name = os.path.splitext(os.path.basename(path))[0]
    reader = XMLPartitionedUnstructuredGridReader(FileName=[path])
    for method in ("Exact", "Layered"):
        pbvr = PBVRLayeredSampling(Input=reader)
        pbvr.Scalars = ["POINTS", array_name]
        pbvr.SamplingMethod = method
        pbvr.OpacityFunction = None  # the default ramp over the array's range, reduced over ranks
        pbvr.RepeatLevel = 16
        pbvr.ImageResolution = 256
        tagged = ProgrammableFilter(Input=pbvr)
        tagged.Script = RANK_TAG
        data = sm.Fetch(tagged)
        pts = vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else np.zeros((0, 3), np.float32)
        np.save("%s/%s-%s-np%d.npy" % (out, name, method, ranks), pts[np.lexsort(pts.T[::-1])])
        owners = np.unique(vtk_to_numpy(data.GetPointData().GetArray("Rank"))) if len(pts) else []
        print("%s %s: %d ranks: %d particles, made on ranks %s"
              % (name, method, ranks, len(pts), " ".join(str(r) for r in owners)))
        Delete(tagged)
        Delete(pbvr)
