// PrintSelf of the filter and the mapper prints every setting: each one is
// set to a value of its own, and the printout must hold "Name: value" for
// each. Prints "N passed, N failed".
#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRSamplingFilter.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace
{
int passed = 0, failed = 0;

void Expect(const std::string& printed, const std::string& line)
{
  const bool ok = printed.find(line) != std::string::npos;
  ok ? ++passed : ++failed;
  if (!ok)
    std::printf("FAILED: PrintSelf lacks \"%s\"\n", line.c_str());
}

template <class T>
std::string Printed(T* object)
{
  std::ostringstream os;
  object->Print(os);
  return os.str();
}
}

int main()
{
  vtkNew<vtkPBVRSamplingFilter> f;
  vtkNew<vtkPiecewiseFunction> opacity;
  f->SetSamplingMethod(PBVR_LAYERED_PAPER);
  f->SetOpacityFunction(opacity);
  f->SetScalarOpacityUnitDistance(0.25);
  f->SetImageResolution(300);
  f->SetRepeatLevel(17);
  f->SetDelta(0.125);
  f->SetPregeneratedParticles(1234);
  f->SetSeed(42);
  f->SetDensityTableResolution(99);
  f->SetNumberOfThreads(3);
  f->SetComputeNormals(false);
  f->SetMaximumNumberOfParticles(777);
  f->SetVectorComponent(2);
  f->SetMapColors(false);
  f->SetParticleBudget(5555);
  const double plane[4] = { 1, 0, 0, -0.5 };
  f->SetViewPlanes(1, plane);
  const double eye[3] = { 0, 0, 9 }, dir[3] = { 0, 0, -1 };
  f->SetCameraSizing(eye, dir, 0.002, 0.01);
  const std::string fp = Printed(f.Get());
  for (const char* line : { "SamplingMethod: Layered (paper)", "ScalarOpacityUnitDistance: 0.25",
         "ImageResolution: 300", "RepeatLevel: 17", "Delta: 0.125", "PregeneratedParticles: 1234",
         "Seed: 42", "DensityTableResolution: 99", "NumberOfThreads: 3", "ComputeNormals: 0",
         "MaximumNumberOfParticles: 777", "VectorComponent: 2", "MapColors: 0",
         "ParticleBudget: 5555", "ViewPlanes: 1 1 0 0 -0.5",
         "CameraSizing: eye (0, 0, 9), dir (0, 0, -1), per depth 0.002, pixel 0.01",
         "SceneBounds: ", "LastCoarsening: 0", "LookupTable: ", "Controller: " })
    Expect(fp, line);
  Expect(fp, "OpacityFunction: 0x"); /* set: its address */

  vtkNew<vtkPBVRParticleMapper> m;
  vtkNew<vtkColorTransferFunction> lut;
  m->SetRepeatLevel(12);
  m->SetInteractiveRepeatLevel(3);
  m->SetShading(false);
  m->SetAmbient(0.2);
  m->SetDiffuse(0.6);
  m->SetRenderPath(vtkPBVRParticleMapper::CPU);
  m->SetNumberOfThreads(2);
  m->SetSeed(8);
  m->SetLookupTable(lut);
  m->SetColorArrayName("density");
  m->SetCompositePasses(true);
  m->SetParticleBounds(0, 1, 2, 3, 4, 5);
  const std::string mp = Printed(m.Get());
  for (const char* line : { "RepeatLevel: 12", "InteractiveRepeatLevel: 3", "Shading: 0",
         "Ambient: 0.2", "Diffuse: 0.6", "RenderPath: 2", "NumberOfThreads: 2", "Seed: 8",
         "LookupTable: ", "ColorArrayName: density", "Controller: ", "CompositePasses: 1",
         "ParticleBounds: (0, 1, 2, 3, 4, 5)" })
    Expect(mp, line);

  std::printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
