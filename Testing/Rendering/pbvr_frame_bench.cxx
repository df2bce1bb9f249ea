// Frame-time benchmark of the particle mapper's two paths, OpenGL and CPU,
// side by side in one run. Prints CSV on stdout:
//   scene,particles,R,size,path,threads,first_s,still_s,renderer
// scene "uniform": particles made here, uniform in [-1, 1]^3, a scalar in
//   [0, 1] coloured through a lookup table, side l = D / size (D = 2 sqrt 3,
//   so a particle covers about a pixel, as the filter's default l = D / P),
//   split into R equal passes.
// scene "mainjob": the Marschner-Lobb mesh of the main job (48^3 cubes,
//   552,960 tets) sampled by the filter with EXACT, an opacity peak (alpha
//   0.95, 3 % of the range wide at its middle), R = 144 and P = size,
//   coloured through a lookup table, seen from (0.6, -1.2, 0.8).
// first_s: the first frame after new particles (the OpenGL path uploads
// them then); still_s: the median of TRIALS still frames after it (glFinish
// included). renderer: GL_RENDERER. A path is left out above its particle
// limit (the OpenGL path on llvmpipe draws 2 to 6 M particles a second).
// Usage: pbvr-frame-bench [--counts 1e6,1e7,1e8] [--repeats 1,16,144]
//   [--sizes 512,1024] [--paths gl,cpu] [--threads 0] [--trials 3]
//   [--gl-max 3e7] [--cpu-max 2e8] [--mainjob 1] [--uniform 1]
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkOpenGLRenderWindow.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtk_glew.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

namespace
{
std::vector<double> List(const char* s)
{
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    v.push_back(std::atof(item.c_str()));
  return v;
}

/* n particles uniform in [-1, 1]^3 with a scalar in [0, 1], R passes. */
vtkSmartPointer<vtkPolyData> Uniform(vtkIdType n, int R, double side)
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToFloat();
  pts->SetNumberOfPoints(n);
  vtkNew<vtkFloatArray> value;
  value->SetName("value");
  value->SetNumberOfTuples(n);
  float* p = static_cast<float*>(pts->GetVoidPointer(0));
  float* v = value->GetPointer(0);
  uint64_t s = 0x9E3779B97F4A7C15ull;
  auto next = [&s]() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<float>((z ^ (z >> 31)) >> 40) * (1.0f / 16777216.0f);
  };
  for (vtkIdType i = 0; i < n; i++)
  {
    for (int c = 0; c < 3; c++)
      p[3 * i + c] = 2.0f * next() - 1.0f;
    v[i] = 0.5f * (p[3 * i] + 1.0f) * 0.5f + 0.5f * next();
  }
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetName("PBVRPassOffsets");
  for (int r = 0; r <= R; r++)
    offsets->InsertNextValue(n * r / R);
  vtkNew<vtkDoubleArray> l;
  l->SetName("PBVRParticleSide");
  l->InsertNextValue(side);
  /* The ranges known, as the filter hands them over (the mapper's bounds
   * would otherwise scan every point in the first frame). */
  double range[2];
  for (int c = 0; c < 3; c++)
    pts->GetData()->GetRange(range, c);
  value->GetRange(range);
  pd->SetPoints(pts);
  pd->GetPointData()->SetScalars(value);
  pd->GetFieldData()->AddArray(offsets);
  pd->GetFieldData()->AddArray(l);
  return pd;
}

struct Bench
{
  std::vector<double> counts{ 1e6, 1e7, 1e8 }, repeats{ 1, 16, 144 }, sizes{ 512, 1024 };
  std::vector<std::string> paths{ "gl", "cpu" };
  int threads = 0, trials = 3;
  double glMax = 3e7, cpuMax = 2e8;
  bool mainjob = true, uniform = true;
};

/* One row: the first frame after the particles were set, then the median
 * of the still frames. */
void Row(const Bench& b, const char* scene, vtkRenderWindow* win, vtkPBVRParticleMapper* mapper,
  vtkPolyData* particles, int R, int size, const std::string& path)
{
  const bool gl = path == "gl";
  const double n = static_cast<double>(particles->GetNumberOfPoints());
  if (n > (gl ? b.glMax : b.cpuMax))
  {
    std::fprintf(stderr, "%s: %s path left out at %.0f particles\n", scene, path.c_str(), n);
    return;
  }
  mapper->SetRenderPath(gl ? vtkPBVRParticleMapper::OPENGL : vtkPBVRParticleMapper::CPU);
  mapper->SetNumberOfThreads(b.threads);
  mapper->SetRepeatLevel(R);
  vtkNew<vtkPolyData> none;
  mapper->SetInputData(none);
  win->Render();
  mapper->SetInputData(particles);
  auto t0 = std::chrono::steady_clock::now();
  win->Render();
  win->WaitForCompletion();
  double first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::vector<double> still;
  for (int t = 0; t < std::max(1, b.trials); t++)
  {
    t0 = std::chrono::steady_clock::now();
    win->Render();
    win->WaitForCompletion();
    still.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(still.begin(), still.end());
  const char* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  std::printf("%s,%.0f,%d,%d,%s,%d,%.4f,%.4f,\"%s\"\n", scene, n, R, size,
    mapper->GetLastRenderPathName(), gl ? 0 : b.threads, first, still[still.size() / 2],
    renderer ? renderer : "?");
  std::fflush(stdout);
}
}

