// The isosurface case of the paper: a single narrow opacity peak (the
// "narrow-peak" TF: 0.2 % of the range wide, opacity 1) on the distance from
// the centre of a tetrahedralised 32^3 grid over [-1, 1]^3, so the peak is a
// sphere. The footprint is the set of pixels an opaque rendering of the
// contour at the peak's value covers; the covered fraction is the part of
// the footprint where the PBVR image (R = 144) is not the background.
// LAYERED and EXACT must cover at least MIN_COVERED of it; PREVIOUS, which
// evaluates the density once per cell and so misses a peak narrower than a
// cell's scalar range, must leave holes (cover at most MAX_HOLED).
// Usage: TestPBVRIsosurface MIN_COVERED MAX_HOLED [PNG_DIR]
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRSamplingFilter.h"

#include <vtkActor.h>
#include <vtkColorTransferFunction.h>
#include <vtkContourFilter.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace
{
bool IsBackground(const pbvr_scene::Image& img, long p)
{
  for (int c = 0; c < 3; c++)
    if (img.rgb[3 * p + c] > 0.5f / 255.f)
      return false;
  return true;
}
}

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::fprintf(stderr, "usage: %s MIN_COVERED MAX_HOLED [PNG_DIR]\n", argv[0]);
    return 2;
  }
  const double minCovered = std::atof(argv[1]), maxHoled = std::atof(argv[2]);
  const int size = 256;
  pbvr_scene::Dataset data = pbvr_scene::distance_field(32);
  vtkUnstructuredGrid* grid = data.grid;

  const double* range = data.range;
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  pbvr_scene::make_tf("narrow-peak", range, ctf, pwf);
  const double peak = range[0] + 0.5 * (range[1] - range[0]);

  const double black[3] = { 0, 0, 0 };
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(size, size, black, &ren);
  double bounds[6];
  grid->GetBounds(bounds);

  // The footprint: the contour surface at the peak, opaque.
  vtkNew<vtkContourFilter> contour;
  contour->SetInputData(grid);
  contour->SetValue(0, peak);
  vtkNew<vtkPolyDataMapper> surfaceMapper;
  surfaceMapper->SetInputConnection(contour->GetOutputPort());
  surfaceMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> surface;
  surface->SetMapper(surfaceMapper);
  ren->AddActor(surface);
  pbvr_scene::set_camera(ren, bounds);
  win->Render();
  auto footprint = pbvr_scene::grab(win);
  ren->RemoveActor(surface);

  int failures = 0;
  for (int method : { PBVR_LAYERED, PBVR_EXACT,
         PBVR_PREVIOUS })
  {
    pbvr_particles::Sampling how;
    how.method = method;
    how.resolution = size;
    auto particles = pbvr_particles::sample(grid, "distance", ctf, pwf, how);
    auto vol = pbvr_particles::make_volume(particles, nullptr);
    ren->AddVolume(vol);
    win->Render();
    auto img = pbvr_scene::grab(win);
    ren->RemoveVolume(vol);
    long inside = 0, covered = 0;
    for (long p = 0; p < static_cast<long>(size) * size; p++)
      if (!IsBackground(footprint, p))
      {
        inside++;
        covered += !IsBackground(img, p);
      }
    double fraction = inside ? static_cast<double>(covered) / inside : 0.0;
    bool holes = method == PBVR_PREVIOUS;
    bool ok = holes ? fraction <= maxHoled : fraction >= minCovered;
    std::printf("%-8s %9lld particles: covers %.4f of the %ld footprint pixels (%s %.2f)%s\n",
      pbvr_particles::method_name(method), static_cast<long long>(particles->GetNumberOfPoints()),
      fraction, inside, holes ? "at most" : "at least", holes ? maxHoled : minCovered,
      ok ? "" : "  FAILED");
    failures += !ok;
    if (argc > 3)
      pbvr_scene::write_png(img, std::string(argv[3]) + "/iso-" +
          pbvr_particles::method_name(method) + ".png");
  }
  std::printf("%s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
