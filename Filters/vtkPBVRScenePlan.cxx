#include "vtkPBVRScenePlan.h"

#include "vtkLogger.h"

#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRColorTable.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkDataSet.h"

extern "C"
{
#include "pbvr_error.h"
}

#include <algorithm>
#include <cmath>
#include <sstream>

namespace
{
/* Opacity control points of a vtkPiecewiseFunction as linear pieces: a
 * segment with ParaView's non-default midpoint or sharpness is followed by
 * 32 samples of the function itself. */
void OpacityPoints(vtkPiecewiseFunction* f, std::vector<double>& x, std::vector<double>& a)
{
  const int n = f->GetSize();
  for (int i = 0; i < n; ++i)
  {
    double node[4], next[4];
    f->GetNodeValue(i, node);
    x.push_back(node[0]);
    a.push_back(std::min(1.0, std::max(0.0, node[1])));
    if (i + 1 == n)
      break;
    f->GetNodeValue(i + 1, next);
    if (std::abs(node[2] - 0.5) < 1e-9 && node[3] < 0.01)
      continue;
    for (int r = 1; r < 32; ++r)
    {
      double s = node[0] + (next[0] - node[0]) * r / 32.0;
      x.push_back(s);
      a.push_back(std::min(1.0, std::max(0.0, f->GetValue(s))));
    }
  }
}

bool Several(vtkMultiProcessController* c)
{
  return c && c->GetNumberOfProcesses() > 1;
}

bool DefaultOpacity(vtkPBVRSamplingFilter* f)
{
  return !f->GetOpacityFunction() || f->GetOpacityFunction()->GetSize() == 0;
}
}

vtkPBVRScenePlan::~vtkPBVRScenePlan()
{
  pbvr_density_free(&this->Table);
  pbvr_pregen_free(&this->Pregen);
}

double vtkPBVRScenePlan::LevelSide(int k) const
{
  return this->Sized ? this->ParticleSide * std::pow(2.0, -0.5 * (this->Sizing.level_min + k))
                     : this->ParticleSide;
}

/* The bounds and cells of every block here, then over every process; the
 * array's range (for the default ramp, and LAYERED's box, which covers the
 * data's range) likewise. */
