// The time series' steps of vtkPBVRRepresentation (vtkPBVRStepCache.h): a
// step shown again is drawn from its kept particles, without an update;
// what needs its grid afterwards (a sampling for the camera, the
// progressive passes) reads the step first.
#include "vtkPBVRRepresentation.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkCommunicator.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRStepCache.h"
#include "vtkPBVRViewSampling.h"
#include "vtkPVDataRepresentationPipeline.h"
#include "vtkPVRenderView.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>

vtkRenderWindowInteractor* vtkPBVRRepresentation::GUIInteractor(vtkPVRenderView* view)
{
  vtkRenderWindowInteractor* iren = view ? view->GetInteractor() : nullptr;
  return iren && iren->IsA("QVTKInteractor") ? iren : nullptr;
}

void vtkPBVRRepresentation::SetUpdateTime(double time)
{
  this->InTimeChange = true;
  this->Superclass::SetUpdateTime(time);
  this->InTimeChange = false;
}

void vtkPBVRRepresentation::MarkModified()
{
  if (!this->InTimeChange && this->Steps)
    this->Steps->Clear();
  this->Superclass::MarkModified();
}

void vtkPBVRRepresentation::SetTimeStepCacheBudget(double mib)
{
  this->Steps->SetBudget(std::max(0.0, mib) * 1048576.0);
}

double vtkPBVRRepresentation::GetTimeStepCacheBudget()
{
  return this->Steps->GetBudget() / 1048576.0;
}

int vtkPBVRRepresentation::GetCachedSteps()
{
  return this->Steps->Size();
}

double vtkPBVRRepresentation::GetCachedStepBytes()
{
  return this->Steps->Bytes();
}

/* At a view's update: when only the time changed to a step kept (on every
 * rank), its particles are shown and the update is skipped. Not in a
 * script's still frames with progressive passes, which need the grid. */
bool vtkPBVRRepresentation::TakeCachedStep()
{
  auto view = vtkPVRenderView::SafeDownCast(this->GetView());
  if (!this->GetNeedsUpdate() || !this->GetUpdateTimeValid() || (this->Refine && !GUIInteractor(view)))
    return false;
  const vtkPBVRStepCache::Step* step =
    this->SamplesGrid ? this->Steps->Find(this->GetUpdateTime()) : nullptr;
  int mine = step ? 1 : 0, all = mine;
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  if (c && c->GetNumberOfProcesses() > 1)
    c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  if (!all)
    return false;
  this->View->TakeSampled(step->View);
  std::copy(step->DataBounds, step->DataBounds + 6, this->DataBounds);
  this->SampledRepeatLevel = step->RepeatLevel;
  this->SampledImageResolution = step->ImageResolution;
  this->SampledCellFraction = step->CellFraction;
  this->Prepare(step->Sampled);
  this->UndeliveredParticles = true;
  this->StepFromCache = true;
  this->KeptStepsShown++;
  this->SampleStepOnTimer = false;
  this->FramesSinceChange = 0;
  vtkPVDataRepresentationPipeline::SafeDownCast(this->GetExecutive())->SetNeedsUpdate(false);
  return true;
}

/* Keeps the particles just sampled for the time shown (of a time series only). */
void vtkPBVRRepresentation::KeepStep(vtkDataObject* sampled)
{
  if (!this->GetUpdateTimeValid() || !sampled || !this->GetHasTemporalPipeline())
    return;
  vtkPBVRStepCache::Step step;
  step.Sampled = vtk::TakeSmartPointer(sampled->NewInstance());
  step.Sampled->ShallowCopy(sampled);
  step.View.TakeSampled(*this->View);
  std::copy(this->DataBounds, this->DataBounds + 6, step.DataBounds);
  step.RepeatLevel = this->SampledRepeatLevel;
  step.ImageResolution = this->SampledImageResolution;
  step.CellFraction = this->SampledCellFraction;
  this->Steps->Keep(this->GetUpdateTime(), std::move(step));
}

/* The grid of the step shown: after a kept step the input still holds the
 * step last read, and the step shown is read first (collective, as the
 * pipeline's update is). */
vtkDataObject* vtkPBVRRepresentation::StepInput()
{
  vtkAlgorithmOutput* from = this->GetInputConnection(0, 0);
  if (this->StepFromCache && from && from->GetProducer())
  {
    vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
    using SDDP = vtkStreamingDemandDrivenPipeline;
    vtkNew<vtkInformationVector> requests;
    vtkNew<vtkInformation> request;
    request->Set(SDDP::UPDATE_TIME_STEP(), this->GetUpdateTime());
    request->Set(SDDP::UPDATE_PIECE_NUMBER(), c ? c->GetLocalProcessId() : 0);
    request->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), c ? c->GetNumberOfProcesses() : 1);
    request->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    requests->Append(request);
    from->GetProducer()->Update(from->GetIndex(), requests);
    this->StepFromCache = false;
  }
  return this->GetInputDataObject(0, 0);
}

/* The GUI's view stayed on a kept step: it is read and sampled again (the
 * same particles, for the same view), so that its passes can go on. */
void vtkPBVRRepresentation::SampleShownStep()
{
  this->SampleStepOnTimer = false;
  if (this->StepFromCache && this->Sample(this->StepInput()))
    this->ShowSampledHere();
}
