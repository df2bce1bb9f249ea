// Accumulation precision and the averaging formula of vtkPBVRParticleMapper,
// on particles made here (no sampling): a grid of particles of one colour,
// one particle per pixel at the pixel centres, covering the view (parallel
// projection, so every projected side is exactly one pixel).
//  1. Every one of R = 144 passes covers the square: every pixel inside must
//     be that colour exactly (the 8-bit frame of the mean of 144 equal
//     colours, summed in float on the GPU, in exact integers on the CPU).
//  2. Only the even passes cover it: pixels must be the mean of the colour
//     and the background, within 1/255.
//  3. RepeatLevel = 1 draws pass 0 only: the colour again.
//  4. An interactive frame (DesiredUpdateRate 15) draws R / 16 = 9 passes,
//     5 of them even: (5 colour + 4 background) / 9.
//  5. A multiblock of two blocks, one covering the even passes and one the
//     odd: every pass is covered, so the colour (both blocks are drawn, each
//     in its own passes).
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkCamera.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPNGWriter.h"
#include "vtkWindowToImageFilter.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
const int Size = 256, R = 144;
const unsigned char Colour[3] = { 200, 120, 37 };
const double Background[3] = { 0.1, 0.2, 0.3 };

/* An n x n grid of particles of side l in [-1,1]^2 at z = 0, repeated in the
 * passes where covered(r). */
vtkSmartPointer<vtkPolyData> Particles(bool (*covered)(int))
{
  const int n = Size;
  const double l = 2.0 / n;
  std::vector<float> xyz;
  std::vector<vtkIdType> offsets = { 0 };
  for (int r = 0; r < R; r++)
  {
    if (covered(r))
      for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
          xyz.insert(xyz.end(), { float(-1 + (i + 0.5) * l), float(-1 + (j + 0.5) * l), 0.f });
    offsets.push_back(static_cast<vtkIdType>(xyz.size() / 3));
  }
  return pbvr_particles::by_hand(xyz, Colour, offsets, l);
}

/* Largest difference, over the central pixels, from the expected colour. */
double Check(vtkRenderWindow* win, const double expect[3])
{
  vtkNew<vtkUnsignedCharArray> pixels;
  win->GetPixelData(0, 0, Size - 1, Size - 1, 0, pixels, 0);
  const unsigned char* px = pixels->GetPointer(0);
  double worst = 0;
  for (int y = Size / 4; y < 3 * Size / 4; y++)
    for (int x = Size / 4; x < 3 * Size / 4; x++)
      for (int c = 0; c < 3; c++)
        worst = std::fmax(worst, std::fabs(px[3 * (y * Size + x) + c] / 255.0 - expect[c]));
  return worst;
}
}

int TestPBVRAccumulation(int argc, char* argv[])
{
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(Size, Size, Background, &ren);
  vtkNew<vtkPBVRParticleMapper> mapper;
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  ren->AddVolume(vol);
  ren->GetActiveCamera()->ParallelProjectionOn();
  ren->GetActiveCamera()->SetPosition(0, 0, 5);
  ren->GetActiveCamera()->SetFocalPoint(0, 0, 0);
  ren->GetActiveCamera()->SetParallelScale(1.0); // the square fills the view
  ren->ResetCameraClippingRange(-1, 1, -1, 1, -1, 1);

  int failures = 0;
  const double colour[3] = { Colour[0] / 255.0, Colour[1] / 255.0, Colour[2] / 255.0 };
  double half[3], fiveNinths[3];
  for (int c = 0; c < 3; c++)
  {
    half[c] = 0.5 * (colour[c] + Background[c]);
    fiveNinths[c] = (5 * colour[c] + 4 * Background[c]) / 9;
  }

  struct Case
  {
    const char* name;
    bool (*covered)(int);
    int repeat;
    double updateRate;
    int passes;
    const double* expect;
    double bound; // the colour alone: exact; a mean with the background: its rounding to 8 bits
  } cases[] = {
    { "all 144 passes", [](int) { return true; }, 0, 0.0001, R, colour, 0.0 },
    { "even passes", [](int r) { return r % 2 == 0; }, 0, 0.0001, R, half, 1.0 / 255.0 },
    { "RepeatLevel 1", [](int r) { return r % 2 == 0; }, 1, 0.0001, 1, colour, 0.0 },
    { "interactive", [](int r) { return r % 2 == 0; }, 0, 15.0, R / 16, fiveNinths, 1.0 / 255.0 },
    { "two blocks", nullptr, 0, 0.0001, R, colour, 0.0 },
  };
  for (auto& c : cases)
  {
    if (c.covered)
      mapper->SetInputData(Particles(c.covered));
    else
    {
      vtkNew<vtkMultiBlockDataSet> blocks;
      blocks->SetBlock(0, Particles([](int r) { return r % 2 == 0; }));
      blocks->SetBlock(1, Particles([](int r) { return r % 2 == 1; }));
      mapper->SetInputData(blocks);
    }
    mapper->SetRepeatLevel(c.repeat);
    win->SetDesiredUpdateRate(c.updateRate);
    win->Render();
    double worst = Check(win, c.expect);
    if (argc > 1) // a folder for the images
    {
      vtkNew<vtkWindowToImageFilter> grab;
      grab->SetInput(win);
      vtkNew<vtkPNGWriter> png;
      png->SetInputConnection(grab->GetOutputPort());
      png->SetFileName((std::string(argv[1]) + "/accumulation-" + std::to_string(&c - cases) + ".png").c_str());
      png->Write();
    }
    bool ok = worst <= c.bound + 1e-9 && mapper->GetLastPassCount() == c.passes;
    std::printf("%s (%s path): %d passes, largest difference %.5f (bound %.5f): %s\n", c.name,
      mapper->GetLastRenderPathName(), mapper->GetLastPassCount(), worst, c.bound,
      ok ? "ok" : "FAILED");
    failures += !ok;
  }
  return failures == 0 ? 0 : 1;
}

int main(int argc, char* argv[])
{
  return TestPBVRAccumulation(argc, argv);
}
