#include "vtkPBVRRepresentation.h"

#include "vtkCallbackCommand.h"
#include "vtkDoubleArray.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataObjectTree.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPConvertToMultiBlockDataSet.h"
#include "vtkPBVRGather.h"
#include "vtkPBVRLeaves.h"
#include "vtkPBVRParallelChoice.h"
#include "vtkTimerLog.h"
#include "vtkLogger.h"
#include "vtkPBVRSamplingFilter.h"
#include "vtkPBVRParticleMapper.h"
#include "vtkPBVRStepCache.h"
#include "vtkPBVRViewSampling.h"
#include "vtkRenderWindow.h"
#include "vtkPVRenderView.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyData.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkDataSet.h"
#include "vtkVolume.h"

#include <algorithm>

vtkStandardNewMacro(vtkPBVRRepresentation);

namespace
{
/* The sampler's progress as this representation's (ParaView's progress bar).
 * Not the mapper's: ParaView's progress handler runs the GUI's events, and
 * in the middle of a frame that leaves the OpenGL state out of step. */
void ForwardProgress(vtkObject*, unsigned long, void* self, void* data)
{
  static_cast<vtkPBVRRepresentation*>(self)->UpdateProgress(*static_cast<double*>(data));
}

/* A shallow copy of what is shown, in a form a multiblock's block can be:
 * a partitioned dataset or collection (what the IOSS Exodus reader and
 * .vtpc files give), which a multiblock refuses, becomes the multiblock of
 * the same tree (the same leaves and flat indices), with the same structure
 * on every rank (their partition counts differ): collective. */
vtkSmartPointer<vtkDataObject> AsBlock(vtkDataObject* shown)
{
  vtkSmartPointer<vtkDataObject> copy = vtk::TakeSmartPointer(shown->NewInstance());
  copy->ShallowCopy(shown);
  if (!vtkDataObjectTree::SafeDownCast(copy) || vtkMultiBlockDataSet::SafeDownCast(copy))
    return copy;
  vtkNew<vtkPConvertToMultiBlockDataSet> convert;
  convert->SetInputData(copy);
  convert->Update();
  return convert->GetOutput();
}
}

vtkPBVRRepresentation::vtkPBVRRepresentation()
  : View(new vtkPBVRViewSampling)
  , Steps(new vtkPBVRStepCache)
{
  this->Steps->SetBudget(1024.0 * 1048576.0);
  this->Mapper = vtkPBVRParticleMapper::New();
  this->Volume = vtkVolume::New();
  this->Volume->SetMapper(this->Mapper);
  this->Sampler = vtkPBVRSamplingFilter::New();
  this->Sampler->SetMapColors(false); /* colours come from the lookup table at draw time */
  this->Sampler->SetSamplingMethod(PBVR_EXACT);
  this->Sampler->SetParticleBudget(4000000);
  this->Sampler->SetRepeatLevel(1024);
  this->Sampler->SetBudgetPassesDrawnElsewhere(true); /* the most passes: the budget sizes the kept ones */
  vtkNew<vtkCallbackCommand> progress;
  progress->SetCallback(ForwardProgress);
  progress->SetClientData(this);
  this->Sampler->AddObserver(vtkCommand::ProgressEvent, progress);
  this->SetUpRefinement();
  vtkMath::UninitializeBounds(this->DataBounds);
}

vtkPBVRRepresentation::~vtkPBVRRepresentation()
{
  this->StopRefinementTimer();
  this->Volume->Delete();
  this->Mapper->Delete();
  this->Sampler->Delete();
  if (this->ScalarOpacityFunction)
    this->ScalarOpacityFunction->UnRegister(this);
}

int vtkPBVRRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkRectilinearGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkStructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkPBVRRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkMath::UninitializeBounds(this->DataBounds);
  vtkDataObject* input = inputVector[0]->GetNumberOfInformationObjects() == 1
    ? vtkDataObject::GetData(inputVector[0], 0)
    : nullptr;
  /* A grid is sampled here; particles are shown as they are. */
  this->SamplesGrid = !vtkPBVRSamplingFilter::SampledGrids(input).empty();
  vtkDataObject* shown = input;
  if (this->SamplesGrid)
    shown = this->Sample(input) ? this->Sampler->GetOutputDataObject(0) : nullptr;
  if (auto ds = vtkDataSet::SafeDownCast(input))
    ds->GetBounds(this->DataBounds);
  else if (auto cd = vtkCompositeDataSet::SafeDownCast(input))
    cd->GetBounds(this->DataBounds);
  this->UndeliveredParticles = false;
  this->StepFromCache = false;
  this->Prepare(shown);
  this->FramesSinceChange = 0;
  const int done = this->Superclass::RequestData(request, inputVector, outputVector);
  if (this->SamplesGrid)
    this->KeepStep(shown); /* a time series' step */
  return done;
}

void vtkPBVRRepresentation::Prepare(vtkDataObject* shown)
{
  // The view moves a multiblock on every process, whatever this one holds
  // (a ParaView client holds no data, the server ranks hold the particles):
  // the data type must agree everywhere, or client and server disagree on
  // what is delivered.
  auto particles = vtkSmartPointer<vtkMultiBlockDataSet>::New();
  if (shown && (vtkDataSet::SafeDownCast(shown) || vtkCompositeDataSet::SafeDownCast(shown)))
    particles->SetBlock(0, AsBlock(shown));
  this->Particles = particles;
  /* Several ranks: gather every particle to every rank, or draw each
   * rank's own and composite their passes (see ProcessViewRequest). */
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  this->Gathered = nullptr;
  const bool several = c && c->GetNumberOfProcesses() > 1;
  this->Mapper->SetController(several ? c : nullptr);
  this->LastParallelRendering = 0;
  /* The particles' bounds, every rank's: the camera is reset to them before
   * the first frame, and every rank culls alike. */
  double bounds[6];
  vtkPBVRParticleMapper::ComputeParticleBounds(shown, bounds);
  this->Mapper->SetParticleBounds(bounds);
  this->ParticleCount = 0;
  for (vtkPolyData* leaf : vtkPBVRLeaves<vtkPolyData>(shown))
    this->ParticleCount += static_cast<double>(leaf->GetNumberOfPoints());
  if (several)
  {
    auto view = vtkPVView::SafeDownCast(this->GetView());
    const double pixels = view ? double(view->GetSize()[0]) * view->GetSize()[1] : 512.0 * 512.0;
    const bool gpu = this->Mapper->GetChosenRenderPath() == vtkPBVRParticleMapper::OPENGL;
    const vtkPBVRParallelScene scene = vtkPBVRShareParallelScene(c, shown, bounds,
      this->Mapper->GetColorArrayName(), pixels, this->FramesSinceChange, gpu, this->MeasuredRates);
    this->LastScene = scene;
    const bool composite = vtkPBVRChooseComposite(
      this->ParallelRendering, this->GatherBudget * 1048576.0, scene, &this->LastParallelReason);
    this->LastParallelRendering = composite ? PBVR_PARALLEL_COMPOSITE : PBVR_PARALLEL_GATHER;
    this->ParticleCount = scene.Particles;
    if (c->GetLocalProcessId() == 0)
      vtkVLog(vtkLogger::VERBOSITY_TRACE,
        "PBVR over " << scene.Ranks << " ranks, " << scene.Particles
                     << " particles: " << this->LastParallelReason);
    this->Mapper->SetCompositePasses(composite);
    this->Mapper->SetParticleBounds(scene.Bounds);
    if (!composite)
    {
      vtkNew<vtkTimerLog> clock;
      clock->StartTimer();
      this->Gathered = vtkPBVRGatherParticles(c, shown, this->Mapper->GetColorArrayName());
      clock->StopTimer();
      this->GatherSeconds = clock->GetElapsedTime();
    }
  }
  /* The progressive passes go on from these particles only (not from an
   * earlier time step's that ParaView's animation cache hands the mapper). */
  this->Mapper->SetRefinedParticles(
    this->Gathered ? static_cast<vtkDataObject*>(this->Gathered) : this->Particles.Get());
}

