#include "vtkPBVRParallelChoice.h"
#include "vtkPBVRLeaves.h"

#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRParticleFields.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"

#include "vtkFieldData.h"
#include "vtkMath.h"

#include <algorithm>
#include <cstdio>

namespace
{
/* Measured on the 2-core VM with one thread a rank, 2 ranks
 * (docs/parallel-rendering.md): gathering costs 17 to 23 ns a byte of
 * particle arrays moved (the all-gather and the mapper reading the
 * gathered particles again); a CPU pass image 35 to 59 ns a particle; a
 * composited hit (sorted, sent, received, composited) about 20 ns. A GPU
 * draws a particle in about 1 ns (taken, not measured here). */
constexpr double GatherSecondsPerByte = 20e-9;
constexpr double CpuSecondsPerParticle = 40e-9;
constexpr double GpuSecondsPerParticle = 1e-9;
constexpr double SecondsPerHit = 20e-9;
}

vtkPBVRParallelScene vtkPBVRShareParallelScene(vtkMultiProcessController* c, vtkDataObject* own,
  const double own_bounds[6], const char* scalars, double pixels, double framesPerChange, bool gpu,
  const vtkPBVRParallelRates& measured)
{
  vtkPBVRParallelScene s;
  s.Ranks = c->GetNumberOfProcesses();
  double n = 0, bytes = 0, R = 0;
  for (vtkPolyData* leaf : vtkPBVRLeaves<vtkPolyData>(own))
  {
    if (leaf->GetNumberOfPoints() == 0)
      continue;
    n += static_cast<double>(leaf->GetNumberOfPoints());
    double b = 12.0;
    for (const char* name : { scalars, vtkPBVRParticleFields::Colors, vtkPBVRParticleFields::Normals,
           vtkPBVRParticleFields::Pass })
      if (vtkDataArray* a = name ? leaf->GetPointData()->GetArray(name) : nullptr)
        b += a->GetNumberOfComponents() * a->GetDataTypeSize();
    bytes = std::max(bytes, b);
    R = std::max(R, vtkPBVRParticleFields::Value(leaf, vtkPBVRParticleFields::RepeatLevel, R));
  }
  const bool any = vtkMath::AreBoundsInitialized(own_bounds);
  double lo[3], hi[3];
  for (int k = 0; k < 3; k++)
  {
    lo[k] = any ? own_bounds[2 * k] : VTK_DOUBLE_MAX;
    hi[k] = any ? own_bounds[2 * k + 1] : -VTK_DOUBLE_MAX;
  }
  double sums[1] = { n }, total[1];
  c->AllReduce(sums, total, 1, vtkCommunicator::SUM_OP);
  double maxes[16] = { n, bytes, R, pixels, framesPerChange, gpu ? 1.0 : 0.0, -lo[0], -lo[1], -lo[2],
    hi[0], hi[1], hi[2], -n, measured.GatherPerByte, measured.GatheredPerParticle,
    measured.CompositedPerParticle },
         most[16];
  c->AllReduce(maxes, most, 16, vtkCommunicator::MAX_OP);
  const double* top = most + 9;
  s.LeastOnOneRank = -most[12];
  s.Rates.GatherPerByte = most[13];
  s.Rates.GatheredPerParticle = most[14];
  s.Rates.CompositedPerParticle = most[15];
  s.Particles = total[0];
  s.MostOnOneRank = most[0];
  s.BytesPerParticle = most[1];
  s.Passes = most[2];
  s.Pixels = most[3];
  s.FramesPerChange = std::max(1.0, most[4]);
  s.GPU = most[5] > 0.5;
  if (top[0] >= -most[6])
    for (int k = 0; k < 3; k++)
    {
      s.Bounds[2 * k] = -most[6 + k];
      s.Bounds[2 * k + 1] = top[k];
    }
  return s;
}

vtkPBVRParallelCost vtkPBVRParallelEstimate(const vtkPBVRParallelScene& s)
{
  vtkPBVRParallelCost cost;
  const vtkPBVRParallelRates& m = s.Rates;
  const double draw = s.GPU ? GpuSecondsPerParticle : CpuSecondsPerParticle;
  /* A gather moves every other rank's particles to each rank: the rank
   * with the fewest receives the most, and every rank then reads and draws
   * all of them. Compositing draws a rank's own on the CPU and moves each
   * pass's hits: at most a hit a particle and a pixel a pass, shared among
   * the ranks' bands. */
  const double received = s.BytesPerParticle * (s.Particles - s.LeastOnOneRank);
  cost.Gather = (m.GatherPerByte > 0 ? m.GatherPerByte : GatherSecondsPerByte) * received;
  cost.GatheredFrame =
    (m.GatheredPerParticle > 0 ? m.GatheredPerParticle : draw) * s.Particles;
  const double hits = std::min(s.Particles, s.Passes * s.Pixels);
  cost.CompositedFrame = m.CompositedPerParticle > 0
    ? m.CompositedPerParticle * s.MostOnOneRank
    : CpuSecondsPerParticle * s.MostOnOneRank + SecondsPerHit * hits / s.Ranks;
  return cost;
}

bool vtkPBVRChooseComposite(
  int mode, double budgetBytes, const vtkPBVRParallelScene& s, std::string* why)
{
  char line[400];
  const double gathered = s.Particles * s.BytesPerParticle;
  const vtkPBVRParallelCost cost = vtkPBVRParallelEstimate(s);
  const double F = s.FramesPerChange;
  bool composite;
  if (mode == PBVR_PARALLEL_GATHER || mode == PBVR_PARALLEL_COMPOSITE)
  {
    composite = mode == PBVR_PARALLEL_COMPOSITE;
    std::snprintf(line, sizeof line, "%s: forced by Parallel Rendering",
      composite ? "composite" : "gather");
  }
  else if (gathered > budgetBytes)
  {
    composite = true;
    std::snprintf(line, sizeof line,
      "composite: gathering would hold %.0f MiB of particles on every rank, over the gather "
      "budget of %.0f MiB",
      gathered / 1048576.0, budgetBytes / 1048576.0);
  }
  else
  {
    composite = F * cost.CompositedFrame < cost.Gather + F * cost.GatheredFrame;
    std::snprintf(line, sizeof line,
      "%s: over %.0f frame(s) a data change, compositing %.3g s a frame against a gather of "
      "%.3g s and %.3g s a frame",
      composite ? "composite" : "gather", F, cost.CompositedFrame, cost.Gather,
      cost.GatheredFrame);
  }
  if (why)
    *why = line;
  return composite;
}
