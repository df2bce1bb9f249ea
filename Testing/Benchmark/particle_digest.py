"""The filter's particles on meshes ParaView makes, as digests: one line per
case (each method, cell scalars, hexahedra, a multiblock, the budget, no
colours nor normals), its digest of every point array and field-data
array (the timings left out) and its particle count.

  pvpython particle_digest.py PLUGIN.so

Run it with two builds (before and after a change that must not change
behaviour): the lines must be identical.
"""
import hashlib, sys
from paraview.simple import *
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
LoadPlugin(sys.argv[1], remote=False, ns=globals())
w = Wavelet(WholeExtent=[0, 20, 0, 20, 0, 20])
tets = Tetrahedralize(Input=w)
cellw = PointDatatoCellData(Input=tets)
hexes = Wavelet(WholeExtent=[0, 12, 0, 12, 0, 12])
hexug = MergeBlocks(Input=hexes)
mb = GroupDatasets(Input=[tets, hexug])
def digest(src, arr, assoc='POINTS', **props):
    f = PBVRLayeredSampling(Input=src, Scalars=[assoc, arr])
    for k, v in props.items():
        setattr(f, k, v)
    f.UpdatePipeline()
    d = sm.Fetch(f)
    blocks = [d] if d.IsA('vtkPolyData') else [d.GetBlock(i) for i in range(d.GetNumberOfBlocks())]
    h = hashlib.sha1()
    for b in blocks:
        pd = b.GetPointData()
        if b.GetPoints():
            h.update(vtk_to_numpy(b.GetPoints().GetData()).tobytes())
        for i in range(pd.GetNumberOfArrays()):
            h.update(pd.GetArrayName(i).encode()); h.update(vtk_to_numpy(pd.GetArray(i)).tobytes())
        fd = b.GetFieldData()
        for i in range(fd.GetNumberOfArrays()):
            a = fd.GetAbstractArray(i)
            if a.GetName() == 'PBVRSeconds': continue
            h.update(a.GetName().encode())
            if a.IsA('vtkStringArray'):
                h.update(a.GetValue(0).encode())
            else:
                h.update(vtk_to_numpy(a).tobytes())
    Delete(f)
    return h.hexdigest()[:16], sum(b.GetNumberOfPoints() for b in blocks)
for method in ['Layered', 'Exact', 'Previous', 'Metropolis', 'Layered (paper)']:
    print(method, digest(tets, 'RTData', SamplingMethod=method, RepeatLevel=16, ImageResolution=128))
print('cells', digest(cellw, 'RTData', 'CELLS', SamplingMethod='Exact', RepeatLevel=8, ImageResolution=128))
print('hexes', digest(hexug, 'RTData', SamplingMethod='Layered', RepeatLevel=8, ImageResolution=128))
print('multiblock', digest(mb, 'RTData', SamplingMethod='Exact', RepeatLevel=8, ImageResolution=128))
print('budget', digest(tets, 'RTData', SamplingMethod='Exact', RepeatLevel=144, ImageResolution=256, ParticleBudget=50000))
print('nocolors', digest(tets, 'RTData', SamplingMethod='Exact', RepeatLevel=8, ImageResolution=128, MapColors=0, ComputeNormals=0))