/* Under MPI, after a frame: a gather's cost is its all-gather and the
 * first frame's reading of every particle (over the bytes the busiest
 * receiver received, as the model counts them); a frame that drew no
 * more than the kept passes gives the drawing time a particle (of every
 * particle gathered, of the most on a rank composited), scaled to all R
 * passes. Frames that refined, and frames of particles not sampled here,
 * are not measured. */
void vtkPBVRRepresentation::MeasureFrame()
{
  const vtkPBVRParallelScene& s = this->LastScene;
  if (this->LastParallelRendering == 0 || s.Particles <= 0)
    return;
  const double upload = this->Mapper->GetLastUploadSeconds();
  const double received = s.BytesPerParticle * (s.Particles - s.LeastOnOneRank);
  if (this->Gathered && this->GatherSeconds >= 0 && received > 0)
    this->MeasuredRates.GatherPerByte = (this->GatherSeconds + upload) / received;
  this->GatherSeconds = -1;
  const int passes = this->Mapper->GetLastPassCount(), R = this->SampledRepeatLevel;
  const double draw = this->Mapper->GetLastRenderSeconds() - upload;
  if (passes < 1 || R < passes || !(draw > 0))
    return;
  const double perPass = draw * R / passes;
  if (this->Gathered)
    this->MeasuredRates.GatheredPerParticle = perPass / s.Particles;
  else if (s.MostOnOneRank > 0)
    this->MeasuredRates.CompositedPerParticle = perPass / s.MostOnOneRank;
}

void vtkPBVRRepresentation::OnRenderStart(vtkObject*, unsigned long, void* self, void*)
{
  auto* me = static_cast<vtkPBVRRepresentation*>(self);
  if (auto view = vtkPVRenderView::SafeDownCast(me->GetView()))
    me->StepRefinement(view);
  me->FollowView();
}

bool vtkPBVRRepresentation::FollowView()
{
  auto view = vtkPVRenderView::SafeDownCast(this->GetView());
  if (!view || !this->SampleForView || !this->GetVisibility())
  {
    this->ParticlePixels[0] = this->ParticlePixels[1] = 0.0;
    return false;
  }
  /* Frames while the camera moves, and selections, draw what there is. */
  if (view->GetRenderWindow()->GetDesiredUpdateRate() >= 1.0 || view->GetRenderer()->GetSelector())
    return false;
  /* With several ranks every one decides alike, on rank 0's camera, and
   * the choice is all-reduced: sampling is collective. */
  pbvr_camera now{};
  int seen = vtkPBVRViewSampling::CameraOf(view, now) ? 1 : 0;
  vtkMultiProcessController* c = vtkMultiProcessController::GetGlobalController();
  const bool several = c && c->GetNumberOfProcesses() > 1;
  if (several)
    vtkPBVRViewSampling::Share(c, now, seen);
  if (!seen)
    return false;
  this->View->See(now);
  std::string why;
  const bool sized = this->ImageResolution == 0;
  int stale = this->SamplesGrid && this->NumberOfSamplings > 0 &&
    this->View->Stale(now, sized, this->ResampleFactor, why, this->ParticlePixels);
  if (several)
  {
    int any = 0;
    c->AllReduce(&stale, &any, 1, vtkCommunicator::MAX_OP);
    stale = any;
  }
  if (!stale)
    return false;
  if (!this->Sample(this->StepInput()))
    return false;
  this->LastSamplingReason = why.empty() ? "another rank's view" : why;
  vtkVLog(vtkLogger::VERBOSITY_TRACE, "PBVR sampled again: " << this->LastSamplingReason);
  this->ShowSampledHere();
  this->View->Sides(now, this->ParticlePixels); /* of the new particles */
  return true;
}

