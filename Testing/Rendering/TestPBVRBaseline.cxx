// Baseline-image tests of the PBVR mapper (vtkTesting, 256 x 256, fixed
// seeds): CASE is one of
//   spx-peak-r64      SPX, sharp-peak TF, R = 64
//   bluntfin-smooth-r64, bluntfin-smooth-r1   Blunt Fin, smooth TF, R = 64 and 1
//   sphere-r64        the distance field of TestPBVRIsosurface with a smooth
//                     TF and normals (Lambert shading), an opaque sphere
//                     cutting through the particles, R = 64
// Usage: TestPBVRBaseline DATA_DIR CASE BASELINE.png TEMP_DIR [RMSE_BOUND | --generate | --paths BOUND]
// (--generate writes BASELINE.png instead of comparing; RMSE_BOUND, default
// 0.004, bounds the RMSE against the baseline beside vtkTesting's own
// comparison; --paths renders the case with the OpenGL and the CPU path,
// bounds the RMSE between the two, writing both into TEMP_DIR, and checks
// that the CPU's frame is the same with 1, 2 and 3 threads). The path of
// the baseline comparison is the mapper's automatic one (PBVR_RENDER_PATH
// chooses). Exit 77 (skip) when a dataset is missing.
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkPBVRParticleMapper.h"

