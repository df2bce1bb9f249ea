"""The filter in a pvserver session with 2 ranks, driven from pvpython.

  pvpython test_pvserver.py PLUGIN MPIEXEC PVSERVER FILE ARRAY OUT_DIR

Writes FILE (a .vtu: SPX for mpi.pvserver, make_meshes.py's peak-16.vtu for
mpi.pvserver.synthetic) in 4 pieces (.pvtu), or reads a .pvtu as it is, starts `mpiexec -np 2 pvserver` on a free
port, connects, loads the plugin on the server, samples the pieces (EXACT,
R = 16, P = 256) and checks that the particle count equals the builtin
session's on the same file, and that the PBVR representation's screenshot
shows the particles (more than 5 % of the pixels differ from the
background). Then, rendered on the server's ranks (RemoteRenderThreshold
0), Parallel Rendering set from the client to Gather and to Composite: the
server's ranks chose it (their TRACE log, --log), and the two screenshots
are the same and show the particles. The grid shown with PBVR, rendered
on the server, zoomed 4 times by the client's camera: the first still
frame samples again for the view, with particles of 0.7 to 1.5 pixels.
Exits 77 (skip) without FILE.
"""
import os
import socket
import subprocess
import sys
import time

from pbvr_pieces import write_pieces

plugin, mpiexec, pvserver, mesh, array_name, out = sys.argv[1:7]
if not os.path.exists(mesh):
    print("SKIP: %s absent" % mesh)
    sys.exit(77)
os.makedirs(out, exist_ok=True)
pvtu = mesh if mesh.endswith(".pvtu") else write_pieces(
    mesh, os.path.join(out, os.path.basename(mesh).replace(".vtu", "-server.pvtu")), 4)

from paraview.simple import *  # noqa: E402


def sample():
    reader = XMLPartitionedUnstructuredGridReader(FileName=[pvtu])
    pbvr = PBVRLayeredSampling(Input=reader)
    pbvr.Scalars = ["POINTS", array_name]
    pbvr.SamplingMethod = "Exact"
    pbvr.RepeatLevel = 16
    pbvr.ImageResolution = 256
    pbvr.UpdatePipeline()
    return pbvr, pbvr.GetDataInformation().GetNumberOfPoints()


LoadPlugin(plugin, remote=False, ns=globals())
_, builtin = sample()
print("builtin session: %d particles" % builtin)
ResetSession()

with socket.socket() as s:  # a free port
    s.bind(("localhost", 0))
    port = s.getsockname()[1]
env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
# The server's TRACE log says what its ranks chose (the client's copy of the
# representation, which information properties read, renders nothing).
log = os.path.join(out, "pvserver-trace.txt")  # rank 0 writes log + ".0"
for old in (log + ".0", log + ".1"):
    if os.path.exists(old):
        os.remove(old)
server = subprocess.Popen([mpiexec, "--allow-run-as-root", "--oversubscribe", "-np", "2", pvserver,
                           "--server-port=%d" % port, "--log=%s,TRACE" % log], env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True)
failures = []
try:
    for _ in range(120):  # wait for the server to listen
        line = server.stdout.readline()
        if "Accepting connection" in line or not line:
            break
    Connect("localhost", port)
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    LoadPlugin(plugin, remote=True, ns=globals())
    pbvr, served = sample()
    print("pvserver with %d ranks: %d particles" % (ranks, served))
    if ranks != 2 or served != builtin:
        failures.append("the server made %d particles on %d ranks, the builtin session %d"
                        % (served, ranks, builtin))
    view = CreateRenderView()
    view.ViewSize = [128, 128]
    display = Show(pbvr, view)
    display.SetRepresentationType("PBVR")
    view.ResetCamera()
    png = os.path.join(out, "pvserver.png")
    SaveScreenshot(png, view, ImageResolution=[128, 128])
    if not os.path.exists(png):
        failures.append("no screenshot from the server session")
    else:
        from vtkmodules.vtkIOImage import vtkPNGReader
        from vtkmodules.util.numpy_support import vtk_to_numpy
        r = vtkPNGReader()
        r.SetFileName(png)
        r.Update()
        px = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
        drawn = (abs(px - px[0]).max(axis=1) > 8).mean()  # px[0]: a corner, the background
        print("the PBVR representation covers %.1f %% of the server's picture" % (100 * drawn))
        if not drawn > 0.05:
            failures.append("the server's picture shows no particles")
        # Rendered on the server's ranks (remote rendering forced): gathered
        # and composited, the same picture.
        view.RemoteRenderThreshold = 0
        remote = {}
        for mode in ("Gather", "Composite"):
            display.ParallelRendering = mode
            png = os.path.join(out, "pvserver-%s.png" % mode.lower())
            SaveScreenshot(png, view, ImageResolution=[128, 128])
            r.SetFileName(png)
            r.Modified()
            r.Update()
            remote[mode] = vtk_to_numpy(r.GetOutput().GetPointData().GetScalars())[:, :3].astype(int)
            print("rendered on the server, %s: %.1f %% of the picture drawn" % (
                mode, 100 * (abs(remote[mode] - remote[mode][0]).max(axis=1) > 8).mean()))
        if not (remote["Gather"] == remote["Composite"]).all():
            failures.append("the server's gathered and composited pictures differ")
        if not (abs(remote["Composite"] - remote["Composite"][0]).max(axis=1) > 8).mean() > 0.05:
            failures.append("the server's composited picture shows no particles")
    Delete(view)
    # The grid itself, rendered on the server's ranks, zoomed 4 times by the
    # client's camera as the mouse would (the servers get the camera only
    # when the frame starts): the first still frame samples for the view.
    reader = FindSource("reader") or XMLPartitionedUnstructuredGridReader(FileName=[pvtu])
    view = CreateRenderView()
    view.ViewSize = [128, 128]
    view.RemoteRenderThreshold = 0
    grid = Show(reader, view)
    ColorBy(grid, ("POINTS", array_name))
    grid.SetRepresentationType("PBVR")
    view.ResetCamera()
    Render(view)
    def resampled():  # the server's rank 0 logs each sampling for the view (TRACE)
        return [l.split("PBVR sampled again: ", 1)[1].strip() for l in open(log + ".0", errors="replace")
                if "PBVR sampled again: " in l] if os.path.exists(log + ".0") else []
    n0 = len(resampled())
    cam = view.GetActiveCamera()
    import math
    cam.SetViewAngle(2 * math.degrees(math.atan(math.tan(math.radians(cam.GetViewAngle() / 2)) / 4)))
    Render(view)
    time.sleep(1)  # the log is the server's
    after = resampled()
    print("the grid on the server, zoomed 4 times: sampled again for the view %d time(s) at the first "
          "still frame (%s)" % (len(after) - n0, "; ".join(after[n0:])))
    if len(after) != n0 + 1 or "pixels" not in after[-1]:
        failures.append("the server did not sample for the zoomed view at its first still frame")
    Delete(view)
    Disconnect()
finally:
    server.terminate()
    try:
        server.wait(timeout=30)
    except subprocess.TimeoutExpired:
        server.kill()
chosen = [l.split("particles: ", 1)[1].strip() for l in open(log + ".0", errors="replace")
          if "PBVR over 2 ranks" in l] if os.path.exists(log + ".0") else []
print("the server's ranks chose: %s" % chosen)
for mode in ("gather", "composite"):
    if not any(c.startswith(mode + ": forced") for c in chosen):
        failures.append("the server's ranks did not %s when the client asked" % mode)
print("FAIL " + "; ".join(failures) if failures else "PBVR_PVSERVER_OK")
sys.exit(1 if failures else 0)
