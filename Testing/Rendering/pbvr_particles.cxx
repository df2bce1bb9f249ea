#include "pbvr_particles.h"

#include "vtkPBVRLayeredSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkUnstructuredGrid.h>

namespace pbvr_particles
{
vtkSmartPointer<vtkPolyData> sample(vtkUnstructuredGrid* grid, const std::string& array,
  vtkColorTransferFunction* ctf, vtkPiecewiseFunction* pwf, const Sampling& how)
{
  vtkNew<vtkPBVRLayeredSamplingFilter> filter;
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

const char* method_name(int method)
{
  static const char* names[] = { "layered", "exact", "previous", "metropolis" };
  return method >= 0 && method <= 3 ? names[method] : "unknown";
}
}
