/**
 * @class   vtkPBVRParticleMapper
 * @brief   Renders PBVR particles with repeat-level ensemble averaging.
 *
 * Input: the vtkPolyData made by vtkPBVRSamplingFilter (or a composite
 * dataset of them, as ParaView delivers it): float points sorted by ensemble
 * pass, their scalar (coloured through LookupTable) or uint8 RGB "Colors",
 * optional "Normals", and the field data
 * PBVRParticleSide (l) and PBVRPassOffsets (R + 1 offsets).
 *
 * The mapper is a volume mapper: a vtkVolume renders after all opaque (and
 * translucent) geometry of the renderer, so the particles are depth-tested
 * against every opaque surface of the scene. For each pass r < R it draws the
 * particles of pass r as opaque squares of object-space side l, depth-tested
 * against the scene's depth and each other, into a float image; a square
 * whose projected side s (in pixels) is not an integer gets the side
 * floor(s) or floor(s) + 1 at random (a hash of the particle's position and
 * Seed, so the image does not depend on the particles' order), with
 * the probability that makes its expected area exactly s² pixels. Colours
 * are Lambert-shaded (two-sided, headlight) with the particles' normals when
 * they have them and Shading is on. The pass images are summed in 32-bit
 * float together with the number of passes that hit each pixel, and the mean
 * of the R passes, with the scene behind where a pass hit no particle, is
 * blended into the frame once:
 *
 *   frame = (Σ_r colour_r + (R - hits) · scene) / R.
 *
 * Depth and alpha: where at least one pass hit, the mean depth of the hits
 * is written (with the depth test LESS: a nearer scene depth stays) and
 * alpha is set to 1; elsewhere the frame's depth and alpha are the scene's.
 * Depth compositing of several processes' images (ParaView's IceT) then
 * keeps the particles as it keeps opaque geometry.
 *
 * RepeatLevel (0, the default, means the particles' R) caps the passes;
 * while the render window asks for an interactive frame rate
 * (DesiredUpdateRate >= 1, as VTK's interactor and ParaView set during
 * camera motion) InteractiveRepeatLevel passes are drawn (0: R / 16, at
 * least one).
 *
 * Two paths make the pass images, with the same picture: OpenGL (GL points
 * per pass into float textures, summed on the GPU) and the CPU (pbvr_splat:
 * the passes projected, rounded with the same hash, depth-tested against
 * each other and the scene's depth, which is read back once per frame,
 * shaded and summed by OpenMP threads, identical for any thread count; the
 * sums are uploaded once). Both then blend the mean into the frame and
 * write its depth in the same way. RenderPath chooses: AUTOMATIC (the
 * default) takes the environment variable PBVR_RENDER_PATH (auto, gl or
 * cpu) when it is set, otherwise the CPU under a software OpenGL (Mesa's
 * llvmpipe, softpipe, swrast) and OpenGL on a GPU. LastRenderPath says
 * which path drew the last frame; the choice and its reason are logged once
 * at TRACE verbosity.
 *
 * Several ranks (SetController with more than one process): every frame
 * is collective, every rank draws it. Each pixel is shown by one rank, the
 * one whose own scene is nearest there (the lowest on a tie); the others
 * draw no particles there, so the depth compositing of the ranks' images
 * keeps the particles' mean over the scene that is really behind them,
 * ties included. Where every rank holds every particle (gathered), each
 * draws them all against its own scene. With CompositePasses each rank
 * holds only its own: it draws their passes on the CPU against the
 * nearest scene of all ranks, the ranks composite each pass by depth
 * (vtkPBVRPassCompositor: only the pixels a pass hit travel) and the
 * composited passes are averaged once, the frame of all the particles on
 * one rank. ParticleBounds must then be every rank's particles' bounds (the
 * renderer culls by them, and every rank must draw).
 *
 * Selection (vtkHardwareSelector): every particle of the rendered passes is
 * drawn once, opaque, with the selector's colours (prop, composite block,
 * process, and particle index for point and cell id passes), no averaging,
 * always through OpenGL.
 */