int main(int argc, char* argv[])
{
  Bench b;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string k = argv[i];
    const char* v = argv[i + 1];
    if (k == "--counts")
      b.counts = List(v);
    else if (k == "--repeats")
      b.repeats = List(v);
    else if (k == "--sizes")
      b.sizes = List(v);
    else if (k == "--paths")
    {
      b.paths.clear();
      std::stringstream in(v);
      for (std::string p; std::getline(in, p, ',');)
        b.paths.push_back(p);
    }
    else if (k == "--threads")
      b.threads = std::atoi(v);
    else if (k == "--trials")
      b.trials = std::atoi(v);
    else if (k == "--gl-max")
      b.glMax = std::atof(v);
    else if (k == "--cpu-max")
      b.cpuMax = std::atof(v);
    else if (k == "--mainjob")
      b.mainjob = std::atoi(v) != 0;
    else if (k == "--uniform")
      b.uniform = std::atoi(v) != 0;
    else
    {
      std::fprintf(stderr, "pbvr-frame-bench: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  std::printf("scene,particles,R,size,path,threads,first_s,still_s,renderer\n");
  vtkNew<vtkColorTransferFunction> lut;
  lut->AddRGBPoint(0.0, 0.0, 0.0, 0.56);
  lut->AddRGBPoint(0.35, 0.0, 1.0, 1.0);
  lut->AddRGBPoint(0.65, 1.0, 1.0, 0.0);
  lut->AddRGBPoint(1.0, 0.5, 0.0, 0.0);
  const double background[3] = { 0.1, 0.1, 0.15 };

  if (b.mainjob)
  {
    pbvr_scene::Dataset ml = pbvr_scene::marschner_lobb(48);
    vtkUnstructuredGrid* grid = ml.grid;
    const double* range = ml.range;
    const double c = 0.5 * (range[0] + range[1]), w = 0.03 * (range[1] - range[0]);
    vtkNew<vtkPiecewiseFunction> pwf;
    pwf->AddPoint(range[0], 0);
    pwf->AddPoint(c - w / 2, 0);
    pwf->AddPoint(c, 0.95);
    pwf->AddPoint(c + w / 2, 0);
    pwf->AddPoint(range[1], 0);
    vtkNew<vtkColorTransferFunction> ctf;
    ctf->DeepCopy(lut);
    ctf->RemoveAllPoints();
    for (int k = 0; k < 4; k++)
    {
      double node[6];
      lut->GetNodeValue(k, node);
      ctf->AddRGBPoint(range[0] + node[0] * (range[1] - range[0]), node[1], node[2], node[3]);
    }
    for (double size : b.sizes)
    {
      pbvr_particles::Sampling how;
      how.method = PBVR_EXACT;
      how.repeat = 144;
      how.resolution = static_cast<int>(size);
      auto particles = pbvr_particles::sample(grid, "MarschnerLobb", ctf, pwf, how);
      vtkRenderer* ren = nullptr;
      auto win = pbvr_scene::make_window(static_cast<int>(size), static_cast<int>(size), background, &ren);
      vtkPBVRParticleMapper* mapper = nullptr;
      auto vol = pbvr_particles::make_volume(particles, &mapper);
      mapper->SetLookupTable(ctf);
      mapper->SetColorArrayName("MarschnerLobb");
      ren->AddVolume(vol);
      ren->GetActiveCamera()->SetPosition(0.6, -1.2, 0.8);
      ren->GetActiveCamera()->SetFocalPoint(0, 0, 0);
      ren->GetActiveCamera()->SetViewUp(0, 0, 1);
      ren->ResetCamera();
      for (const auto& path : b.paths)
        Row(b, "mainjob", win, mapper, particles, 144, static_cast<int>(size), path);
    }
  }
  if (b.uniform)
    for (double size : b.sizes)
    {
      vtkRenderer* ren = nullptr;
      auto win = pbvr_scene::make_window(static_cast<int>(size), static_cast<int>(size), background, &ren);
      vtkPBVRParticleMapper* mapper = nullptr;
      auto vol = pbvr_particles::make_volume(nullptr, &mapper);
      mapper->SetLookupTable(lut);
      ren->AddVolume(vol);
      const double bounds[6] = { -1, 1, -1, 1, -1, 1 };
      for (double count : b.counts)
        for (double R : b.repeats)
        {
          auto particles =
            Uniform(static_cast<vtkIdType>(count), static_cast<int>(R), 2 * std::sqrt(3.0) / size);
          mapper->SetInputData(particles);
          pbvr_scene::set_camera(ren, bounds);
          for (const auto& path : b.paths)
            Row(b, "uniform", win, mapper, particles, static_cast<int>(R), static_cast<int>(size), path);
        }
    }
  return 0;
}