void vtkPBVRScenePlan::Reduce(vtkPBVRSamplingFilter* f, const std::vector<vtkPBVRBlock>& blocks)
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  double range[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  vtkIdType localCells = 0;
  const bool wantRange = DefaultOpacity(f) || f->IsLayered();
  for (const vtkPBVRBlock& b : blocks)
  {
    vtkDataSet* g = b.Grid;
    if (g && g->GetNumberOfPoints() > 0)
    {
      double box[6];
      g->GetBounds(box);
      for (int k = 0; k < 3; ++k)
      {
        lo[k] = std::min(lo[k], box[2 * k]);
        hi[k] = std::max(hi[k], box[2 * k + 1]);
      }
      localCells += g->GetNumberOfCells();
    }
    vtkDataArray* arr = b.Array;
    vtkDataArray* carried = b.Carried ? b.Carried : arr; /* what the particles carry */
    if (carried && this->ArrayName.empty())
      this->ArrayName = carried->GetName() && *carried->GetName() ? carried->GetName() : "Scalars";
    if (!arr || arr->GetNumberOfTuples() == 0 || !wantRange)
      continue;
    double r[2];
    const int nc = arr->GetNumberOfComponents(), component = f->GetVectorComponent();
    arr->GetRange(r, nc == 1 ? 0 : (component < nc ? component : -1));
    range[0] = std::min(range[0], r[0]);
    range[1] = std::max(range[1], r[1]);
  }
  vtkIdType cells = localCells;
  vtkMultiProcessController* c = f->GetController();
  this->Distributed = Several(c);
  if (this->Distributed)
  {
    /* Minima of (lo, -hi, range min, -range max) and the sum of the cells:
     * every process makes these two calls, whatever it holds. */
    double mins[8] = { lo[0], lo[1], lo[2], -hi[0], -hi[1], -hi[2], range[0], -range[1] };
    double globalMins[8];
    c->AllReduce(mins, globalMins, 8, vtkCommunicator::MIN_OP);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = globalMins[k];
      hi[k] = -globalMins[3 + k];
    }
    range[0] = globalMins[6];
    range[1] = -globalMins[7];
    c->AllReduce(&localCells, &cells, 1, vtkCommunicator::SUM_OP);
  }
  for (int k = 0; k < 3; ++k)
  {
    this->Bounds[2 * k] = lo[k];
    this->Bounds[2 * k + 1] = hi[k];
  }
  this->Cells = cells;
  this->ArrayRange[0] = range[0];
  this->ArrayRange[1] = range[1];
  this->D = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
    (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

/* l = D / P, or the ladder D 2^(-j/2) fitted to the scene's box; u. */
bool vtkPBVRScenePlan::SizeParticles(vtkPBVRSamplingFilter* f)
{
  const double D = this->D;
  if (!std::isfinite(D))
  {
    vtkErrorWithObjectMacro(f, "The input's bounds are not finite (an infinite coordinate): the particle size "
                  "cannot be set. Remove the points with infinite coordinates.");
    return false;
  }
  if (!(D > 0.0))
  {
    vtkErrorWithObjectMacro(f, "The input's bounds have zero size: there is no volume to sample.");
    return false;
  }
  this->ParticleSide = D / f->GetImageResolution();
  if (f->GetUseCameraSizing())
  {
    this->Sized = true;
    this->ParticleSide = D;
    this->Sizing = f->GetCameraSizing();
    const pbvr_sizing& z = this->Sizing;
    if (!(z.pixel > 0.0) || !(z.per_depth >= 0.0) || !std::isfinite(z.pixel) ||
      !std::isfinite(z.per_depth))
    {
      vtkErrorWithObjectMacro(f, "The camera sizing needs a pixel size above 0 and a size per unit depth of "
                    "0 or more (got "
        << z.pixel << " and " << z.per_depth << ").");
      return false;
    }
    const double* b = this->Bounds;
    const double box[6] = { b[0], b[2], b[4], b[1], b[3], b[5] };
    pbvr_sizing_fit(&this->Sizing, D, box);
  }
  this->UnitDistance = f->GetScalarOpacityUnitDistance() > 0.0
    ? f->GetScalarOpacityUnitDistance()
    : D / std::cbrt(static_cast<double>(this->Cells));
  return true;
}

/* ρ(s) from the opacity function; without one, ParaView's default, a ramp
 * from 0 to 1 over the array's range (over all blocks and processes). */
bool vtkPBVRScenePlan::BuildDensity(
  vtkPBVRSamplingFilter* f, const std::vector<vtkPBVRBlock>& blocks)
{
  vtkSmartPointer<vtkPiecewiseFunction> opacity = f->GetOpacityFunction();
  if (DefaultOpacity(f))
  {
    const double lo = this->ArrayRange[0], hi = this->ArrayRange[1];
    if (lo == VTK_DOUBLE_MAX) /* no block of any process has the array */
    {
      vtkErrorWithObjectMacro(f, << "Input: " << f->NoArrayMessage(blocks));
      return false;
    }
    if (!(hi > lo))
    {
      vtkErrorWithObjectMacro(f, "No OpacityFunction, and the array to sample has one value only ("
        << lo << "): there is no range to put a default ramp on. Give the filter an opacity "
                 "transfer function.");
      return false;
    }
    opacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
    opacity->AddPoint(lo, 0.0);
    opacity->AddPoint(hi, 1.0);
  }
  std::vector<double> x, a;
  OpacityPoints(opacity, x, a);
  double range[2];
  opacity->GetRange(range);
  const int err = pbvr_density_build(&this->Table, x.data(), a.data(), static_cast<int>(x.size()),
    range[0], range[1], this->UnitDistance, this->ParticleSide, f->GetDensityTableResolution());
  if (err != PBVR_OK)
  {
    vtkErrorWithObjectMacro(f, "The opacity function cannot be used (range " << range[0] << " to " << range[1]
                                                                << "): " << pbvr_strerror(err));
    return false;
  }
  return true;
}

/* LAYERED: the default box covers the data's range where ρ's end values are
 * not zero (beyond the TF's range ρ keeps them); the paper's spans the TF's
 * range only, and a warning says what that loses. */
bool vtkPBVRScenePlan::Pregenerate(vtkPBVRSamplingFilter* f)
{
  if (!f->IsLayered())
    return true;
  const bool paper = f->GetSamplingMethod() == PBVR_LAYERED_PAPER;
  const size_t N = static_cast<size_t>(f->GetPregeneratedParticles());
  const uint64_t seed = static_cast<uint64_t>(static_cast<uint32_t>(f->GetSeed()));
  const double* r = this->ArrayRange;
  const int err = paper ? pbvr_pregen_make(&this->Pregen, &this->Table, N, seed)
                        : pbvr_pregen_make_covering(&this->Pregen, &this->Table, r[0], r[1], N, seed);
  if (err != PBVR_OK)
  {
    vtkErrorWithObjectMacro(f, "Pre-generation failed: " << pbvr_strerror(err));
    return false;
  }
  const pbvr_density_table& t = this->Table;
  if (paper && t.n > 0 &&
    ((r[0] < t.range_min && t.rho[0] > 0.0) || (r[1] > t.range_max && t.rho[t.n - 1] > 0.0)))
    vtkWarningWithObjectMacro(f, "The data reach beyond the opacity function's range ["
      << t.range_min << ", " << t.range_max << "], where its end opacity is not zero: "
      << "the paper's layered sampling pre-generates particles over that range only, so cells "
         "beyond it get too few. Widen the opacity function's range to the data's ["
      << r[0] << ", " << r[1] << "], or use Layered or Exact.");
  return true;
}

/* The lookup table over its range, both ends entries (white without one). */
void vtkPBVRScenePlan::SampleColors(vtkScalarsToColors* lut)
{
  this->Colors.assign(3 * vtkPBVRColorTable::Size, 255);
  if (!lut)
    return;
  vtkPBVRColorTable::Table t =
    vtkPBVRColorTable::Sample(lut, vtkPBVRColorTable::Size, vtkPBVRColorTable::Ends, false, 3);
  this->Colors.swap(t.Bytes);
  std::copy(t.Range, t.Range + 2, this->ColorRange);
}

void vtkPBVRScenePlan::FitBudget(
  vtkPBVRSamplingFilter* f, const std::function<double()>& countPerPass, int warned[2])
{
  const vtkIdType budget = f->GetParticleBudget();
  const int asked = f->GetRepeatLevel();
  double perPass = countPerPass();
  const double wanted = perPass * asked;
  int R = asked;
  if (perPass * R > static_cast<double>(budget))
    R = static_cast<int>(std::max(1.0, std::floor(budget / perPass)));
  int coarsened = 0;
  while (this->Sized && perPass > static_cast<double>(budget) && coarsened < 16)
  {
    /* Each level halves the density (cells clamped at the coarsest level
     * do not shrink): a first guess of log2 of the excess, then level by level. */
    const int step =
      coarsened == 0 ? std::max(1, static_cast<int>(std::ceil(std::log2(perPass / budget)))) : 1;
    pbvr_sizing_coarsen(&this->Sizing, step); /* every cell's side 2^(step/2) larger */
    coarsened += step;
    perPass = countPerPass();
  }
  this->RepeatLevel = R;
  this->Coarsening = coarsened;
  if ((R < asked || coarsened > 0) && (R != warned[0] || coarsened != warned[1]))
  {
    std::ostringstream what;
    what << "About " << static_cast<vtkIdType>(wanted) << " particles at RepeatLevel " << asked
         << " are above the ParticleBudget of " << budget;
    if (coarsened > 0)
      what << " even at RepeatLevel 1: sampled with RepeatLevel 1 and particles "
           << std::pow(2.0, 0.5 * coarsened) << " times larger (coarser). Raise the budget, or zoom out.";
    else if (f->GetBudgetPassesDrawnElsewhere())
      what << ": " << R << " passes kept, the others drawn as progressive passes.";
    else
      what << ": sampled with RepeatLevel " << R
           << " (noisier). Raise the budget, or lower ImageResolution.";
    if (coarsened > 0 || !f->GetBudgetPassesDrawnElsewhere())
      vtkWarningWithObjectMacro(f, << what.str());
    else
      vtkVLogF(vtkLogger::VERBOSITY_TRACE, "%s", what.str().c_str());
  }
  warned[0] = R;
  warned[1] = coarsened;
}
