/* The PBVR representation's sampling of a grid: the array it is coloured
 * by (and a separate opacity array), checked and warned about as a GUI user
 * reads it; the sampler (the PBVR filter) set up with the arrays, the
 * opacity function, the particle size and the view; and what the sampled
 * blocks record, read back for the information properties. The rest of the
 * class: vtkPBVRRepresentation.cxx. */
#include "vtkPBVRRepresentation.h"

#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRLeaves.h"
#include "vtkPBVRParticleFields.h"
#include "vtkPBVRViewSampling.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkDataSet.h"

#include <algorithm>
#include <chrono>

int vtkPBVRRepresentation::WantedImageResolution() const
{
  if (this->ImageResolution > 0)
    return this->ImageResolution;
  return this->ViewHeight > 0 ? this->ViewHeight : 512;
}

bool vtkPBVRRepresentation::SamplingIsStale() const
{
  if (!this->SamplesGrid || this->NumberOfSamplings == 0)
    return false;
  if (this->ScalarOpacityFunction &&
    this->ScalarOpacityFunction->GetMTime() > this->SampledOpacityTime)
    return true;
  if (this->SampleForView && this->ImageResolution == 0)
    return false; /* the camera decides, before each still frame */
  const double P = this->WantedImageResolution(), sampled = this->SampledImageResolution;
  return sampled > 0 && std::max(P / sampled, sampled / P) > this->ResampleFactor;
}

/* The array to sample (the one coloured by) and its association; false,
 * with a warning once, when there is nothing to sample. */
bool vtkPBVRRepresentation::ChooseArray(
  const std::vector<vtkDataSet*>& grids, std::string& name, int& association)
{
  vtkIdType cells = 0;
  for (vtkDataSet* g : grids)
    cells += g->GetNumberOfCells();
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  const bool distributed = c && c->GetNumberOfProcesses() > 1;
  if (cells == 0 && !distributed)
    return false; /* a client's empty copy, or an empty grid: nothing to sample */
  vtkInformation* chosen = this->GetInputArrayInformation(0);
  const char* chosenName = vtkPBVRSamplingFilter::ChosenArrayName(chosen);
  if (!chosenName)
  {
    if (!this->WarnedNoArray && cells > 0)
      vtkWarningMacro(<< (vtkPBVRSamplingFilter::AnyArray(grids)
          ? "PBVR samples the array the grid is coloured by, and none is chosen: pick a point "
            "or cell array in the Coloring combo box (it shows Solid Color)."
          : "The grid has no point or cell array: PBVR has nothing to sample."));
    this->WarnedNoArray = true;
    return false;
  }
  this->WarnedNoArray = false;
  name = chosenName;
  association = chosen->Has(vtkDataObject::FIELD_ASSOCIATION())
    ? chosen->Get(vtkDataObject::FIELD_ASSOCIATION())
    : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  return true;
}

/* A constant array has nothing to show: say so once. */
void vtkPBVRRepresentation::WarnIfConstant(
  const std::vector<vtkDataSet*>& grids, const std::string& name, int association)
{
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  for (vtkDataSet* g : grids)
  {
    vtkDataSetAttributes* attributes = association == vtkDataObject::FIELD_ASSOCIATION_CELLS
      ? static_cast<vtkDataSetAttributes*>(g->GetCellData())
      : static_cast<vtkDataSetAttributes*>(g->GetPointData());
    vtkDataArray* a = attributes->GetArray(name.c_str());
    if (!a || a->GetNumberOfTuples() == 0)
      continue;
    double r[2];
    a->GetRange(r, a->GetNumberOfComponents() == 1 ? 0 : -1);
    lo = std::min(lo, r[0]);
    hi = std::max(hi, r[1]);
  }
  if (lo == hi && this->WarnedConstant != name)
    vtkWarningMacro("The array '" << name << "' has one value (" << lo
                                  << ") on this grid: PBVR shows no structure by it. Colour by "
                                     "another array.");
  this->WarnedConstant = lo == hi ? name : "";
}

/* Whether the density follows a separate opacity array: asked for, and in
 * the grids (or none has a cell here); warned of once when it is missing. */
bool vtkPBVRRepresentation::ChooseOpacityArray(
  const std::vector<vtkDataSet*>& grids, const std::string& colorName)
{
  if (!this->UseSeparateOpacityArray || this->OpacityArrayName.empty())
    return false;
  const char* name = this->OpacityArrayName.c_str();
  bool cells = false, found = false;
  for (vtkDataSet* g : grids)
  {
    cells |= g->GetNumberOfCells() > 0;
    found |= (this->OpacityArrayAssociation == vtkDataObject::FIELD_ASSOCIATION_CELLS
                 ? static_cast<vtkDataSetAttributes*>(g->GetCellData())
                 : static_cast<vtkDataSetAttributes*>(g->GetPointData()))
               ->GetArray(name) != nullptr;
  }
  if (found || !cells)
  {
    this->WarnedNoOpacityArray.clear();
    return true;
  }
  if (this->WarnedNoOpacityArray != this->OpacityArrayName)
    vtkWarningMacro("The opacity array '" << name << "' is not in the grid's "
                                          << (this->OpacityArrayAssociation ? "cell" : "point")
                                          << " data: PBVR samples by the colour array '" << colorName
                                          << "'. Pick another Volume Opacity Array.");
  this->WarnedNoOpacityArray = this->OpacityArrayName;
  return false;
}

