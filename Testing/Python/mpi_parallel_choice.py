"""Run under `mpiexec -np 2 pvbatch mpi_parallel_choice.py PLUGIN` by
test_mpi_parallel_choice.py: ParaView's Wavelet on [0, 32]^3 (split by
extent between the ranks, tetrahedralised), shown with the PBVR
representation coloured by RTData: Exact, R = 16, no budget, a 256 x 256
view, an opacity ramp over the top 40 % of the range (the largest values
lie at the low corner, so one rank holds nearly every particle). Rank 0
prints one line a step, "step NAME chose C particles N most M reason WHY":

  automatic  Parallel Rendering left Automatic, the first picture;
  gather     forced Gather, after an opacity edit and two still frames
             (the gather and its frames are measured);
  measured   Automatic again, after another opacity edit: the choice
             weighs the measured gather.
"""
import sys

from paraview.simple import *
from paraview import servermanager as sm

plugin = sys.argv[1]
LoadPlugin(plugin, remote=False, ns=globals())
rank = sm.vtkProcessModule.GetProcessModule().GetPartitionId()
grid = Tetrahedralize(Input=Wavelet(WholeExtent=[0, 40, 0, 40, 0, 40]))
view = CreateRenderView()
view.ViewSize = [256, 256]
view.OrientationAxesVisibility = 0
display = Show(grid, view)
ColorBy(display, ("POINTS", "RTData"))
lo, hi = grid.PointData["RTData"].GetRange()
GetColorTransferFunction("RTData").RescaleTransferFunction(lo, hi)
pwf = GetOpacityTransferFunction("RTData")
start = lo + 0.6 * (hi - lo)


def ramp(alpha):
    pwf.Points = [lo, 0.0, 0.5, 0.0, start, 0.0, 0.5, 0.0, hi, alpha, 0.5, 0.0]


ramp(0.3)
display.SetRepresentationType("PBVR")
display.SamplingMethod = "Exact"
display.RepeatLevel = 64
display.ParticleBudget = 0
view.ResetCamera()


def report(step):
    display.UpdatePropertyInformation()
    value = lambda name: display.GetProperty(name).GetData()
    if rank == 0:
        print("step %s chose %d particles %d most %d reason %s" % (
            step, value("LastParallelRendering"), value("ParticleCount"),
            value("MostHeldParticles"), value("LastParallelReason")), flush=True)


Render(view)
report("automatic")
display.ParallelRendering = "Gather"
ramp(0.31)
Render(view)
view.StillRender()
view.StillRender()
report("gather")
display.ParallelRendering = "Automatic"
ramp(0.3)
Render(view)
report("measured")
