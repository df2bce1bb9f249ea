// PBVR against VTK's own renderer: the same dataset, TF, unit distance and
// camera rendered with vtkUnstructuredGridVolumeRayCastMapper (the reference)
// and with the PBVR mapper (EXACT sampling, R = 144, P = 512) at repeat
// levels 1, 4, 16, 64 and 144. The RMSE over the pixels either image covers
// must fall as R grows (each level below the previous one) and be below
// the bound at R = 144; vtkProjectedTetrahedraMapper's RMSE is printed
// beside it. Usage: TestPBVRRayCaster DATA_DIR CASE BOUND [PNG_DIR], CASE one
// of spx (sharp-peak TF) and bluntfin (smooth TF). Exit 77 (skip) without data.
//
// TestPBVRRayCaster DATA_DIR CASE BOUND METHOD FACTOR RATIO samples with
// METHOD (layered or layered-paper) too, and asserts that its RMSE at
// R = 144 is at most FACTOR times EXACT's and that it falls from R = 16 to
// R = 144 by at least RATIO (3 for an error that falls as R^-1/2 all the way).
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int main(int argc, char* argv[])
{
  if (argc < 4)
  {
    std::fprintf(stderr, "usage: %s DATA_DIR spx|bluntfin BOUND\n", argv[0]);
    return 2;
  }
  const std::string name = argv[2];
  const double bound = std::atof(argv[3]);
  const std::string method = argc > 6 ? argv[4] : "";
  const double factor = argc > 6 ? std::atof(argv[5]) : 0, fall = argc > 6 ? std::atof(argv[6]) : 0;
  const char* png = argc == 5 ? argv[4] : nullptr;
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

  int failures = 0;
  /* One method's RMSE at R = 1, 4, 16, 64, 144; each must be below the one before. */
  auto errors = [&](int which, const char* label) {
    pbvr_particles::Sampling how;
    how.method = which;
    how.unit_distance = scene.unit_distance;
    auto particles =
      pbvr_particles::sample(scene.data.grid, scene.data.array, scene.ctf, scene.pwf, how);
    vtkPBVRParticleMapper* mapper = nullptr;
    auto vol = pbvr_particles::make_volume(particles, &mapper);
    scene.ren->AddVolume(vol);
    std::vector<double> out;
    double previous = 1e9;
    for (int R : { 1, 4, 16, 64, 144 })
    {
      mapper->SetRepeatLevel(R);
      auto img = scene.frame();
      double covered = 0;
      double e = pbvr_scene::rmse_covered(img, ray, black, &covered, nullptr);
      bool ok = e < previous;
      std::printf("%s: PBVR %s R = %3d RMSE %.4f over %.1f %% of the pixels%s\n", name.c_str(),
        label, R, e, 100 * covered, ok ? "" : "  FAILED");
      if (png && which == PBVR_EXACT)
        pbvr_scene::write_png(img, std::string(png) + "/" + name + "-r" + std::to_string(R) + ".png");
      failures += !ok;
      out.push_back(e);
      previous = e;
    }
    scene.ren->RemoveVolume(vol);
    return out;
  };
  auto exact = errors(PBVR_EXACT, "exact");
  if (exact[4] > bound)
  {
    std::printf("FAILED: EXACT's RMSE at R = 144 above the bound %.4f\n", bound);
    ++failures;
  }
  if (!method.empty())
  {
    const int which = method == "layered-paper" ? PBVR_LAYERED_PAPER
                                                : PBVR_LAYERED;
    auto e = errors(which, method.c_str());
    const double ratio = e[4] / exact[4], falls = e[2] / e[4];
    const bool ok = ratio <= factor && falls >= fall;
    std::printf("%s at R = 144: %.2f times EXACT's RMSE (at most %.2f); from R = 16 to 144 it "
                "falls %.2f times (at least %.2f; R^-1/2 gives 3)%s\n",
      method.c_str(), ratio, factor, falls, fall, ok ? "" : "  FAILED");
    failures += !ok;
  }
  if (png)
  {
    pbvr_scene::write_png(ray, std::string(argv[4]) + "/" + name + "-raycast.png");
    pbvr_scene::write_png(pt, std::string(argv[4]) + "/" + name + "-pt.png");
  }
  std::printf("bound at R = 144: %.4f; %s\n", bound, failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
