// The filter's further passes (SamplePasses): passes beyond the kept set,
// sampled on the kept meshes with the last execution's plan, for the
// representation's progressive refinement. The first run of a plan writes
// each cell's n, the next ones read it (pbvr_params.cell_n), so a chunk of
// passes costs its particles and a walk over the cells, not the integrals.
#include "vtkPBVRSamplingFilter.h"

#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkPBVRKeptMesh.h"
#include "vtkPBVRParticleOutput.h"
#include "vtkPBVRScenePlan.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"

extern "C"
{
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_view.h"
}

#include <vector>

namespace
{
/* The run's n per cell (pbvr_params.cell_n): read where an earlier run of
 * this plan wrote them, else written by this one. Not with sizing (n is
 * per level there) nor for a block without cells. */
void UseCellCounts(pbvr_params& p, vtkPBVRScenePlan::CellCounts& c, size_t ncells, bool layered)
{
  if (p.sizing || ncells == 0)
    return;
  p.cell_n_known = c.N.size() == ncells;
  if (!p.cell_n_known)
  {
    c.N.assign(ncells, 0.0f);
    c.NIn.assign(layered ? ncells : 0, 0);
  }
  p.cell_n = c.N.data();
  p.cell_n_in = layered ? c.NIn.data() : nullptr;
}
}

vtkSmartPointer<vtkDataObject> vtkPBVRSamplingFilter::SamplePasses(
  int first, int count, const pbvr_screen_region* region)
{
  const auto method = static_cast<pbvr_method>(this->SamplingMethod);
  if (!this->Plan || method == PBVR_LAYERED_PAPER || first < 0 || count < 1 ||
    first + count > 65536)
    return nullptr;
  auto passes = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  if (this->Plan->Cells == 0)
    return passes; /* no cells here (a rank without pieces): no particles */
  vtkPBVRScenePlan& plan = *this->Plan;
  const int keptR = plan.RepeatLevel;
  plan.RepeatLevel = count; /* what the packing and the record read as R */
  plan.PassCounts.resize(this->Meshes->Size());
  bool ok = true;
  for (size_t i = 0; i < this->Meshes->Size() && ok; ++i)
  {
    vtkNew<vtkPolyData> out;
    passes->SetBlock(static_cast<unsigned int>(i), out);
    vtkPBVRKeptMesh* m = this->Meshes->At(i);
    if (!m)
      continue;
    pbvr_params p = this->CoreParams(method, count);
    p.first_pass = first;
    p.point_gradients = this->PointGradientsOf(m);
    UseCellCounts(p, plan.PassCounts[i], m->Mesh.ncells, this->IsLayered());
    p.region = region; /* applied where the counts are known (pbvr_params.region) */
    vtkPBVRBlockRecord record;
    pbvr_particles parts;
    ok = pbvr_sample(&m->Mesh, &plan.Table, &p, &parts, &record.Stats) == PBVR_OK;
    if (!ok)
    {
      plan.PassCounts[i] = vtkPBVRScenePlan::CellCounts(); /* not written: counted again */
      break;
    }
    const std::vector<vtkIdType> offsets =
      vtkPBVRPackParticles(parts, plan, this->MapColors, this->NumberOfThreads, out);
    record.Method = pbvr_method_label(method);
    record.Tets = static_cast<vtkIdType>(m->Mesh.ncells);
    record.RequestedRepeatLevel = count;
    record.Seed = this->Seed;
    vtkPBVRRecordParticles(plan, record, offsets, out);
  }
  plan.RepeatLevel = keptR;
  return ok ? passes : nullptr;
}