/* The particles just sampled during a frame (not delivered by ParaView):
 * prepared, given to the mapper and kept for the step shown. */
void vtkPBVRRepresentation::ShowSampledHere()
{
  vtkDataObject* out = this->Sampler->GetOutputDataObject(0);
  this->Prepare(out);
  this->UndeliveredParticles = true;
  this->ChooseMapperInput(nullptr);
  this->KeepStep(out);
  this->FramesSinceChange = 0;
}

int vtkPBVRRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    /* The opacity function is a proxy of its own: its edits reach the view,
     * not this representation's pipeline. They, and (when the view does not
     * decide) a change of the view's height that P follows, are found here
     * and sample again. */
    if (auto view = vtkPVView::SafeDownCast(this->GetView()))
      this->ViewHeight = view->GetSize()[1];
    if (this->SamplingIsStale())
      this->MarkModified();
  }
  /* A kept step needs no update (its particles are set here). */
  const bool kept = request_type == vtkPVView::REQUEST_UPDATE() && this->TakeCachedStep();
  if (!kept && !this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
    return 0;
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    vtkPVRenderView::SetPiece(inInfo, this, this->Particles);
    // Several rendering ranks draw every frame together (the mapper's
    // controller): gathered, each averages every particle's passes against
    // its own opaque geometry; composited, each draws its own particles'
    // passes and the ranks composite each pass by depth. Either way one rank
    // shows each pixel, the one with the nearest geometry there, so depth
    // compositing of the ranks' images keeps the right one, ties included.
    // ParaView still delivers the ranks' own pieces where it renders on the
    // client.
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, this->Volume->GetMatrix());
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->FramesSinceChange++;
    this->ChooseMapperInput(inInfo);
  }
  return 1;
}

/* The one place the mapper's input is chosen: every rank's particles
 * (gathered), this rank's own (composited, made here by FollowView, or a
 * kept step's; also without a render request's inInfo), or the piece
 * ParaView delivered. */
void vtkPBVRRepresentation::ChooseMapperInput(vtkInformation* inInfo)
{
  if (this->Gathered)
    this->Mapper->SetInputData(this->Gathered);
  else if (!inInfo || this->LastParallelRendering == PBVR_PARALLEL_COMPOSITE ||
    this->UndeliveredParticles)
    this->Mapper->SetInputData(this->Particles);
  else
    this->Mapper->SetInputConnection(vtkPVRenderView::GetPieceProducer(inInfo, this));
}

vtkDataObject* vtkPBVRRepresentation::GetRenderedDataObject(int)
{
  return this->Particles;
}

bool vtkPBVRRepresentation::AddToView(vtkView* view)
{
  auto rview = vtkPVRenderView::SafeDownCast(view);
  if (!rview)
    return false;
  rview->GetRenderer()->AddVolume(this->Volume);
  rview->RegisterPropForHardwareSelection(this, this->Volume);
  /* After the renderer's start has synchronised the camera (ParaView's own
   * observers, at priority 0, bring the client's or rank 0's camera): the
   * camera the frame is drawn with. */
  vtkNew<vtkCallbackCommand> start;
  start->SetCallback(vtkPBVRRepresentation::OnRenderStart);
  start->SetClientData(this);
  this->RenderStartObserver = rview->GetRenderer()->AddObserver(vtkCommand::StartEvent, start, -1.0f);
  vtkNew<vtkCallbackCommand> end;
  end->SetCallback(vtkPBVRRepresentation::OnRenderEnd);
  end->SetClientData(this);
  this->RenderEndObserver = rview->GetRenderer()->AddObserver(vtkCommand::EndEvent, end);
  return this->Superclass::AddToView(view);
}

