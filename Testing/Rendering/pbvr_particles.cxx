#include "pbvr_particles.h"

#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>

namespace pbvr_particles
{
vtkSmartPointer<vtkPolyData> sample(vtkUnstructuredGrid* grid, const std::string& array,
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, const Sampling& how)
{
  vtkNew<vtkPBVRSamplingFilter> filter;
  filter->SetInputData(grid);
  filter->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, array.c_str());
  filter->SetOpacityFunction(pwf);
  filter->SetLookupTable(ctf);
  filter->SetSamplingMethod(how.method);
  filter->SetRepeatLevel(how.repeat);
  filter->SetImageResolution(how.resolution);
  filter->SetSeed(how.seed);
  filter->SetComputeNormals(how.normals);
  filter->SetScalarOpacityUnitDistance(how.unit_distance);
  if (how.pregenerated > 0)
    filter->SetPregeneratedParticles(how.pregenerated);
  filter->Update();
  return vtkPolyData::SafeDownCast(filter->GetOutputDataObject(0));
}

vtkSmartPointer<vtkVolume> make_volume(vtkDataObject* particles, vtkPBVRParticleMapper** mapper_out)
{
  vtkNew<vtkPBVRParticleMapper> mapper;
  mapper->SetInputData(particles);
  mapper->ShadingOff();
  auto vol = vtkSmartPointer<vtkVolume>::New();
  vol->SetMapper(mapper);
  if (mapper_out)
    *mapper_out = mapper;
  return vol;
}

vtkSmartPointer<vtkPolyData> by_hand(const std::vector<float>& xyz, const unsigned char rgb[3],
  const std::vector<vtkIdType>& offsets, double side)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  vtkIdType n = static_cast<vtkIdType>(xyz.size() / 3);
  pts->SetNumberOfPoints(n);
  std::copy(xyz.begin(), xyz.end(), static_cast<float*>(pts->GetVoidPointer(0)));
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("Colors");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(n);
  for (vtkIdType i = 0; i < n; i++)
    colours->SetTypedTuple(i, rgb);
  vtkNew<vtkIdTypeArray> passes;
  passes->SetName("PBVRPassOffsets");
  for (vtkIdType o : offsets)
    passes->InsertNextValue(o);
  vtkNew<vtkDoubleArray> l;
  l->SetName("PBVRParticleSide");
  l->InsertNextValue(side);
  pd->SetPoints(pts);
  pd->GetPointData()->AddArray(colours);
  pd->GetFieldData()->AddArray(passes);
  pd->GetFieldData()->AddArray(l);
  return pd;
}

const char* method_name(int method)
{
  static const char* names[] = { "layered", "exact", "previous", "metropolis", "layered-paper" };
  return method >= 0 && method <= 4 ? names[method] : "unknown";
}
}