#include <vtkActor.h>
#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkImageData.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTesting.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 5)
  {
    std::fprintf(stderr, "usage: %s DATA_DIR CASE BASELINE.png TEMP_DIR [--generate]\n", argv[0]);
    return 2;
  }
  const std::string which = argv[2];
  const bool generate = argc > 5 && std::strcmp(argv[5], "--generate") == 0;
  const bool paths = argc > 6 && std::strcmp(argv[5], "--paths") == 0;
  const double pathsBound = paths ? std::atof(argv[6]) : 0.0;
  const double rmseBound = argc > 5 && !generate && !paths ? std::atof(argv[5]) : 0.004;
  pbvr_scene::Dataset data;
  std::string preset = "smooth";
  int R = 64;
  bool sphere = false;
  if (which == "sphere-r64")
  {
    data = pbvr_scene::distance_field(24);
    sphere = true;
  }
  else
  {
    std::string name = which.substr(0, which.find('-')), why;
    if (!pbvr_scene::load_dataset(argv[1], name, &data, &why))
    {
      std::printf("SKIP: %s\n", why.c_str());
      return 77;
    }
    preset = which.find("peak") != std::string::npos ? "sharp-peak" : "smooth";
    R = which.substr(which.size() - 3) == "-r1" ? 1 : 64;
  }
  vtkNew<vtkColorTransferFunction> ctf;
  vtkNew<vtkPiecewiseFunction> pwf;
  pbvr_scene::make_tf(preset, data.range, ctf, pwf);

  const double background[3] = { 0.1, 0.1, 0.15 };
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(256, 256, background, &ren);
  pbvr_particles::Sampling how;
  how.repeat = R;
  how.resolution = sphere ? 128 : 256; // the shaded case needs fewer, bigger particles
  how.seed = 7;
  how.normals = sphere;
  auto particles = pbvr_particles::sample(data.grid, data.array, ctf, pwf, how);
  vtkPBVRParticleMapper* mapper = nullptr;
  auto vol = pbvr_particles::make_volume(particles, &mapper);
  mapper->SetShading(sphere);
  ren->AddVolume(vol);
  if (sphere)
  {
    vtkNew<vtkSphereSource> ball;
    ball->SetCenter(0.35, 0.2, 0.3);
    ball->SetRadius(0.55);
    ball->SetThetaResolution(48);
    ball->SetPhiResolution(48);
    vtkNew<vtkPolyDataMapper> ballMapper;
    ballMapper->SetInputConnection(ball->GetOutputPort());
    vtkNew<vtkActor> actor;
    actor->SetMapper(ballMapper);
    actor->GetProperty()->SetColor(0.9, 0.8, 0.2);
    ren->AddActor(actor);
  }
  double bounds[6];
  data.grid->GetBounds(bounds);
  pbvr_scene::set_camera(ren, bounds);
  win->Render();
  std::printf("%s: %lld particles, %d passes\n", which.c_str(),
    static_cast<long long>(particles->GetNumberOfPoints()), mapper->GetLastPassCount());

  if (paths)
  {
    /* The two paths on the same scene: the OpenGL picture, then the CPU's. */
    pbvr_scene::Image img[2];
    const int which2[2] = { vtkPBVRParticleMapper::OPENGL, vtkPBVRParticleMapper::CPU };
    for (int k = 0; k < 2; k++)
    {
      mapper->SetRenderPath(which2[k]);
      win->Render();
      img[k] = pbvr_scene::grab(win);
      pbvr_scene::write_png(img[k], std::string(argv[4]) + "/" + which + "-" +
          mapper->GetLastRenderPathName() + ".png");
      if (mapper->GetLastRenderPath() != which2[k])
      {
        std::printf("FAILED: path %d asked, %s drew\n", which2[k], mapper->GetLastRenderPathName());
        return 1;
      }
    }
    long differing = 0;
    double sum = 0;
    for (size_t q = 0; q < img[0].rgb.size(); q += 3)
    {
      double d2 = 0;
      for (int c = 0; c < 3; c++)
      {
        double d = img[0].rgb[q + c] - img[1].rgb[q + c];
        d2 += d * d;
      }
      sum += d2;
      differing += d2 > 0;
    }
    double rmse = std::sqrt(sum / static_cast<double>(img[0].rgb.size()));
    std::printf("OpenGL against CPU: RMSE %.5f (bound %.4f), %ld of %d pixels differ\n", rmse,
      pathsBound, differing, img[0].w * img[0].h);
    /* The CPU's frame does not depend on its number of threads. */
    bool sameFrames = true;
    for (int threads : { 1, 2, 3 })
    {
      mapper->SetNumberOfThreads(threads);
      win->Render();
      const bool same = pbvr_scene::grab(win).rgb == img[1].rgb;
      std::printf("CPU with %d threads: %s\n", threads, same ? "the same frame" : "a different frame");
      sameFrames = sameFrames && same;
    }
    const bool ok = rmse <= pathsBound && sameFrames;
    std::printf("%s\n", ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
  }

  if (generate)
  {
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(win);
    vtkNew<vtkPNGWriter> png;
    png->SetInputConnection(grab->GetOutputPort());
    png->SetFileName(argv[3]);
    png->Write();
    std::printf("wrote %s\n", argv[3]);
    return 0;
  }
  vtkNew<vtkTesting> testing;
  for (const char* a : { static_cast<const char*>("-V"), static_cast<const char*>(argv[3]),
         static_cast<const char*>("-T"), static_cast<const char*>(argv[4]) })
    testing->AddArgument(a);
  testing->SetRenderWindow(win);
  bool ok = testing->RegressionTest(10.0) == vtkTesting::PASSED;
  // vtkTesting's metric forgives per-pixel noise (an R = 1 image passes
  // against the R = 64 baseline), so the pixels are compared too: the RMSE
  // against the baseline must be at most RMSE_BOUND (the images are
  // reproducible: 0 on this machine).
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName(argv[3]);
  reader->Update();
  vtkImageData* base = reader->GetOutput();
  auto img = pbvr_scene::grab(win);
  int dims[3];
  base->GetDimensions(dims);
  double sum = 0;
  bool sameSize = dims[0] == img.w && dims[1] == img.h;
  if (sameSize)
  {
    int nc = base->GetNumberOfScalarComponents();
    auto px = static_cast<unsigned char*>(base->GetScalarPointer());
    for (long p = 0; p < static_cast<long>(img.w) * img.h; p++)
      for (int c = 0; c < 3; c++)
      {
        double d = px[nc * p + c] / 255.0 - img.rgb[3 * p + c];
        sum += d * d;
      }
  }
  double rmse = sameSize ? std::sqrt(sum / (3.0 * img.w * img.h)) : 1.0;
  std::printf("RMSE against the baseline %.5f (bound %.4f)\n", rmse, rmseBound);
  ok = ok && rmse <= rmseBound;
  std::printf("%s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