/* The sampler's input, arrays, opacity, particle size and view. With a
 * separate opacity array the sampler samples it (with its component) and
 * the particles carry the colour array; otherwise they carry the array
 * they are sampled by. */
void vtkPBVRRepresentation::SetUpSampler(const std::string& name, int association, bool separate)
{
  if (separate)
  {
    this->Sampler->SetInputArrayToProcess(
      0, 0, 0, this->OpacityArrayAssociation, this->OpacityArrayName.c_str());
    this->Sampler->SetInputArrayToProcess(1, 0, 0, association, name.c_str());
    this->Sampler->SetVectorComponent(this->OpacityComponent);
  }
  else
  {
    this->Sampler->SetInputArrayToProcess(0, 0, 0, association, name.c_str());
    this->Sampler->SetInputArrayToProcess(1, 0, 0, association, "");
    this->Sampler->SetVectorComponent(-1);
  }
  this->Sampler->SetInputConnection(this->GetInternalOutputPort());
  this->Sampler->SetOpacityFunction(this->ScalarOpacityFunction);
  this->Sampler->SetImageResolution(this->WantedImageResolution());
  if (this->SampleForView)
    this->View->Apply(this->Sampler, this->ImageResolution == 0, this->ViewMargin);
  else
  {
    this->Sampler->SetViewPlanes(0, nullptr);
    this->Sampler->ClearCameraSizing();
  }
}

/* What the blocks' field data record: their tets and those outside the
 * view, the R they were sampled with (the same for all), and their meshes'
 * conversion time. */
void vtkPBVRRepresentation::ReadSampled(vtkDataObject* out)
{
  double tets = 0.0, outside = 0.0;
  this->SampledRepeatLevel = 0;
  this->LastConversionSeconds = 0.0;
  for (vtkPolyData* block : vtkPBVRLeaves<vtkPolyData>(out))
  {
    const std::vector<double> counts =
      vtkPBVRParticleFields::Values(block, vtkPBVRParticleFields::CellCounts);
    if (counts.size() == 3)
    {
      tets += counts[0];
      outside += counts[2];
    }
    this->SampledRepeatLevel = vtkPBVRParticleFields::RepeatLevelOf(block, this->SampledRepeatLevel);
    const std::vector<double> seconds =
      vtkPBVRParticleFields::Values(block, vtkPBVRParticleFields::Seconds);
    if (!seconds.empty())
      this->LastConversionSeconds += seconds[0];
  }
  this->SampledCellFraction = tets > 0.0 ? 1.0 - outside / tets : 1.0;
}

bool vtkPBVRRepresentation::Sample(vtkDataObject* input)
{
  const std::vector<vtkDataSet*> grids = vtkPBVRSamplingFilter::SampledGrids(input);
  std::string name;
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  if (!this->ChooseArray(grids, name, association))
    return false;
  const bool separate = this->ChooseOpacityArray(grids, name);
  if (!separate)
    this->WarnIfConstant(grids, name, association);
  this->SetUpSampler(name, association, separate);
  const vtkMTimeType before = this->Sampler->GetOutputDataObject(0)
    ? this->Sampler->GetOutputDataObject(0)->GetMTime()
    : 0;
  const auto T0 = std::chrono::steady_clock::now();
  this->Sampler->Update();
  this->LastSamplingSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - T0).count();
  vtkDataObject* out = this->Sampler->GetOutputDataObject(0);
  if (out && out->GetMTime() != before)
  {
    this->NumberOfSamplings++;
    this->LastSamplingReason = this->NumberOfSamplings == 1 ? "first sampling" : "a setting changed";
  }
  this->SampledImageResolution = this->WantedImageResolution();
  this->View->Sampled(this->Sampler);
  this->ReadSampled(out);
  this->SampledOpacityTime =
    this->ScalarOpacityFunction ? this->ScalarOpacityFunction->GetMTime() : 0;
  return out != nullptr;
}

void vtkPBVRRepresentation::SetUseSeparateOpacityArray(bool v)
{
  if (v != this->UseSeparateOpacityArray)
  {
    this->UseSeparateOpacityArray = v;
    this->MarkModified();
  }
}

void vtkPBVRRepresentation::SelectOpacityArray(int, int, int, int association, const char* name)
{
  const std::string named = name ? name : "";
  if (named != this->OpacityArrayName || association != this->OpacityArrayAssociation)
  {
    this->OpacityArrayName = named;
    this->OpacityArrayAssociation = association;
    this->MarkModified();
  }
}

void vtkPBVRRepresentation::SelectOpacityArrayComponent(int component)
{
  if (component != this->OpacityComponent)
  {
    this->OpacityComponent = component;
    this->MarkModified();
  }
}
