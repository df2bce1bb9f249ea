// Hardware selection through vtkPBVRParticleMapper: a rectangle over the
// particles selects the volume, as points, with particle ids in range, and a
// rectangle over the background selects nothing.
#include "pbvr_particles.h"
#include "pbvr_scene.h"
#include "vtkCamera.h"
#include "vtkHardwareSelector.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkVolume.h"

#include <cstdio>
#include <vector>

int main()
{
  // 1000 particles on a 10 x 10 x 10 lattice in [-0.5, 0.5]^3, 4 passes.
  std::vector<float> xyz;
  for (int k = 0; k < 10; k++)
    for (int j = 0; j < 10; j++)
      for (int i = 0; i < 10; i++)
        xyz.insert(xyz.end(), { -0.45f + 0.1f * i, -0.45f + 0.1f * j, -0.45f + 0.1f * k });
  const unsigned char white[3] = { 255, 255, 255 };
  auto pd = pbvr_particles::by_hand(xyz, white, { 0, 250, 500, 750, 1000 }, 0.05);

  const double black[3] = { 0, 0, 0 };
  vtkRenderer* ren = nullptr;
  auto win = pbvr_scene::make_window(200, 200, black, &ren);
  vtkNew<vtkPBVRParticleMapper> mapper;
  mapper->SetInputData(pd);
  vtkNew<vtkVolume> vol;
  vol->SetMapper(mapper);
  ren->AddVolume(vol);
  ren->ResetCamera();
  win->Render();

  int failures = 0;
  vtkNew<vtkHardwareSelector> selector;
  selector->SetRenderer(ren);
  selector->SetFieldAssociation(vtkDataObject::FIELD_ASSOCIATION_POINTS);
  selector->SetArea(50, 50, 150, 150);
  vtkSelection* sel = selector->Select();
  vtkSelectionNode* node = sel && sel->GetNumberOfNodes() > 0 ? sel->GetNode(0) : nullptr;
  vtkIdType n = 0, bad = 0;
  if (node)
  {
    auto ids = vtkIdTypeArray::SafeDownCast(node->GetSelectionList());
    n = ids ? ids->GetNumberOfTuples() : 0;
    for (vtkIdType i = 0; i < n; i++)
      bad += ids->GetValue(i) < 0 || ids->GetValue(i) >= 1000;
  }
  bool propOk = node && node->GetProperties()->Get(vtkSelectionNode::PROP()) == vol.Get();
  std::printf("centre rectangle: %lld particle ids (%lld out of range), prop %s\n",
    static_cast<long long>(n), static_cast<long long>(bad), propOk ? "the volume" : "WRONG");
  failures += !(propOk && n >= 10 && bad == 0);
  if (sel)
    sel->Delete();

  selector->SetArea(0, 0, 10, 10); // a corner: background only
  sel = selector->Select();
  std::printf("corner rectangle: %u nodes\n", sel ? sel->GetNumberOfNodes() : 0u);
  failures += !(sel && sel->GetNumberOfNodes() == 0);
  if (sel)
    sel->Delete();

  // The frame after a selection is the ensemble mean again.
  win->Render();
  std::printf("after selection: %d passes drawn\n", mapper->GetLastPassCount());
  failures += mapper->GetLastPassCount() != 4;
  std::printf("%s\n", failures ? "FAILED" : "ok");
  return failures ? 1 : 0;
}