#ifndef vtkPBVRParticleMapper_h
#define vtkPBVRParticleMapper_h

#include "PBVRRenderingModule.h"
#include "vtkAbstractVolumeMapper.h"

#include "vtkSmartPointer.h"

#include <algorithm>
#include <functional>
#include <memory>
#include <vector>

class vtkMultiProcessController;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkScalarsToColors;
class vtkTextureObject;
struct vtkPBVRParticleFrame;
struct vtkPBVRParticleInput;

class PBVRRENDERING_EXPORT vtkPBVRParticleMapper : public vtkAbstractVolumeMapper
{
public:
  static vtkPBVRParticleMapper* New();
  vtkTypeMacro(vtkPBVRParticleMapper, vtkAbstractVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Passes drawn in a still frame, at most the particles' R; 0 (default): R.
  vtkSetClampMacro(RepeatLevel, int, 0, 65535);
  vtkGetMacro(RepeatLevel, int);
  ///@}

  ///@{
  /// Passes drawn while the camera moves; 0 (default): R / 16, at least 1.
  vtkSetClampMacro(InteractiveRepeatLevel, int, 0, 65535);
  vtkGetMacro(InteractiveRepeatLevel, int);
  ///@}

  ///@{
  /// Lambert shading with the particles' normals (default on; off, or
  /// without normals, the colours are drawn as they are).
  vtkSetMacro(Shading, bool);
  vtkGetMacro(Shading, bool);
  vtkBooleanMacro(Shading, bool);
  ///@}

  ///@{
  /// Lambert coefficients: colour · (Ambient + Diffuse · |N · L|), L towards
  /// the camera (a headlight). Defaults 0.3 and 0.7.
  vtkSetClampMacro(Ambient, double, 0.0, 1.0);
  vtkGetMacro(Ambient, double);
  vtkSetClampMacro(Diffuse, double, 0.0, 1.0);
  vtkGetMacro(Diffuse, double);
  ///@}

  /// Which path makes the pass images.
  enum RenderPaths
  {
    AUTOMATIC = 0, ///< PBVR_RENDER_PATH, else CPU under software OpenGL, else OPENGL
    OPENGL = 1,
    CPU = 2
  };
  ///@{
  /// The path (default AUTOMATIC).
  vtkSetClampMacro(RenderPath, int, AUTOMATIC, CPU);
  vtkGetMacro(RenderPath, int);
  ///@}
  /// The path that drew the last frame (OPENGL or CPU; AUTOMATIC before any).
  vtkGetMacro(LastRenderPath, int);
  /// The path RenderPath chose for the last frame (OPENGL or CPU; AUTOMATIC
  /// before any), also where compositing drew on the CPU instead.
  vtkGetMacro(ChosenRenderPath, int);
  /// "OpenGL", "CPU" (or "none" before any frame) for LastRenderPath.
  const char* GetLastRenderPathName() const;

  ///@{
  /// Threads of the CPU path (0, the default: OpenMP's number).
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Seed of the stochastic rounding of the particles' projected sides.
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Colour through a lookup table at draw time: the particles' scalars (the
  /// point array ColorArrayName, or the active scalars when it is unset; one
  /// component) are mapped through LookupTable, sampled into a texture that
  /// is remade only when the table changes, so a colour-map edit redraws
  /// without uploading the particles again. Without a table, or without the
  /// array, the uint8 "Colors" are drawn (white without them).
  void SetLookupTable(vtkScalarsToColors*);
  vtkGetObjectMacro(LookupTable, vtkScalarsToColors);
  vtkSetStringMacro(ColorArrayName);
  vtkGetStringMacro(ColorArrayName);
  ///@}

  /// Passes drawn in the last frame, particles drawn, and its wall time in
  /// seconds (measured after a glFinish, so the GPU work is included).
  vtkGetMacro(LastPassCount, int);
  vtkGetMacro(LastParticleCount, vtkIdType);
  vtkGetMacro(LastRenderSeconds, double);
  /// The part of the last frame's time spent reading new particles (and,
  /// on the OpenGL path, uploading them; 0 when they were current).
  vtkGetMacro(LastUploadSeconds, double);

  ///@{
  /// The ranks that draw the frame together (null or one process: this
  /// one alone); with CompositePasses each holds only its own particles.
  void SetController(vtkMultiProcessController* c);
  vtkSetMacro(CompositePasses, bool);
  vtkGetMacro(CompositePasses, bool);
  ///@}
  /// The bounds of every rank's particles, when they are known before the
  /// particles reach the mapper (GetBounds returns them; uninitialised,
  /// the default: the input's): a camera reset before the first frame then
  /// frames them, and every rank culls alike.
  vtkSetVector6Macro(ParticleBounds, double);
  /// The bounds of particles (a vtkPolyData or a composite of them) from
  /// their points' value ranges; uninitialised without particles.
  static void ComputeParticleBounds(vtkDataObject* particles, double bounds[6]);
  /// The last frame drawn on the CPU: the most bytes its compositing held
  /// at once on any rank beside the particles and the sums (0 without
  /// compositing), and the most particles any rank held to draw it and
  /// all ranks together (this rank's without compositing).
  vtkGetMacro(LastCompositeBytes, vtkIdType);
  vtkGetMacro(MostHeldParticles, vtkIdType);
  vtkGetMacro(TotalHeldParticles, vtkIdType);
  /// The particles this rank holds (read from its input).
  vtkIdType GetHeldParticleCount() const;

  ///@{
  /// Progressive passes (both paths, and under several ranks, composited
  /// or gathered): in a still frame,
  /// after the input's R passes, passes R, R + 1, ... made by the pass
  /// source (first, count: a data object like the input holding passes
  /// first .. first + count - 1, numbered from 0; nullptr when it cannot;
  /// under several ranks every rank calls it for every chunk) are added
  /// to the frame's sums (the CPU's exact ones, the GPU's float ones),
  /// chunk by chunk, and not kept,
  /// until the noise left (NoisePercentile of the covered pixels' standard
  /// error of the mean, in 8-bit levels) is at most NoiseTarget after at
  /// least MinimumRefinedPasses passes, or MaximumPasses passes are drawn.
  /// RefinementSeconds > 0: a frame adds passes for at most that long and
  /// the next still frame of the same view goes on from its sums (the GUI's
  /// steps); 0 (default): the frame is finished before Render returns.
  /// Anything that changes the picture (the camera, the input, the
  /// table, the scene, a setting) starts again from the input's passes;
  /// interactive frames draw the input's passes as before. The frame of R
  /// passes so made is bit for bit the frame of the same R passes given at
  /// once on the same path, and under several ranks the 1-rank frame.
  /// MaximumPasses 0 (default): no progressive passes; the
  /// environment variable PBVR_PROGRESSIVE=off turns them off too.
  /// On the CPU path with RefineByRegion (default on), once
  /// MinimumRefinedPasses passes are drawn, the frame is cut into tiles of
  /// RegionTile(width, height) pixels (a 32nd of the shorter side, 4 to
  /// 16 pixels), and a tile whose 3 x 3 tiles around it hold no
  /// covered pixel with a standard error above NoiseTarget takes no further
  /// passes: each pixel's sums are then those of its own passes, and the
  /// source is given the region (the tiles still open, the view) to sample
  /// only the cells whose particles can reach it (nullptr: every cell).
  using PassSource = std::function<vtkSmartPointer<vtkDataObject>(
    int first, int count, const struct pbvr_screen_region* region)>;
  void SetPassSource(PassSource source);
  /// The particles whose passes the source goes on with: a frame refines
  /// only when its input holds them (the same leaves). ParaView's animation
  /// cache can hand the mapper an earlier time step's particles, whose
  /// further passes the source does not make: those frames draw their own
  /// passes alone. nullptr (default): any input.
  void SetRefinedParticles(vtkDataObject* particles);
  vtkSetClampMacro(MaximumPasses, int, 0, 65536);
  vtkGetMacro(MaximumPasses, int);
  vtkSetClampMacro(NoiseTarget, double, 0.0, 255.0);
  vtkGetMacro(NoiseTarget, double);
  vtkSetClampMacro(NoisePercentile, double, 0.0, 1.0);
  vtkGetMacro(NoisePercentile, double);
  vtkSetMacro(RefineByRegion, bool);
  vtkGetMacro(RefineByRegion, bool);
  static int RegionTile(int width, int height)
  {
    return std::max(4, std::min(16, std::min(width, height) / 32));
  }
  vtkSetClampMacro(RefinementSeconds, double, 0.0, 1e6);
  vtkGetMacro(RefinementSeconds, double);
  /// The noise left in the last frame (8-bit levels; -1 below 2 passes).
  vtkGetMacro(LastNoise, double);
  /// Whether the last still frame is not finished: a next still frame of
  /// the same view adds passes to it.
  bool GetRefining() const;
  /// The refinements started (each a still frame drawn anew), and the
  /// frames of the last one: passes, noise left, for each frame in turn.
  int GetRefinementCount() const;
  const std::vector<double>& GetRefinementHistory() const;
  static constexpr int MinimumRefinedPasses = 16;
  ///@}

  /// The particles (vtkPolyData or a composite dataset of them).
  void SetInputData(vtkDataObject* particles) { this->SetInputDataInternal(0, particles); }

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;
  double* GetBounds() override;
  using vtkAbstractVolumeMapper::GetBounds;

protected:
  vtkPBVRParticleMapper();
  ~vtkPBVRParticleMapper() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  int RepeatLevel = 0;
  int InteractiveRepeatLevel = 0;
  bool Shading = true;
  double Ambient = 0.3;
  double Diffuse = 0.7;
  int Seed = 0;
  int RenderPath = AUTOMATIC;
  int LastRenderPath = AUTOMATIC;
  int ChosenRenderPath = AUTOMATIC;
  int NumberOfThreads = 0;
  vtkScalarsToColors* LookupTable = nullptr;
  char* ColorArrayName = nullptr;
  int LastPassCount = 0;
  vtkIdType LastParticleCount = 0;
  double LastRenderSeconds = 0.0;
  double LastUploadSeconds = 0.0;
  bool CompositePasses = false;
  double ParticleBounds[6] = { 1.0, -1.0, 1.0, -1.0, 1.0, -1.0 };
  vtkIdType LastCompositeBytes = 0;
  vtkIdType MostHeldParticles = 0, TotalHeldParticles = 0;
  int MaximumPasses = 0;
  double NoiseTarget = 1.0;
  double NoisePercentile = 0.95;
  double RefinementSeconds = 0.0;
  bool RefineByRegion = true;
  double LastNoise = -1.0;
  /* Particles a progressive chunk holds (its passes: this over a pass's);
   * at least ChunkPassesAtLeast passes where that holds at most
   * PassChunkParticlesAtMost (each chunk visits every cell once: a few
   * passes a chunk keep that visit a small part of it). */
  static constexpr double PassChunkParticles = 8.0e6;
  static constexpr int ChunkPassesAtLeast = 4;
  static constexpr double PassChunkParticlesAtMost = 16.0e6;

private:
  vtkPBVRParticleMapper(const vtkPBVRParticleMapper&) = delete;
  void operator=(const vtkPBVRParticleMapper&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Impl;
  using Frame = vtkPBVRParticleFrame; // the view of one frame

  // A frame's steps, in Render's order (vtkPBVRParticleMapper.cxx).
  bool ReadInput(vtkDataObject* input, bool* changed);
  bool ChoosePasses(vtkOpenGLRenderWindow* win, bool selecting, const Frame& f, int* passes);
  bool AgreeWithRanks(const Frame& f, int* R, bool* interactive);
  void SetUpView(vtkRenderer* ren, vtkVolume* vol, Frame& f);
  int ChoosePath();
  int PathOfFrame(bool selecting);
  bool UploadForPath(int path, bool* uploaded);
  bool DrawPasses(vtkOpenGLRenderWindow* win, const Frame& f, int passes, int path);
  bool UpdateLookupTable();
  // The CPU path (vtkPBVRParticleMapperCPU.cxx).
  bool DrawPassesCPU(vtkOpenGLRenderWindow* win, const Frame& f, int passes);
  struct pbvr_splat_view SplatViewOf(vtkOpenGLRenderWindow* win, const Frame& f, bool* useLut);
  // The progressive passes (vtkPBVRParticleMapperRefine.cxx).
  bool RefinesFrame(vtkDataObject* input, int path, int passes);
  int ChunkPasses() const;
  void PaceChunks(int passes, double seconds);
  bool DrawRefined(
    vtkOpenGLRenderWindow* win, const Frame& f, vtkDataObject* input, int path, int* passes);
  void StartRefinement(vtkOpenGLRenderWindow* win, size_t pixels);
  int64_t DrawKeptPasses(
    vtkOpenGLRenderWindow* win, const Frame& f, const std::vector<double>& key, int kept);
  int64_t AddPasses(vtkOpenGLRenderWindow* win, const Frame& f, vtkPBVRParticleInput& in, int n);
  int64_t AddSourcePasses(vtkOpenGLRenderWindow* win, const Frame& f, int n);
  void FinishRefinedFrame(vtkOpenGLRenderWindow* win, const Frame& f);
  void ReadSceneGrey(vtkOpenGLRenderWindow* win, const Frame& f);
  std::vector<double> RefinementKey(const Frame& f, vtkDataObject* input, int path);
  void UpdateNoise(vtkOpenGLRenderWindow* win, const Frame& f);
  void NarrowRegion(const Frame& f, const unsigned char* shown);
  void CountRegionPasses(int n, int64_t drawn);
  void ScaleStoppedPixels(size_t pixels);
  double AllRanks(double value, int op) const;
  double FrameParticles(int64_t mine) const;
  // The OpenGL path and selection (vtkPBVRParticleMapperGL.cxx).
  bool UpdateLookupTexture(vtkOpenGLRenderWindow* win);
  bool BindLookupTexture(vtkOpenGLRenderWindow* win, vtkShaderProgram* prog, bool withRange);
  vtkShaderProgram* ReadyParticleProgram(vtkOpenGLRenderWindow* win, const Frame& f);
  void Select(vtkRenderer* ren, vtkOpenGLRenderWindow* win, const Frame& f, int passes);
  bool DrawPassesGL(vtkOpenGLRenderWindow* win, const Frame& f, int passes);
  void ClearSumsGL(vtkOpenGLRenderWindow* win);
  vtkIdType AddPassesGL(
    vtkOpenGLRenderWindow* win, const Frame& f, const vtkPBVRParticleInput& in, int passes);
  void ReadExactSumsGL(vtkOpenGLRenderWindow* win, const Frame& f, uint64_t* exact);
  void SizePassImages(vtkOpenGLRenderWindow* win, int w, int h);
  vtkTextureObject* SceneDepthTexture(vtkOpenGLRenderWindow* win, const Frame& f, int origin[2]);
  vtkIdType DrawPassGL(vtkOpenGLRenderWindow* win, vtkShaderProgram* prog, const Frame& f,
    const vtkPBVRParticleInput& in, int r, vtkTextureObject* sceneDepth, const int origin[2],
    bool useLut);
  void AccumulatePassGL(vtkOpenGLRenderWindow* win, int slot);
  // The scene's depth, the sums and the blend (vtkPBVRParticleMapperFrame.cxx).
  bool ReadSceneDepth(vtkOpenGLRenderWindow* win, const Frame& f, bool toHost);
  bool SceneDepthOnHost(vtkOpenGLRenderWindow* win, const Frame& f);
  void KeepShownPixelsGL(vtkOpenGLRenderWindow* win, const Frame& f,
    std::vector<float>* wholeSum = nullptr, std::vector<float>* wholeDepthSum = nullptr);
  void UploadSums(vtkOpenGLRenderWindow* win, int w, int h);
  void Resolve(vtkOpenGLRenderWindow* win, const Frame& f, int passes);
};

#endif
