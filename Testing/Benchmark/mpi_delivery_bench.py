"""What distributed rendering costs, to choose between gathering the
particles (what the PBVR representation does) and compositing each pass.

    mpiexec -np N pvbatch mpi_delivery_bench.py PLUGIN FILE.pvtu ARRAY [R] [SIZE]

Samples the ranks' pieces (EXACT, P = SIZE, R passes, default 144 and 512),
then, on a SIZE x SIZE view: the first PBVR frame after the data changed (it
gathers every particle to every rank, uploads and draws R passes), the
steady PBVR frame (medians of 5), and the frame of the same particles as
ParaView's plain Points representation (one image composited by IceT per
frame: medians of 5), with the same on a single rank giving the compositing's
share. One CSV row: ranks, R, size, particles, first_s, steady_s,
points_steady_s."""
import statistics
import sys
import time

from paraview.simple import *
from paraview import servermanager as sm

plugin, path, array_name = sys.argv[1:4]
R = int(sys.argv[4]) if len(sys.argv) > 4 else 144
size = int(sys.argv[5]) if len(sys.argv) > 5 else 512
LoadPlugin(plugin, remote=False, ns=globals())
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
reader = XMLPartitionedUnstructuredGridReader(FileName=[path])
reader.UpdatePipeline()
lo, hi = reader.PointData[array_name].GetRange()
pbvr = PBVRLayeredSampling(Input=reader)
pbvr.Scalars = ["POINTS", array_name]
pbvr.OpacityFunction = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, hi, 0.3, 0.5, 0])
pbvr.SamplingMethod = "Exact"
pbvr.RepeatLevel = R
pbvr.ImageResolution = size
pbvr.UpdatePipeline()
particles = pbvr.GetDataInformation().GetNumberOfPoints()

view = CreateRenderView()
view.ViewSize = [size, size]
view.OrientationAxesVisibility = 0
view.EnableRenderOnInteraction = 0


def frames(n):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        Render(view)
        times.append(time.perf_counter() - t0)
    return times


display = Show(pbvr, view)
display.SetRepresentationType("PBVR")
view.ResetCamera()
first = frames(1)[0]
steady = statistics.median(frames(5))
display.SetRepresentationType("Points")
frames(1)
points = statistics.median(frames(5))
print("ranks,R,size,particles,first_s,steady_s,points_steady_s")
print("%d,%d,%d,%d,%.3f,%.3f,%.4f" % (ranks, R, size, particles, first, steady, points))
Delete(view)
