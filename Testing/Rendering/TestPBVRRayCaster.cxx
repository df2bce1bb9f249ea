// PBVR against VTK's own renderer: the same dataset, TF, unit distance and
// camera rendered with vtkUnstructuredGridVolumeRayCastMapper (the reference)
// and with the PBVR mapper (EXACT sampling, R = 144, P = 512) at repeat
// levels 1, 4, 16, 64 and 144. The RMSE over the pixels either image covers
// must fall as R grows (each level below the previous one) and be below
// the bound at R = 144; vtkProjectedTetrahedraMapper's RMSE is printed
// beside it. Usage: TestPBVRRayCaster DATA_DIR CASE BOUND, CASE one of
// spx (sharp-peak TF) and bluntfin (smooth TF). Exit 77 (skip) without data.
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s DATA_DIR spx|bluntfin BOUND\n", argv[0]);
    return 2;
  }
  const std::string name = argv[2];
  const double bound = std::atof(argv[3]);
  pbvr_scene::Scene scene;
  std::string why;
  if (!pbvr_scene::make_scene(argv[1], name, 512, &scene, &why))
  {
    std::printf("SKIP: %s\n", why.c_str());
    return 77;
  }
  const double* black = scene.background;
  auto reference = [&](pbvr_scene::Reference which) {
    auto vol = pbvr_scene::make_reference_volume(
      which, scene.data.grid, scene.data.array, scene.ctf, scene.pwf, scene.unit_distance);
    scene.ren->AddVolume(vol);
    auto img = scene.frame();
    scene.ren->RemoveVolume(vol);
    return img;
  };
  auto ray = reference(pbvr_scene::Reference::RayCast);
  auto pt = reference(pbvr_scene::Reference::ProjectedTetrahedra);
  double ptError = pbvr_scene::rmse_covered(pt, ray, black, nullptr, nullptr);
  std::printf("%s: projected tetrahedra RMSE %.4f\n", name.c_str(), ptError);

  pbvr_particles::Sampling how;
  how.unit_distance = scene.unit_distance;
  auto particles =
    pbvr_particles::sample(scene.data.grid, scene.data.array, scene.ctf, scene.pwf, how);
  vtkPBVRParticleMapper* mapper = nullptr;
  auto vol = pbvr_particles::make_volume(particles, &mapper);
  scene.ren->AddVolume(vol);
  int failures = 0;
  double previous = 1e9;
  for (int R : { 1, 4, 16, 64, 144 })
  {
    mapper->SetRepeatLevel(R);
    auto img = scene.frame();
    double covered = 0;
    double e = pbvr_scene::rmse_covered(img, ray, black, &covered, nullptr);
    bool ok = e < previous && (R != 144 || e <= bound);
    std::printf("%s: PBVR R = %3d RMSE %.4f over %.1f %% of the pixels%s\n", name.c_str(), R, e,
      100 * covered, ok ? "" : "  FAILED");
    if (argc > 4)
      pbvr_scene::write_png(img, std::string(argv[4]) + "/" + name + "-r" + std::to_string(R) + ".png");
    failures += !ok;
    previous = e;
  }
  if (argc > 4)
  {
    pbvr_scene::write_png(ray, std::string(argv[4]) + "/" + name + "-raycast.png");
    pbvr_scene::write_png(pt, std::string(argv[4]) + "/" + name + "-pt.png");
  }
  std::printf("bound at R = 144: %.4f; %s\n", bound, failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
