"""The PBVR filter's defaults, as a pvpython user meets them:
  - with no transfer function given, OpacityFunction and LookupTable are the
    Scalars array's own, GetOpacityTransferFunction(name) and
    GetColorTransferFunction(name) (the ones the color map editor edits),
    also for an array other than the first;
  - a transfer function given to the constructor is kept;
  - None is accepted (the filter's built-in ramp) and the filter still runs;
  - Show() in a render view gives the PBVR representation, not Surface.

  pvpython test_filter_defaults.py PLUGIN.so
Prints PASS or FAIL lines; exits 1 on a failure.
"""
import sys

from paraview.simple import *

LoadPlugin(sys.argv[1], remote=False, ns=globals())
failures = []


def check(ok, what):
    print(("PASS " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def same(a, b):
    """Whether two Python proxies wrap the same server-manager proxy."""
    return a is not None and b is not None and a.SMProxy == b.SMProxy


wavelet = Wavelet(WholeExtent=[-4, 4, -4, 4, -4, 4])
tets = Tetrahedralize(Input=wavelet)
# The input's arrays are known once it has run (as after Apply in the GUI);
# before that the Scalars domain is empty and so are the defaults.
tets.UpdatePipeline()

# The defaults: the array's own transfer functions.
pbvr = PBVRLayeredSampling(Input=tets, RepeatLevel=2, ImageResolution=64)
check(list(pbvr.Scalars) == ["POINTS", "RTData"], "Scalars defaults to RTData: %s" % list(pbvr.Scalars))
check(same(pbvr.OpacityFunction, GetOpacityTransferFunction("RTData")),
      "OpacityFunction defaults to GetOpacityTransferFunction('RTData')")
check(same(pbvr.LookupTable, GetColorTransferFunction("RTData")),
      "LookupTable defaults to GetColorTransferFunction('RTData')")
# A new transfer function spans [0, 1]: rescale it to the data, as colouring
# by the array in the GUI does.
lo, hi = tets.PointData["RTData"].GetRange()
pbvr.OpacityFunction.RescaleTransferFunction(lo, hi)
pbvr.LookupTable.RescaleTransferFunction(lo, hi)
pbvr.UpdatePipeline()
n = pbvr.GetDataInformation().GetNumberOfPoints()
check(n > 0, "UpdatePipeline makes particles: %d" % n)

# The chosen array's, not the first one's.
twice = Calculator(Input=tets, ResultArrayName="twice", Function="2*RTData")
twice.UpdatePipeline()
other = PBVRLayeredSampling(Input=twice, Scalars=["POINTS", "twice"], RepeatLevel=2,
                            ImageResolution=64)
check(same(other.OpacityFunction, GetOpacityTransferFunction("twice")),
      "Scalars=twice: OpacityFunction is GetOpacityTransferFunction('twice')")
check(same(other.LookupTable, GetColorTransferFunction("twice")),
      "Scalars=twice: LookupTable is GetColorTransferFunction('twice')")

# A function given to the constructor is kept; the other one still defaults.
pwf = CreatePiecewiseFunction(Points=[lo, 0, 0.5, 0, hi, 1, 0.5, 0])
given = PBVRLayeredSampling(Input=tets, OpacityFunction=pwf, RepeatLevel=2, ImageResolution=64)
check(same(given.OpacityFunction, pwf), "an explicit OpacityFunction is kept")
check(not same(given.OpacityFunction, GetOpacityTransferFunction("RTData")),
      "the explicit OpacityFunction is not replaced by RTData's")
check(same(given.LookupTable, GetColorTransferFunction("RTData")),
      "with an explicit OpacityFunction, LookupTable still defaults to RTData's")
lut = GetColorTransferFunction("someOtherName")
given2 = PBVRLayeredSampling(Input=tets, LookupTable=lut, RepeatLevel=2, ImageResolution=64)
check(same(given2.LookupTable, lut), "an explicit LookupTable is kept")

# None: the filter's own ramp, and no colour map.
given.OpacityFunction = None
given.LookupTable = None
given.UpdatePipeline()
check(given.OpacityFunction is None and given.LookupTable is None, "None can be set")
check(given.GetDataInformation().GetNumberOfPoints() > 0, "with None the filter still runs")

# Shown as PBVR.
view = CreateRenderView()
display = Show(pbvr, view)
check(display.Representation == "PBVR", "Show gives the PBVR representation: %s" % display.Representation)

if failures:
    print("%d FAILED" % len(failures))
    sys.exit(1)
print("PBVR_FILTER_DEFAULTS_OK")
