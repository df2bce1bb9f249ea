// The progressive passes of vtkPBVRRepresentation: the mapper's pass source
// (the sampler's passes beyond the kept set, gathered where the ranks
// gather the kept ones), its limits from the
// representation's properties, and the GUI's steps: where the view has an
// interactor (the GUI), each still frame adds passes for a short while and
// a one-shot timer asks for the next one until the picture is finished;
// elsewhere (pvpython, pvbatch) a still frame is finished before Render
// returns (docs/progressive.md).
#include "vtkPBVRRepresentation.h"

#include "vtkCallbackCommand.h"
#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"
#include "vtkPBVRGather.h"
#include "vtkPolyData.h"
#include "vtkDoubleArray.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPVRenderView.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"

namespace
{
/* How long a GUI frame adds passes: short enough to stay responsive. */
constexpr double StepSeconds = 0.2;
/* How long the GUI's view stays on a kept time step before it is sampled
 * again to be refined: longer than an animation's frame. */
constexpr unsigned long KeptStepPauseMs = 400;
}

/* The mapper's pass source: the sampler's further passes of this rank's
 * cells; where every rank draws every particle (gathered), every rank's
 * passes gathered like the kept ones, or none when a rank failed (the
 * mapper calls it on every rank, for every chunk). */
void vtkPBVRRepresentation::SetUpRefinement()
{
  this->Mapper->SetPassSource([this](int first, int count,
                                 const pbvr_screen_region* region) -> vtkSmartPointer<vtkDataObject> {
    vtkSmartPointer<vtkDataObject> passes = this->Sampler->SamplePasses(first, count, region);
    if (!this->Gathered)
      return passes;
    vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
    int mine = passes ? 1 : 0, all = 0;
    c->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
    if (all == 0)
      return nullptr;
    return vtkPBVRGatherParticles(c, passes, this->Mapper->GetColorArrayName());
  });
}

/* Read by each frame (StepRefinement): the particles stay, and a lower
 * target or a larger RepeatLevel goes on from the frame's sums. */
void vtkPBVRRepresentation::SetRefine(bool v)
{
  this->Refine = v;
}

void vtkPBVRRepresentation::SetNoiseTarget(double v)
{
  this->NoiseTarget = v;
}

int vtkPBVRRepresentation::GetDrawnPasses()
{
  return this->Mapper->GetLastPassCount();
}

double vtkPBVRRepresentation::GetNoiseLeft()
{
  return this->Mapper->GetLastNoise();
}

int vtkPBVRRepresentation::GetRefining()
{
  return this->Mapper->GetRefining() ? 1 : 0;
}

int vtkPBVRRepresentation::GetRefinementCount()
{
  return this->Mapper->GetRefinementCount();
}

vtkDoubleArray* vtkPBVRRepresentation::GetRefinementHistory()
{
  const std::vector<double>& h = this->Mapper->GetRefinementHistory();
  this->RefinementHistory->SetNumberOfTuples(static_cast<vtkIdType>(h.size()));
  std::copy(h.begin(), h.end(), this->RefinementHistory->GetPointer(0));
  return this->RefinementHistory;
}

/* Before a frame: up to RepeatLevel passes, in steps where there is an
 * interactor to time them. */
void vtkPBVRRepresentation::StepRefinement(vtkPVRenderView* view)
{
  /* A kept step's passes need its grid: its kept ones alone until it is sampled again. */
  const bool refine = this->Refine && !this->StepFromCache;
  this->Mapper->SetMaximumPasses(refine ? this->Sampler->GetRepeatLevel() : 0);
  this->Mapper->SetNoiseTarget(this->NoiseTarget);
  this->Mapper->SetRefineByRegion(this->RefineByRegion);
  this->Mapper->SetRefinementSeconds(GUIInteractor(view) ? StepSeconds : 0.0);
}

/* After a frame: the next step, while the picture is not finished; on a
 * kept time step, its sampling once the view has stayed on it (each new
 * frame puts that off). */
void vtkPBVRRepresentation::OnRenderEnd(vtkObject*, unsigned long, void* self, void*)
{
  auto* me = static_cast<vtkPBVRRepresentation*>(self);
  me->MeasureFrame();
  vtkRenderWindowInteractor* iren = GUIInteractor(vtkPVRenderView::SafeDownCast(me->GetView()));
  const bool keptStep = me->StepFromCache && me->Refine;
  if (!iren || !(me->Mapper->GetRefining() || keptStep))
    return;
  if (me->RefineTimer != 0)
  {
    if (!keptStep)
      return;
    iren->DestroyTimer(me->RefineTimer);
  }
  if (!me->TimerObserver)
  {
    vtkNew<vtkCallbackCommand> tick;
    tick->SetCallback(vtkPBVRRepresentation::OnRefineTimer);
    tick->SetClientData(me);
    me->TimerObserver = iren->AddObserver(vtkCommand::TimerEvent, tick);
    me->TimerInteractor = iren;
  }
  me->SampleStepOnTimer = keptStep;
  me->RefineTimer = iren->CreateOneShotTimer(keptStep ? KeptStepPauseMs : 1);
}

void vtkPBVRRepresentation::OnRefineTimer(vtkObject*, unsigned long, void* self, void* data)
{
  auto* me = static_cast<vtkPBVRRepresentation*>(self);
  if (!data || *static_cast<int*>(data) != me->RefineTimer)
    return;
  me->RefineTimer = 0;
  auto view = vtkPVRenderView::SafeDownCast(me->GetView());
  if (!view || !(me->Mapper->GetRefining() || me->SampleStepOnTimer) || !me->GetVisibility())
    return;
  if (me->SampleStepOnTimer)
    me->SampleShownStep();
  view->StillRender();
}

void vtkPBVRRepresentation::StopRefinementTimer()
{
  if (this->TimerInteractor && this->TimerObserver)
    this->TimerInteractor->RemoveObserver(this->TimerObserver);
  this->TimerObserver = 0;
  this->TimerInteractor = nullptr;
  this->RefineTimer = 0;
}
