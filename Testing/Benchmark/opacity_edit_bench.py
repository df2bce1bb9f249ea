"""Opacity edits on a big mesh, as a user makes them: CSV on stdout.

    pvbatch opacity_edit_bench.py PLUGIN.so LABEL FILE.pvtu [METHOD] [EDITS]

METHOD is PBVR (the default: every default but Progressive Passes off, so
each time is to the picture of the kept set) or one of ParaView's Volume
mappers ("Projected tetra", "Bunyk ray cast", "Resample To Image"). A
512 x 512 view, the camera reset to the grid, Cool to Warm over the first
point array's range, an opacity tent from a quarter to three quarters of
the range peaking at 0.6 at its middle. Timed: reading (to the end of
UpdatePipeline), the first picture from Show, a frame after a 30 degree
orbit, EDITS (3) edits of the tent's peak (0.5, 0.6, 0.4, ...) each to its
picture, and one edit to a 1 %-wide peak of 0.6 at the middle. LABEL names
the build in the first column (two plugin builds side by side).
Columns: label,mesh,cells,method,step,seconds,particles,R,rss_mb,conversion_s
(particles and R: PBVR's kept set; rss_mb: the process's peak so far;
conversion_s: PBVR's LastConversionSeconds on the first picture's row, the
grid's conversion and index within that picture's time, else 0).
"""
import os
import resource
import sys
import time

from paraview.simple import *


def rss_mb():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main(plugin, label, path, method="PBVR", edits=3):
    LoadPlugin(plugin, remote=False, ns=globals())
    t0 = time.time()
    source = OpenDataFile(path)
    source.UpdatePipeline()
    read = time.time() - t0
    cells = source.GetDataInformation().GetNumberOfCells()
    array = source.PointData.keys()[0]
    lo, hi = source.PointData[array].GetRange()
    view = CreateRenderView()
    view.ViewSize = [512, 512]
    view.OrientationAxesVisibility = 0
    lut = GetColorTransferFunction(array)
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pwf = GetOpacityTransferFunction(array)
    w = hi - lo

    def tent(peak, width=0.5):
        a, m, b = lo + (0.5 - width / 2) * w, lo + 0.5 * w, lo + (0.5 + width / 2) * w
        pwf.Points = [lo, 0, .5, 0, a, 0, .5, 0, m, peak, .5, 0, b, 0, .5, 0, hi, 0, .5, 0]

    tent(0.6)
    name = os.path.basename(path)
    rows = [("read", read)]

    def timed(step, action):
        t = time.time()
        action()
        Render(view)
        rows.append((step, time.time() - t))

    def show():
        d = Show(source, view)
        ColorBy(d, ("POINTS", array))
        d.LookupTable, d.ScalarOpacityFunction = lut, pwf
        if method == "PBVR":
            d.SetRepresentationType("PBVR")
            d.Refine = 0
        else:
            d.SetRepresentationType("Volume")
            d.SelectMapper = method
        view.ResetCamera()
        return d

    state = {}
    timed("first picture", lambda: state.update(d=show()))
    conversion = 0.0
    if method == "PBVR":
        state["d"].UpdatePropertyInformation()
        conversion = state["d"].GetProperty("LastConversionSeconds").GetData()
    timed("orbit 30", lambda: view.GetActiveCamera().Azimuth(30))
    for k in range(edits):
        timed("edit %d" % (k + 1), lambda: tent([0.5, 0.6, 0.4][k % 3]))
    timed("edit to a 1% peak", lambda: tent(0.6, 0.01))
    d = state["d"]
    particles = R = 0
    if method == "PBVR":
        d.UpdatePropertyInformation()
        particles = d.GetProperty("LastParticleCount").GetData()
        R = d.GetProperty("SampledRepeatLevel").GetData()
    for step, seconds in rows:
        print("%s,%s,%d,%s,%s,%.3f,%d,%d,%.0f,%.3f" % (label, name, cells, method, step, seconds, particles, R,
                                                       rss_mb(), conversion if step == "first picture" else 0.0))
        sys.stdout.flush()


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    if "--no-header" not in sys.argv:
        print("label,mesh,cells,method,step,seconds,particles,R,rss_mb,conversion_s")
    args = [a for a in sys.argv[1:] if a != "--no-header"]
    main(args[0], args[1], args[2], args[3] if len(args) > 3 else "PBVR",
         int(args[4]) if len(args) > 4 else 3)
