// Convergence of the ensemble mean: two particle sets of independent seeds
// (the distance field of pbvr_scene, smooth TF, EXACT, R = 64); the variance
// of the difference of their images over the covered pixels is 2 σ² / R for
// pass variance σ², so it must fall by 4 from R = 4 to 16 and from 16 to 64.
// Asserted: each ratio within [LOW, HIGH]. Usage: TestPBVRConvergence LOW HIGH
// [METHOD [N]] (exact, the default; layered; layered-paper, whose passes
// share one set of pre-generated particles per cell and so do not converge
// so; N: LAYERED's pre-generated particles).
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: %s LOW HIGH\n", argv[0]);
    return 2;
  }
  const double low = std::atof(argv[1]), high = std::atof(argv[2]);
  const std::string method = argc > 3 ? argv[3] : "exact";
  const int which = method == "layered" ? PBVR_LAYERED
    : method == "layered-paper"         ? PBVR_LAYERED_PAPER
                                        : PBVR_EXACT;
  std::printf("method %s\n", method.c_str());
  pbvr_scene::Dataset data = pbvr_scene::distance_field(24);
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  pbvr_scene::make_tf("smooth", data.range, ctf, pwf);
  const double black[3] = { 0, 0, 0 };
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(256, 256, black, &ren);
  double bounds[6];
  data.grid->GetBounds(bounds);

  vtkPBVRParticleMapper* mappers[2];
  vtkSmartPointer<vtkVolume> volumes[2];
  for (int k = 0; k < 2; k++)
  {
    pbvr_particles::Sampling how;
    how.method = which;
    how.pregenerated = argc > 4 ? std::atoi(argv[4]) : 0;
    how.repeat = 64;
    how.resolution = 128;
    how.seed = 11 + k;
    volumes[k] = pbvr_particles::make_volume(
      pbvr_particles::sample(data.grid, data.array, ctf, pwf, how), &mappers[k]);
    mappers[k]->SetSeed(k);
  }
  pbvr_scene::set_camera(ren, bounds);
  double previous = 0;
  int failures = 0;
  for (int R : { 4, 16, 64 })
  {
    pbvr_scene::Image img[2];
    for (int k = 0; k < 2; k++)
    {
      mappers[k]->SetRepeatLevel(R);
      ren->AddVolume(volumes[k]);
      win->Render();
      img[k] = pbvr_scene::grab(win);
      ren->RemoveVolume(volumes[k]);
    }
    double rmse = pbvr_scene::rmse_covered(img[0], img[1], black, nullptr, nullptr);
    double variance = rmse * rmse; // the mean difference is zero
    double ratio = previous > 0 ? previous / variance : 0;
    bool ok = previous == 0 || (ratio >= low && ratio <= high);
    std::printf("R = %2d: variance of the difference %.3e", R, variance);
    if (previous > 0)
      std::printf(", ratio to the previous level %.2f (expected 4, bounds [%.1f, %.1f])%s", ratio,
        low, high, ok ? "" : "  FAILED");
    std::printf("\n");
    failures += !ok;
    previous = variance;
  }
  std::printf("%s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
