// Rendering benchmark: frame time and image error of the PBVR mapper against
// VTK's unstructured-grid volume mappers, same data, TF, unit distance and
// camera, in one run. Prints CSV on stdout:
//   dataset,renderer,method,R,particles,sample_s,frame_s,rmse,covered
// renderer: pbvr (method = sampling method, R = passes drawn), raycast (the
// reference; rmse 0), projected-tetrahedra, zsweep. frame_s is the second
// render's wall time (glFinish included; for PBVR the particles are already
// on the GPU). rmse is against the ray caster over the pixels either covers.
// Usage: pbvr-render-bench DATA_DIR [SIZE=512] [ZSWEEP_MAX_CELLS=20000]
//          [DATASETS=spx,bluntfin,oxygen] [N=LAYERED's pre-generated particles]
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s DATA_DIR [SIZE] [ZSWEEP_MAX_CELLS] [DATASETS] [N]\n", argv[0]);
    return 2;
  }
  const int size = argc > 2 ? std::atoi(argv[2]) : 512;
  const long zsweepMax = argc > 3 ? std::atol(argv[3]) : 20000;
  std::stringstream names(argc > 4 ? argv[4] : "spx,bluntfin,oxygen");
  const int pregenerated = argc > 5 ? std::atoi(argv[5]) : 0;
  std::printf("dataset,renderer,method,R,particles,sample_s,frame_s,rmse,covered\n");
  for (std::string name; std::getline(names, name, ',');)
  {
    pbvr_scene::Scene scene;
    std::string why;
    if (!pbvr_scene::make_scene(argv[1], name, size, &scene, &why))
    {
      std::fprintf(stderr, "skipping %s: %s\n", name.c_str(), why.c_str());
      continue;
    }
    const pbvr_scene::Dataset& data = scene.data;
    const double* black = scene.background;
    pbvr_scene::Image ray;
    for (auto which : { pbvr_scene::Reference::RayCast, pbvr_scene::Reference::ProjectedTetrahedra,
           pbvr_scene::Reference::ZSweep })
    {
      if (which == pbvr_scene::Reference::ZSweep && data.grid->GetNumberOfCells() > zsweepMax)
      {
        std::fprintf(stderr, "%s: zsweep skipped (%lld cells > %ld)\n", name.c_str(),
          static_cast<long long>(data.grid->GetNumberOfCells()), zsweepMax);
        continue;
      }
      auto vol = pbvr_scene::make_reference_volume(
        which, data.grid, data.array, scene.ctf, scene.pwf, scene.unit_distance);
      scene.ren->AddVolume(vol);
      double t;
      auto img = scene.frame(&t);
      if (which == pbvr_scene::Reference::RayCast)
        ray = img;
      double covered = 0, e = pbvr_scene::rmse_covered(img, ray, black, &covered, nullptr);
      std::printf("%s,%s,,,,,%.4f,%.5f,%.4f\n", name.c_str(), pbvr_scene::reference_name(which), t,
        e, covered);
      std::fflush(stdout);
      scene.ren->RemoveVolume(vol);
    }
    for (int method : { PBVR_EXACT, PBVR_LAYERED,
           PBVR_LAYERED_PAPER, PBVR_PREVIOUS,
           PBVR_METROPOLIS })
    {
      pbvr_particles::Sampling how;
      how.method = method;
      how.resolution = size;
      how.unit_distance = scene.unit_distance;
      how.pregenerated = pregenerated;
      auto t0 = std::chrono::steady_clock::now();
      auto particles = pbvr_particles::sample(data.grid, data.array, scene.ctf, scene.pwf, how);
      double sampling = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      vtkPBVRParticleMapper* mapper = nullptr;
      auto vol = pbvr_particles::make_volume(particles, &mapper);
      scene.ren->AddVolume(vol);
      for (int R : { 1, 16, 64, 144 })
      {
        mapper->SetRepeatLevel(R);
        double t;
        auto img = scene.frame(&t);
        double covered = 0, e = pbvr_scene::rmse_covered(img, ray, black, &covered, nullptr);
        std::printf("%s,pbvr,%s,%d,%lld,%.4f,%.4f,%.5f,%.4f\n", name.c_str(),
          pbvr_particles::method_name(method), R,
          static_cast<long long>(particles->GetNumberOfPoints()), sampling, t, e, covered);
        std::fflush(stdout);
      }
      scene.ren->RemoveVolume(vol);
    }
  }
  return 0;
}