bool vtkPBVRRepresentation::RemoveFromView(vtkView* view)
{
  auto rview = vtkPVRenderView::SafeDownCast(view);
  if (!rview)
    return false;
  rview->GetRenderer()->RemoveVolume(this->Volume);
  rview->UnRegisterPropForHardwareSelection(this, this->Volume);
  rview->GetRenderer()->RemoveObserver(this->RenderStartObserver);
  rview->GetRenderer()->RemoveObserver(this->RenderEndObserver);
  this->RenderStartObserver = this->RenderEndObserver = 0;
  this->StopRefinementTimer();
  return this->Superclass::RemoveFromView(view);
}

void vtkPBVRRepresentation::SetVisibility(bool val)
{
  this->Superclass::SetVisibility(val);
  this->Volume->SetVisibility(val ? 1 : 0);
}

void vtkPBVRRepresentation::SetStillRepeatLevel(int v)
{
  this->Mapper->SetRepeatLevel(v);
}

void vtkPBVRRepresentation::SetInteractiveRepeatLevel(int v)
{
  this->Mapper->SetInteractiveRepeatLevel(v);
}

/* The particles carry normals only for shading (12 of their 28 bytes,
 * and their sampling's interpolation): turning it on samples again. */
void vtkPBVRRepresentation::SetShading(bool v)
{
  this->Mapper->SetShading(v);
  if (this->Sampler->GetComputeNormals() == v)
    return;
  this->Sampler->SetComputeNormals(v);
  this->MarkModified();
}

void vtkPBVRRepresentation::SetAmbient(double v)
{
  this->Mapper->SetAmbient(v);
}

void vtkPBVRRepresentation::SetDiffuse(double v)
{
  this->Mapper->SetDiffuse(v);
}

void vtkPBVRRepresentation::SetRenderPath(int v)
{
  this->Mapper->SetRenderPath(v);
}

int vtkPBVRRepresentation::GetLastRenderPath()
{
  return this->Mapper->GetLastRenderPath();
}

double vtkPBVRRepresentation::GetLastRenderSeconds()
{
  return this->Mapper->GetLastRenderSeconds();
}

double vtkPBVRRepresentation::GetMostHeldParticles()
{
  return static_cast<double>(this->Mapper->GetMostHeldParticles());
}

double vtkPBVRRepresentation::GetTotalHeldParticles()
{
  return static_cast<double>(this->Mapper->GetTotalHeldParticles());
}

double vtkPBVRRepresentation::GetLastCompositeBytes()
{
  return static_cast<double>(this->Mapper->GetLastCompositeBytes());
}

double vtkPBVRRepresentation::GetLastUploadSeconds()
{
  return this->Mapper->GetLastUploadSeconds();
}

double vtkPBVRRepresentation::GetLastParticleCount()
{
  return static_cast<double>(this->Mapper->GetLastParticleCount());
}

void vtkPBVRRepresentation::SetInputArrayToProcess(
  int idx, int port, int connection, int fieldAssociation, const char* name)
{
  this->Superclass::SetInputArrayToProcess(idx, port, connection, fieldAssociation, name);
  this->Mapper->SetColorArrayName(name && *name ? name : nullptr);
  this->MarkModified(); /* another array: sample again */
}

void vtkPBVRRepresentation::SetLookupTable(vtkScalarsToColors* lut)
{
  this->Mapper->SetLookupTable(lut); /* a redraw, no sampling */
}

void vtkPBVRRepresentation::SetScalarOpacityFunction(vtkPiecewiseFunction* pwf)
{
  if (pwf == this->ScalarOpacityFunction)
    return;
  if (this->ScalarOpacityFunction)
    this->ScalarOpacityFunction->UnRegister(this);
  this->ScalarOpacityFunction = pwf;
  if (pwf)
    pwf->Register(this);
  this->MarkModified();
}

