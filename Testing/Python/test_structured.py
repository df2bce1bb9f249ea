"""Structured data as PBVR input, as a pvpython user shows it:

  pvpython test_structured.py PLUGIN.so OUT_DIR

ParaView's Wavelet on [-10, 10]^3 as image data (the source itself), as a
structured grid (Transform) and as a rectilinear grid (made here from the
image's axes), each coloured by RTData:
  - 'PBVR' is offered beside 'Volume' (in the representation proxy ParaView
    gives each type);
  - its PBVR picture is that of the same cells tetrahedralised (Tetrahedralize,
    the same seed) within MAX_RMSE_TETS: the hexahedra and voxels are split
    into tets as Tetrahedralize splits them (measured: identical);
  - its PBVR picture is ParaView's Volume on the same data (its default
    mapper for the type: the smart mapper's ray caster on image data and
    rectilinear grids, projected tetrahedra on a structured grid) within
    MAX_RMSE_VOLUME, pixel by pixel;
  - the PBVR filter on it (Exact, R = 1, P = 64) converts the mesh once: an
    opacity edit reuses it (PBVRMeshReused), a new extent converts it again.
Every picture: Exact, R = 144, no budget, the same opacity function
(0 to 0.4 over the range), Cool to Warm, unit distance 1, shading off, the
same camera, 256 x 256 over black. Prints PASS or FAIL lines with the RMSE
figures (0 to 1 per channel); exits 1 on a failure.
"""
import os
import sys

import numpy as np
from paraview import util
from paraview.simple import *
from pbvr_checks import check, failures, rmse, png_rgb

plugin, out = sys.argv[1:3]
LoadPlugin(plugin, remote=False, ns=globals())
os.makedirs(out, exist_ok=True)
EXTENT = [-10, 10, -10, 10, -10, 10]
MAX_RMSE_TETS = 0.01
MAX_RMSE_VOLUME = 0.05

# The image's point coordinates as a rectilinear grid's three axes (a
# function: the programmable filter runs its script in this interpreter's
# namespace, where loose names would replace the test's).
RECTILINEAR_SCRIPT = """
def image_as_rectilinear(image, grid):
    from vtkmodules.vtkCommonCore import vtkDoubleArray
    e, o, s = image.GetExtent(), image.GetOrigin(), image.GetSpacing()
    grid.SetExtent(e)
    axes = []
    for k in range(3):
        a = vtkDoubleArray()
        for i in range(e[2 * k], e[2 * k + 1] + 1):
            a.InsertNextValue(o[k] + i * s[k])
        axes.append(a)
    grid.SetXCoordinates(axes[0])
    grid.SetYCoordinates(axes[1])
    grid.SetZCoordinates(axes[2])
    grid.GetPointData().ShallowCopy(image.GetPointData())
image_as_rectilinear(self.GetInputDataObject(0, 0), self.GetOutputDataObject(0))
"""


wavelet = Wavelet(WholeExtent=EXTENT)
structured = Transform(Input=wavelet)
rectilinear = ProgrammableFilter(Input=wavelet, OutputDataSetType="vtkRectilinearGrid", Script=RECTILINEAR_SCRIPT,
                                 RequestInformationScript="from paraview import util\n"
                                 "util.SetOutputWholeExtent(self, %r)" % EXTENT)
wavelet.UpdatePipeline()
lo, hi = wavelet.PointData["RTData"].GetRange()
lut = GetColorTransferFunction("RTData")
pwf = GetOpacityTransferFunction("RTData")
view = CreateRenderView(ViewSize=[256, 256])
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0, 0, 0]
Render(view)  # the first render resets the camera: the camera is set after it


