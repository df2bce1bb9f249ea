/**
 * @class   vtkPBVRRepresentation
 * @brief   ParaView's "PBVR" representation: particle-based volume
 *          rendering of a grid, or of the PBVR filter's
 *          particles, by vtkPBVRParticleMapper.
 *
 * On a grid (a vtkUnstructuredGrid, vtkImageData, vtkRectilinearGrid or
 * vtkStructuredGrid, or a tree of them: a multiblock, a partitioned
 * dataset or collection) it samples the
 * grid itself with an internal vtkPBVRSamplingFilter: the colour
 * array (ColorArrayName, the Coloring combo box) is the sampled array, the
 * ScalarOpacityFunction (the array's opacity function, linked by ParaView
 * as for Volume) sets the particle density, and the sampling settings are
 * this representation's. The particles carry their scalar, which the mapper
 * colours through LookupTable at draw time, so that:
 *  - a colour-map edit (colours, range, preset) redraws without sampling;
 *  - an opacity edit samples again, with the mesh and its index kept;
 *  - the view decides what is sampled (SampleForView, vtkPBVRViewSampling.h):
 *    the cells outside the camera's view (widened by ViewMargin) are left
 *    out, and each cell's particles are sized to about one pixel at its
 *    depth, their density following (ρ l² kept), so the zoom changes the
 *    detail, not the brightness. At each still frame's start the camera is checked
 *    against what was sampled: the grid is sampled again when a particle in
 *    view would be drawn larger than ResampleFactor pixels or every one
 *    smaller than 1 / ResampleFactor, or when cells enter the view; frames
 *    while the camera moves draw the particles there are. Off, or with
 *    ImageResolution set: l = D / P, P the view's height in pixels unless
 *    ImageResolution is set.
 * A ParticleBudget lowers R when the expected count is above it.
 *
 * On particles (vtkPolyData made by the PBVR filter, or a composite of them)
 * it draws them as they are, coloured through LookupTable when they carry
 * the colour array, else with their "Colors".
 *
 * Under MPI each rank samples its own pieces; every rank then gathers every
 * particle (vtkPBVRGather.h) and draws them against its own opaque
 * geometry, and IceT composites the frames by depth.
 */
#ifndef vtkPBVRRepresentation_h
#define vtkPBVRRepresentation_h

#include "PBVRRepresentationModule.h"
#include "vtkPVDataRepresentation.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include "vtkPBVRParallelChoice.h"

#include <memory>
#include <string>
#include <vector>

class vtkPBVRSamplingFilter;
class vtkPBVRParticleMapper;
class vtkPBVRViewSampling;
class vtkPBVRStepCache;
class vtkRenderWindowInteractor;
class vtkObject;
class vtkPiecewiseFunction;
class vtkDataSet;
class vtkDoubleArray;
class vtkPolyData;
class vtkPVRenderView;
class vtkScalarsToColors;
class vtkVolume;

