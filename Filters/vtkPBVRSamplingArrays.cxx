/* The PBVR filter's arrays: which array of each block is sampled (input
 * array 0, the density follows it) and which the particles carry (input
 * array 1, the colour array, when one is named), and what a user reads when
 * one is missing. The rest of the class: vtkPBVRSamplingFilter.cxx. */
#include "vtkPBVRSamplingFilter.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkPBVRScenePlan.h"
#include "vtkPointData.h"

#include <algorithm>

namespace
{
/* The component of `array` read for `component`: -1 for the magnitude (a
 * vector's -1, or one past its components), 0 for a one-component array. */
int ComponentOf(vtkDataArray* array, int component)
{
  const int nc = array->GetNumberOfComponents();
  return nc == 1 ? 0 : (component >= 0 && component < nc ? component : -1);
}
}

const char* vtkPBVRSamplingFilter::ChosenArrayName(vtkInformation* chosen)
{
  const char* name =
    chosen && chosen->Has(vtkDataObject::FIELD_NAME()) ? chosen->Get(vtkDataObject::FIELD_NAME()) : nullptr;
  return name && *name ? name : nullptr;
}

bool vtkPBVRSamplingFilter::AnyArray(const std::vector<vtkDataSet*>& grids)
{
  return std::any_of(grids.begin(), grids.end(), [](vtkDataSet* g) {
    return g && (g->GetPointData()->GetNumberOfArrays() > 0 || g->GetCellData()->GetNumberOfArrays() > 0);
  });
}

std::string vtkPBVRSamplingFilter::NoArrayMessage(const std::vector<vtkPBVRBlock>& blocks)
{
  const bool sampledThere =
    std::all_of(blocks.begin(), blocks.end(), [](const vtkPBVRBlock& b) { return b.Array; });
  const char* color = ChosenArrayName(this->GetInputArrayInformation(1));
  if (sampledThere && color)
    return std::string("the colour array '") + color +
      "' is not in the input's point or cell data: choose another.";
  if (const char* name = ChosenArrayName(this->GetInputArrayInformation(0)))
    return std::string("the array '") + name +
      "' is not in the input's point or cell data: choose another with Scalars.";
  std::vector<vtkDataSet*> grids;
  for (const vtkPBVRBlock& b : blocks)
    grids.push_back(b.Grid);
  if (AnyArray(grids))
    return "no array is chosen to sample, and the input has no active scalars: choose a point "
           "or cell array with Scalars.";
  return "the input has no point or cell array: there is nothing to sample.";
}

void vtkPBVRSamplingFilter::ChooseArrays(vtkPBVRBlock& b)
{
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  b.Array = this->GetInputArrayToProcess(0, b.Grid, association);
  b.CellScalars = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  if (!ChosenArrayName(this->GetInputArrayInformation(1)))
    return; /* the particles carry their sampled value */
  b.Carried = this->GetInputArrayToProcess(1, b.Grid, association);
  b.CarriedCells = association == vtkDataObject::FIELD_ASSOCIATION_CELLS;
  b.NoColorArray = !b.Carried;
  /* The sampled array itself, read the same way: its sampled value is the
   * one it would carry (and the particles are those made without it). */
  if (b.Carried && b.Array && b.Carried == b.Array && b.CarriedCells == b.CellScalars &&
    ComponentOf(b.Array, this->VectorComponent) == ComponentOf(b.Carried, this->ColorComponent))
    b.Carried = nullptr;
}