def picture(source, representation, name):
    """The picture of `source` as `representation` from the fixed camera,
    the representation proxy and the types it offers, and the class of the
    data shown."""
    display = Show(source, view)
    offered = (display.GetXMLName(), display.GetProperty("Representation").Available)
    ColorBy(display, ("POINTS", "RTData"))
    lut.ApplyPreset("Cool to Warm", True)
    lut.RescaleTransferFunction(lo, hi)
    pwf.Points = [lo, 0, 0.5, 0, hi, 0.4, 0.5, 0]  # after ColorBy, which rescales them
    display.SetRepresentationType(representation)
    display.ScalarOpacityUnitDistance = 1.0
    display.Shading = 0
    if representation == "PBVR":
        display.SamplingMethod = "Exact"
        display.RepeatLevel = 144
        display.ParticleBudget = 0
        display.Seed = 7
    view.CameraPosition = [40, 30, 55]
    view.CameraFocalPoint = [0, 0, 0]
    view.CameraViewUp = [0, 1, 0]
    view.CameraViewAngle = 30
    png = os.path.join(out, name + ".png")
    SaveScreenshot(png, view, ImageResolution=[256, 256])
    Hide(source, view)
    image = png_rgb(png)
    return image, offered, source.GetDataInformation().GetDataSetTypeAsString()


for name, shown in (("image", wavelet), ("structured", structured), ("rectilinear", rectilinear)):
    pbvr, offered, kind = picture(shown, "PBVR", name + "-pbvr")
    proxy, offered = offered
    check("PBVR" in offered and "Volume" in offered,
          "%s (%s, ParaView's %s): PBVR offered beside Volume" % (name, kind, proxy))
    check((np.abs(pbvr - pbvr[0]).max(axis=1) > 0.03).mean() > 0.1, "%s: the PBVR picture shows the volume" % name)
    tets, _, _ = picture(Tetrahedralize(Input=shown), "PBVR", name + "-tets-pbvr")
    e = rmse(pbvr, tets)
    check(e <= MAX_RMSE_TETS, "%s: PBVR against its tetrahedralised cells' PBVR, same seed: RMSE %.4f <= %.2f"
          % (name, e, MAX_RMSE_TETS))
    volume, _, _ = picture(shown, "Volume", name + "-volume")
    e = rmse(pbvr, volume)
    check(e <= MAX_RMSE_VOLUME, "%s: PBVR against ParaView's Volume: RMSE %.4f <= %.2f" % (name, e, MAX_RMSE_VOLUME))


def mesh_reused(sampler):
    return servermanager.Fetch(sampler).GetFieldData().GetArray("PBVRMeshReused").GetValue(0)


for name, shown in (("image", wavelet), ("structured", structured), ("rectilinear", rectilinear)):
    opacity = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, hi, 0.4, 0.5, 0])
    sampler = PBVRLayeredSampling(Input=shown, Scalars=["POINTS", "RTData"], SamplingMethod="Exact", RepeatLevel=1,
                                  ImageResolution=64, OpacityFunction=opacity)
    first = mesh_reused(sampler)
    opacity.Points = [lo, 0, 0.5, 0, hi, 0.2, 0.5, 0]
    edited = mesh_reused(sampler)
    wavelet.WholeExtent = [-10, 10, -10, 10, -10, 9]
    if shown is rectilinear:
        rectilinear.RequestInformationScript = "from paraview import util\n" \
            "util.SetOutputWholeExtent(self, [-10, 10, -10, 10, -10, 9])"
    resized = mesh_reused(sampler)
    wavelet.WholeExtent = EXTENT
    if shown is rectilinear:
        rectilinear.RequestInformationScript = "from paraview import util\nutil.SetOutputWholeExtent(self, %r)" % EXTENT
    check((first, edited, resized) == (0, 1, 0), "%s: the filter converts the mesh once, keeps it through an "
          "opacity edit and converts it again for a new extent (PBVRMeshReused %d, %d, %d)"
          % (name, first, edited, resized))
    Delete(sampler)

Delete(view)
print("FAILED" if failures else "PBVR_STRUCTURED_OK")
sys.exit(1 if failures else 0)