/* The sampling settings: each samples again. */
#define PBVR_SAMPLER_SETTING(Name, Type)                                                          \
  void vtkPBVRRepresentation::Set##Name(Type v)                                                    \
  {                                                                                                \
    this->Sampler->Set##Name(v);                                                                   \
    this->MarkModified();                                                                          \
  }
PBVR_SAMPLER_SETTING(SamplingMethod, int)
PBVR_SAMPLER_SETTING(RepeatLevel, int)
PBVR_SAMPLER_SETTING(ScalarOpacityUnitDistance, double)
PBVR_SAMPLER_SETTING(Delta, double)
PBVR_SAMPLER_SETTING(PregeneratedParticles, int)
PBVR_SAMPLER_SETTING(Seed, int)
PBVR_SAMPLER_SETTING(Normals, int)
#undef PBVR_SAMPLER_SETTING

void vtkPBVRRepresentation::SetParticleBudget(double v)
{
  this->Sampler->SetParticleBudget(static_cast<vtkIdType>(std::max(0.0, v)));
  this->MarkModified();
}

void vtkPBVRRepresentation::SetParallelRendering(int v)
{
  this->ParallelRendering = std::max(0, std::min(2, v));
  this->MarkModified();
}

void vtkPBVRRepresentation::SetGatherBudget(double v)
{
  this->GatherBudget = std::max(0.0, v);
  this->MarkModified();
}

void vtkPBVRRepresentation::SetSampleForView(bool v)
{
  if (v != this->SampleForView)
  {
    this->SampleForView = v;
    this->MarkModified();
  }
}

void vtkPBVRRepresentation::SetViewMargin(double v)
{
  v = std::max(0.0, std::min(4.0, v));
  if (v != this->ViewMargin)
  {
    this->ViewMargin = v;
    this->MarkModified();
  }
}

void vtkPBVRRepresentation::SetImageResolution(int v)
{
  this->ImageResolution = std::max(0, v);
  this->MarkModified();
}

void vtkPBVRRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ScalarOpacityFunction: " << this->ScalarOpacityFunction << "\n";
  os << indent << "UseSeparateOpacityArray: " << this->UseSeparateOpacityArray << "\n";
  os << indent << "OpacityArrayName: " << this->OpacityArrayName << " ("
     << (this->OpacityArrayAssociation ? "cells" : "points") << ", component "
     << this->OpacityComponent << ")\n";
  os << indent << "ImageResolution: " << this->ImageResolution << "\n";
  os << indent << "SampleForView: " << this->SampleForView << "\n";
  os << indent << "ViewMargin: " << this->ViewMargin << "\n";
  os << indent << "ResampleFactor: " << this->ResampleFactor << "\n";
  os << indent << "ParallelRendering: " << this->ParallelRendering << "\n";
  os << indent << "GatherBudget: " << this->GatherBudget << " MiB\n";
  os << indent << "NumberOfSamplings: " << this->NumberOfSamplings << "\n";
  os << indent << "LastSamplingReason: " << this->LastSamplingReason << "\n";
  os << indent << "LastSamplingSeconds: " << this->LastSamplingSeconds << "\n";
  os << indent << "SampledImageResolution: " << this->SampledImageResolution << "\n";
  os << indent << "SampledRepeatLevel: " << this->SampledRepeatLevel << "\n";
  os << indent << "SampledCellFraction: " << this->SampledCellFraction << "\n";
  os << indent << "ParticlePixels: " << this->ParticlePixels[0] << " " << this->ParticlePixels[1] << "\n";
  os << indent << "LastParallelRendering: " << this->LastParallelRendering << " ("
     << this->LastParallelReason << ")\n";
  os << indent << "Sampler:\n";
  this->Sampler->PrintSelf(os, indent.GetNextIndent());
  os << indent << "Mapper:\n";
  this->Mapper->PrintSelf(os, indent.GetNextIndent());
}