class PBVRREPRESENTATION_EXPORT vtkPBVRRepresentation : public vtkPVDataRepresentation
{
public:
  static vtkPBVRRepresentation* New();
  vtkTypeMacro(vtkPBVRRepresentation, vtkPVDataRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;
  void SetVisibility(bool val) override;
  vtkDataObject* GetRenderedDataObject(int port) override;

  ///@{
  /// Colouring: the array (ParaView's ColorArrayName), its lookup table and
  /// its opacity function.
  using Superclass::SetInputArrayToProcess;
  void SetInputArrayToProcess(
    int idx, int port, int connection, int fieldAssociation, const char* name) override;
  void SetLookupTable(vtkScalarsToColors* lut);
  void SetScalarOpacityFunction(vtkPiecewiseFunction* pwf);
  ///@}

  ///@{
  /// A separate opacity array, as for ParaView's Volume (off by default).
  /// On, the particle density follows the opacity array (its component
  /// OpacityComponent; one past its components, or -1: the magnitude)
  /// through ScalarOpacityFunction, and each particle carries the colour
  /// array's value at its position, which the mapper colours through
  /// LookupTable. An opacity array the grid lacks is warned of, and the
  /// colour array sampled. Each change samples again.
  void SetUseSeparateOpacityArray(bool);
  void SelectOpacityArray(int idx, int port, int connection, int association, const char* name);
  void SelectOpacityArrayComponent(int component);
  ///@}

  ///@{
  /// Sampling a grid (the filter's settings of the same names). ImageResolution
  /// 0 (default): the view's height in pixels.
  void SetSamplingMethod(int);
  void SetRepeatLevel(int);
  void SetImageResolution(int);
  void SetScalarOpacityUnitDistance(double);
  void SetDelta(double);
  void SetPregeneratedParticles(int);
  void SetSeed(int);
  void SetParticleBudget(double);
  /// The normals Shading uses: 0 flat (per cell), 1 smooth (from the
  /// points' gradients); the filter's Normals.
  void SetNormals(int);
  ///@}

  /// The view decides what is sampled (default on); off: the whole grid at
  /// l = D / P, sampled again when the view's height moves past
  /// ResampleFactor from P.
  void SetSampleForView(bool);
  vtkGetMacro(SampleForView, bool);
  /// The region sampled: the view widened by this fraction of its half
  /// width and height on each side (default 0.25), so that pans within it
  /// reuse the particles.
  void SetViewMargin(double);
  vtkGetMacro(ViewMargin, double);
  /// How far the particles may drift from one pixel before the grid is
  /// sampled again (default 2): past ResampleFactor pixels, or all under
  /// 1 / ResampleFactor.
  vtkSetClampMacro(ResampleFactor, double, 1.0, 100.0);
  vtkGetMacro(ResampleFactor, double);
  /// The last still frame's particle sides in view, smallest and largest,
  /// in pixels (0 0 when none is in view or the view does not decide).
  vtkGetVector2Macro(ParticlePixels, double);
  /// Why the grid was last sampled again, in words.
  const char* GetLastSamplingReason() { return this->LastSamplingReason.c_str(); }
  /// Of this process's cells, the fraction the last sampling did not leave
  /// out as outside the view (1 without a view).
  vtkGetMacro(SampledCellFraction, double);

  ///@{
  /// Drawing (the mapper's): passes in a still frame (0: all R) and while
  /// the camera moves (0: R / 16), Lambert shading.
  void SetStillRepeatLevel(int);
  void SetInteractiveRepeatLevel(int);
  void SetShading(bool);
  void SetAmbient(double);
  void SetDiffuse(double);
  /// The path that makes the pass images: 0 automatic (PBVR_RENDER_PATH,
  /// else the CPU under software OpenGL), 1 OpenGL, 2 CPU.
  void SetRenderPath(int);
  ///@}

  ///@{
  /// Several ranks: 0 automatic (the cost model of vtkPBVRParallelChoice.h),
  /// 1 gather (every rank holds and draws every particle), 2 composite
  /// (each holds its own; the passes are composited by depth). The gather
  /// budget, in MiB a rank: past it, automatic composites.
  void SetParallelRendering(int);
  vtkGetMacro(ParallelRendering, int);
  void SetGatherBudget(double);
  vtkGetMacro(GatherBudget, double);
  /// What the last data change chose: 0 one rank, 1 gather, 2 composite;
  /// and why, in words (also logged at TRACE verbosity).
  vtkGetMacro(LastParallelRendering, int);
  const char* GetLastParallelReason() { return this->LastParallelReason.c_str(); }
  /// The last frame drawn on the CPU: the most particles a rank held to
  /// draw it and all ranks together, and the most bytes a rank's
  /// compositing held beside them and the sums (0 without compositing).
  double GetMostHeldParticles();
  double GetTotalHeldParticles();
  /// The particles of the last data change, every rank's together.
  vtkGetMacro(ParticleCount, double);
  double GetLastCompositeBytes();
  ///@}

  /// How many times this representation sampled its grid (0 on particles):
  /// a colour edit leaves it, an opacity edit adds one.
  vtkGetMacro(NumberOfSamplings, int);
  /// The image resolution P of the last sampling.
  vtkGetMacro(SampledImageResolution, int);
  /// The wall time of the last sampling (the internal filter's update).
  vtkGetMacro(LastSamplingSeconds, double);
  /// Of the last sampling, the seconds its blocks' mesh conversion took
  /// (0 where each block's converted mesh was kept).
  vtkGetMacro(LastConversionSeconds, double);
  /// R of the last sampling (lower than RepeatLevel when the budget bit).
  vtkGetMacro(SampledRepeatLevel, int);
  /// The mapper's last frame: its wall time and the particles drawn.
  double GetLastRenderSeconds();
  double GetLastParticleCount();
  double GetLastUploadSeconds();
  /// The path of the mapper's last frame: 1 OpenGL, 2 CPU (0 before any).
  int GetLastRenderPath();
  vtkPBVRParticleMapper* GetMapper() { return this->Mapper; }
  vtkPBVRSamplingFilter* GetSampler() { return this->Sampler; }

  ///@{
  /// Progressive passes in still frames (default on): after the kept
  /// particles' passes, further passes up to RepeatLevel, sampled and
  /// drawn without being kept, until the noise left is at most NoiseTarget
  /// (8-bit levels of the 95th percentile of the covered pixels' standard
  /// error). In the GUI they come in steps by themselves; in a script a
  /// still Render() finishes the picture. Off: the kept passes alone (the
  /// first picture without waiting).
  void SetRefine(bool);
  vtkGetMacro(Refine, bool);
  void SetNoiseTarget(double);
  vtkGetMacro(NoiseTarget, double);
  /// On the CPU path, the parts of the picture already finished take no
  /// further passes (vtkPBVRParticleMapper::SetRefineByRegion; default on).
  vtkSetMacro(RefineByRegion, bool);
  vtkGetMacro(RefineByRegion, bool);
  /// The last frame's passes, the noise left in it (-1: not estimated) and
  /// whether it goes on refining.
  int GetDrawnPasses();
  double GetNoiseLeft();
  int GetRefining();
  /// The refinements started, and the still frames of the last one (its
  /// passes and noise left, frame after frame).
  int GetRefinementCount();
  vtkDoubleArray* GetRefinementHistory();
  ///@}

  ///@{
  /// A time series (vtkPBVRStepCache.h): each step's kept particles are
  /// kept, within TimeStepCacheBudget MiB (default 1024; 0 keeps none, the
  /// step used longest ago goes first), and a step shown again is drawn
  /// from them without reading or sampling its grid. Its progressive
  /// passes need the grid: a script's still frame with Refine on samples
  /// the step again (the finished picture), and in the GUI a step kept
  /// shows its kept passes at once and is sampled again, and refined, once
  /// the view has stayed on it for a moment. Anything but the time that
  /// changes the particles (an opacity edit, a setting, the data
  /// upstream) empties it; a colour-map edit does not.
  void SetTimeStepCacheBudget(double mib);
  double GetTimeStepCacheBudget();
  /// The steps kept now, their bytes, and whether the last step shown came from them.
  int GetCachedSteps();
  double GetCachedStepBytes();
  vtkGetMacro(StepFromCache, bool);
  /// How many times a step was shown from the kept steps.
  vtkGetMacro(KeptStepsShown, int);
  /// A time change marks this representation modified without emptying the
  /// steps kept; any other MarkModified empties them.
  void SetUpdateTime(double time) override;
  void MarkModified() override;
  ///@}

protected:
  vtkPBVRRepresentation();
  ~vtkPBVRRepresentation() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  bool AddToView(vtkView* view) override;
  bool RemoveFromView(vtkView* view) override;

private:
  vtkPBVRRepresentation(const vtkPBVRRepresentation&) = delete;
  void operator=(const vtkPBVRRepresentation&) = delete;

  /* Samples the grid input; false with a message when it cannot. */
  bool Sample(vtkDataObject* input);
  /* Sample's steps. */
  bool ChooseArray(const std::vector<vtkDataSet*>& grids, std::string& name, int& association);
  void WarnIfConstant(
    const std::vector<vtkDataSet*>& grids, const std::string& name, int association);
  bool ChooseOpacityArray(const std::vector<vtkDataSet*>& grids, const std::string& colorName);
  void SetUpSampler(const std::string& name, int association, bool separate);
  void ReadSampled(vtkDataObject* out);
  /* What the particles `shown` need before they are drawn: their bounds,
   * and with several ranks the choice of gathering or compositing. */
  void Prepare(vtkDataObject* shown);
  /* Before a still frame is drawn: samples again when the camera needs it
   * (true), and gives the mapper the new particles. Called at the start of
   * the renderer's frame (OnRenderStart). */
  bool FollowView();
  /* Shows the particles sampled during a frame (FollowView, a kept step sampled again). */
  void ShowSampledHere();
  /* Gives the mapper its input (inInfo: the render request's, or null). */
  void ChooseMapperInput(vtkInformation* inInfo);
  static void OnRenderStart(vtkObject*, unsigned long, void* self, void*);
  unsigned long RenderStartObserver = 0;
  unsigned long RenderEndObserver = 0;
  /* The progressive passes (vtkPBVRRepresentationRefine.cxx). */
  void SetUpRefinement();
  void StepRefinement(vtkPVRenderView* view);
  void StopRefinementTimer();
  static void OnRenderEnd(vtkObject*, unsigned long, void* self, void*);
  static void OnRefineTimer(vtkObject*, unsigned long, void* self, void* data);
  bool Refine = true;
  double NoiseTarget = 4.0;
  bool RefineByRegion = true;
  int RefineTimer = 0;
  unsigned long TimerObserver = 0;
  vtkObject* TimerInteractor = nullptr; /* the interactor observed (not owned) */
  vtkNew<vtkDoubleArray> RefinementHistory;
  /* The time series' steps (vtkPBVRRepresentationSteps.cxx). */
  bool TakeCachedStep();
  void KeepStep(vtkDataObject* sampled);
  vtkDataObject* StepInput();
  void SampleShownStep();
  /* The view's interactor where an event loop runs its timers (the GUI's); nullptr in scripts. */
  static vtkRenderWindowInteractor* GUIInteractor(vtkPVRenderView* view);
  std::unique_ptr<vtkPBVRStepCache> Steps;
  bool StepFromCache = false;   /* the particles are a kept step's: the input holds another step */
  int KeptStepsShown = 0;
  bool InTimeChange = false;    /* within SetUpdateTime */
  bool SampleStepOnTimer = false; /* the GUI's timer samples the kept step shown */
  /* The P a sampling would use now. */
  int WantedImageResolution() const;
  /* Whether the opacity function or the view's height moved past what was sampled. */
  bool SamplingIsStale() const;

  vtkPBVRParticleMapper* Mapper;
  vtkVolume* Volume;
  vtkPBVRSamplingFilter* Sampler;
  vtkPiecewiseFunction* ScalarOpacityFunction = nullptr;
  vtkSmartPointer<vtkDataObject> Particles;
  vtkSmartPointer<vtkPolyData> Gathered; /* every rank's particles, with several ranks */
  int ParallelRendering = 0;
  double GatherBudget = 1024.0;    /* MiB a rank */
  int LastParallelRendering = 0;
  std::string LastParallelReason;
  vtkPBVRParallelScene LastScene;  /* what the last choice weighed */
  vtkPBVRParallelRates MeasuredRates; /* this rank's last gather and still frames */
  double GatherSeconds = -1;       /* the last gather's, until its upload is measured */
  /* After a frame under MPI: the gather's cost with its upload, and the
   * frame's drawing time a particle, for the next choice. */
  void MeasureFrame();
  int FramesSinceChange = 0;       /* frames drawn since the last data change */
  double ParticleCount = 0;        /* every rank's, at the last data change */
  double DataBounds[6];
  bool SamplesGrid = false;       /* the input is a grid, not particles */
  int ImageResolution = 0;        /* 0: the view's height */
  int ViewHeight = 0;             /* the view's height at the last update */
  int SampledImageResolution = 0; /* P of the last sampling */
  int SampledRepeatLevel = 0;     /* R of the last sampling */
  double LastSamplingSeconds = 0.0;
  double LastConversionSeconds = 0.0;
  vtkMTimeType SampledOpacityTime = 0;
  double ResampleFactor = 2.0;
  bool SampleForView = true;
  double ViewMargin = 0.25;
  double ParticlePixels[2] = { 0.0, 0.0 };
  std::string LastSamplingReason;
  double SampledCellFraction = 1.0;
  bool UndeliveredParticles = false; /* the particles were made by FollowView or kept for the step, not delivered */
  std::unique_ptr<vtkPBVRViewSampling> View;
  int NumberOfSamplings = 0;
  bool WarnedNoArray = false;
  bool UseSeparateOpacityArray = false;
  std::string OpacityArrayName;
  int OpacityArrayAssociation = 0; /* vtkDataObject::FIELD_ASSOCIATION_POINTS */
  int OpacityComponent = 0;
  std::string WarnedNoOpacityArray; /* the opacity array last warned of as missing */
  std::string WarnedConstant; /* the constant array last warned about */
};

#endif
