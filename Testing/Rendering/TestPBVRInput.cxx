// vtkPBVRParticleMapper on input the filter did not make: each case renders
// and checks the message (text asserted) and the frame.
//  - no PBVRParticleSide: an error naming it, nothing drawn (the background);
//  - no "Colors": a warning, the particles drawn white;
//  - no PBVRPassOffsets: all points are one pass;
//  - no points: nothing drawn, no message;
//  - a resized window: the particles still drawn (the frame-sized images
//    are attached again), and back at the first size;
//  - a lookup table: the particles' scalar coloured through it at draw
//    time, and a change of the table changes the colour.
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkFloatArray.h"
#include "vtkFieldData.h"
#include "vtkNew.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace
{
/* Collects the error and warning texts of an object. */
struct Messages : vtkCommand
{
  static Messages* New() { return new Messages; }
  std::string Text;
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Text += static_cast<const char*>(data);
  }
};
}

int main()
{
  const int size = 64;
  const double background[3] = { 0.0, 0.0, 0.0 };
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(size, size, background, &ren);
  vtkNew<vtkPBVRParticleMapper> mapper;
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  ren->AddVolume(vol);
  vtkNew<Messages> messages;
  mapper->AddObserver(vtkCommand::ErrorEvent, messages);
  mapper->AddObserver(vtkCommand::WarningEvent, messages);

  // A 64 x 64 grid of particles, one per pixel, filling a parallel view.
  std::vector<float> xyz;
  for (int j = 0; j < size; j++)
    for (int i = 0; i < size; i++)
      xyz.insert(xyz.end(), { -1.f + (i + 0.5f) * 2.f / size, -1.f + (j + 0.5f) * 2.f / size, 0.f });
  const unsigned char red[3] = { 255, 0, 0 };
  auto good = [&] { return pbvr_particles::by_hand(xyz, red, { 0, size * size }, 2.0 / size); };
  auto cam = ren->GetActiveCamera();
  cam->ParallelProjectionOn();
  cam->SetPosition(0, 0, 5);
  cam->SetParallelScale(1.0);
  ren->ResetCameraClippingRange(-1, 1, -1, 1, -1, 1);

  // The colour at the centre after a render, and the messages.
  auto render = [&](vtkPolyData* pd, float rgb[3]) {
    messages->Text.clear();
    mapper->SetInputData(pd);
    win->Render();
    auto img = pbvr_scene::grab(win);
    for (int c = 0; c < 3; c++)
      rgb[c] = img.rgb[3 * (size / 2 * size + size / 2) + c];
  };
  int failures = 0;
  auto expect = [&](const char* what, bool ok) {
    std::printf("%s: %s\n", what, ok ? "ok" : "FAILED");
    failures += !ok;
  };
  float rgb[3];

  auto noSide = good();
  noSide->GetFieldData()->RemoveArray("PBVRParticleSide");
  render(noSide, rgb);
  expect("no PBVRParticleSide: error naming it, background",
    messages->Text.find("Particles without PBVRParticleSide field data") != std::string::npos &&
      rgb[0] == 0.f);

  auto noColours = good();
  noColours->GetPointData()->RemoveArray("Colors");
  render(noColours, rgb);
  expect("no Colors: warning, white",
    messages->Text.find("Particles without a uint8 \"Colors\" array or a scalar array with a lookup table: drawn white.") !=
        std::string::npos &&
      rgb[0] == 1.f && rgb[1] == 1.f && rgb[2] == 1.f);

  auto noPasses = good();
  noPasses->GetFieldData()->RemoveArray("PBVRPassOffsets");
  render(noPasses, rgb);
  expect("no PBVRPassOffsets: one pass of every point",
    messages->Text.empty() && mapper->GetLastPassCount() == 1 &&
      mapper->GetLastParticleCount() == size * size && rgb[0] == 1.f && rgb[1] == 0.f);

  vtkNew<vtkPolyData> empty;
  render(empty, rgb);
  expect("no points: nothing drawn, no message",
    messages->Text.empty() && mapper->GetLastParticleCount() == 0 && rgb[0] == 0.f);

  win->SetSize(96, 80);
  {
    messages->Text.clear();
    mapper->SetInputData(good());
    win->Render();
    auto img = pbvr_scene::grab(win);
    const float* c = &img.rgb[3 * (40 * 96 + 48)];
    expect("a resized window: the particles drawn", c[0] == 1.f && c[1] == 0.f);
  }
  win->SetSize(size, size);
  render(good(), rgb);
  expect("back at the first size: the particles drawn", rgb[0] == 1.f && rgb[1] == 0.f);

  auto scalars = good();
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(size * size);
  s->Fill(0.75);
  scalars->GetPointData()->AddArray(s);
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  ctf->AddRGBPoint(1.0, 0.0, 1.0, 0.0);
  mapper->SetLookupTable(ctf);
  mapper->SetColorArrayName("s");
  render(scalars, rgb);
  auto near = [](float a, double b) { return std::abs(a - b) <= 2.0 / 255.0; };
  expect("a lookup table colours the scalar (0, 0.75, 0.25)",
    messages->Text.empty() && near(rgb[0], 0.0) && near(rgb[1], 0.75) && near(rgb[2], 0.25));
  ctf->AddRGBPoint(1.0, 1.0, 0.0, 0.0);
  render(scalars, rgb);
  expect("a table edit recolours them (0.75, 0, 0.25)",
    near(rgb[0], 0.75) && near(rgb[1], 0.0) && near(rgb[2], 0.25));

  std::printf("%s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
