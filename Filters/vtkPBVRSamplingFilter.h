/**
 * @class   vtkPBVRSamplingFilter
 * @brief   Grid -> opaque particles for particle-based volume rendering.
 *
 * ParaView offers it as the filter "PBVR Layered Sampling" (the proxy
 * PBVRLayeredSampling, named for its default method); the PBVR
 * representation runs one inside to sample a grid (with Exact).
 *
 * Turns the 3D cells of a grid (a vtkUnstructuredGrid, vtkImageData,
 * vtkRectilinearGrid or vtkStructuredGrid), or of every block of a tree
 * of them (each an independent sub-volume: a multiblock, nested or not, a
 * partitioned dataset or collection), into the particles of
 * particle-based volume rendering, with the sampling core of Filters/Core
 * (layered sampling of Sakamoto et al., the previous technique, Metropolis
 * placement and exact sampling). The particle density follows the opacity
 * transfer function, the unit distance and the particle size l = D / P (D
 * the diagonal of the input's bounds, P = ImageResolution); see the README.
 *
 * Cells: linear tetrahedra directly; every other 3D cell (hexahedra,
 * voxels, wedges, pyramids, prisms, quadratic and higher-order cells) is
 * split into linear tetrahedra by its own vtkCell::Triangulate (a quadratic
 * tet gives 8; structured data's hexahedra and voxels 5 each, alternating
 * as Tetrahedralize does, vtkPBVRKeptMesh.h); 0D, 1D and 2D cells are skipped with one warning that says
 * how many; blocks with no 3D cell (polydata, grids of such cells only)
 * are skipped with one warning that counts them. Point scalars are interpolated linearly in each tet; cell
 * scalars are constant per cell (each tet's four values equal). A vector
 * array is sampled by its magnitude, or by one component (VectorMode).
 *
 * Output: vtkPolyData (for a composite input, the same composite structure
 * of vtkPolyData) with float32 points sorted by ensemble pass, each
 * particle's float32 scalar under the sampled array's name (the active
 * scalars, which a renderer maps through its lookup table at draw time),
 * uint8 RGB Colors from the LookupTable (unless MapColors is off), optional
 * float32 Normals (-gradient), and field data recording how the particles
 * were made: every name, and what each holds, is in vtkPBVRParticleFields.h
 * (the pass offsets: the particles of pass r are [offsets[r], offsets[r+1])).
 * There are no vertex cells: 19 bytes per particle without normals, 31 with
 * (4 fewer without Colors). With several processes (Controller) each
 * particle also carries its pass (and level), as ParaView appends the
 * processes' outputs before rendering them.
 *
 * The work is split by idea: vtkPBVRKeptMesh (each block's mesh as the core
 * reads it, kept between executions; its structure kept through a time
 * series of a static mesh, vtkPBVRKeptMeshStructure.h), vtkPBVRScenePlan (what the whole
 * scene decides: l, u, ρ, pre-generation, colours, the budget's R and the
 * camera sizing), vtkPBVRParticleOutput (the core's particles as the output
 * and its field data); RequestData only runs them in order.
 */
#ifndef vtkPBVRSamplingFilter_h
#define vtkPBVRSamplingFilter_h

#include "PBVRFiltersModule.h"
#include "vtkDataObjectAlgorithm.h"

#include "pbvr_method.h" /* the sampling methods' one table */
#include "pbvr_sizing.h"

#include <memory>
#include <string>
#include <vector>

class vtkPiecewiseFunction;
class vtkScalarsToColors;
class vtkDataArray;
class vtkDataObjectTree;
class vtkDataSet;
class vtkPolyData;
class vtkMultiProcessController;
class vtkPBVRKeptMesh;
class vtkPBVRKeptMeshes;
struct vtkPBVRBlock;
struct vtkPBVRScenePlan;

class PBVRFILTERS_EXPORT vtkPBVRSamplingFilter : public vtkDataObjectAlgorithm
{
public:
  static vtkPBVRSamplingFilter* New();
  vtkTypeMacro(vtkPBVRSamplingFilter, vtkDataObjectAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The sampler, a pbvr_method of the one table (Filters/Core/pbvr_method.h)
  /// that ParaView offers (default PBVR_LAYERED: layered sampling with
  /// independent passes and a box that covers the data; PBVR_LAYERED_PAPER:
  /// the paper's, exactly). Others are clamped to the nearest offered.
  void SetSamplingMethod(int method);
  vtkGetMacro(SamplingMethod, int);
  /// Whether it is one of the two layered samplings.
  bool IsLayered() const
  {
    return this->SamplingMethod == PBVR_LAYERED || this->SamplingMethod == PBVR_LAYERED_PAPER;
  }
  ///@}

  ///@{
  /// Opacity transfer function; its range is the TF's scalar range. Unset:
  /// ParaView's default, a ramp from 0 to 1 over the array's range.
  void SetOpacityFunction(vtkPiecewiseFunction*);
  vtkGetObjectMacro(OpacityFunction, vtkPiecewiseFunction);
  ///@}

  ///@{
  /// Colour transfer function for the particles' Colors (white when unset).
  void SetLookupTable(vtkScalarsToColors*);
  vtkGetObjectMacro(LookupTable, vtkScalarsToColors);
  ///@}

  ///@{
  /// Length of ray whose opacity is the transfer function's α; 0 (default)
  /// means ParaView's default, D / cbrt(number of cells).
  vtkSetMacro(ScalarOpacityUnitDistance, double);
  vtkGetMacro(ScalarOpacityUnitDistance, double);
  ///@}

  ///@{
  /// P: the particle side is l = D / P (default 512). Limited to [1, 16384].
  vtkSetMacro(ImageResolution, int);
  vtkGetMacro(ImageResolution, int);
  ///@}

  ///@{
  /// R, the number of ensemble passes (default 144). Limited to [1, 65535].
  vtkSetMacro(RepeatLevel, int);
  vtkGetMacro(RepeatLevel, int);
  ///@}

  ///@{
  /// LAYERED and LAYERED_PAPER: cells with S_max - S_min below Delta (normalised scalar
  /// units) take single-point integration (default 1/1024).
  vtkSetClampMacro(Delta, double, 0.0, 1.0);
  vtkGetMacro(Delta, double);
  ///@}

  ///@{
  /// LAYERED and LAYERED_PAPER: N, the pre-generated particles (default 100000).
  vtkSetClampMacro(PregeneratedParticles, int, 1, 100000000);
  vtkGetMacro(PregeneratedParticles, int);
  ///@}

  ///@{
  /// The seed of every random draw (default 1).
  vtkSetMacro(Seed, int);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Uniform intervals of the density table (default 256).
  vtkSetClampMacro(DensityTableResolution, int, 1, 1000000);
  vtkGetMacro(DensityTableResolution, int);
  ///@}

  ///@{
  /// OpenMP threads; 0 (default) means all cores.
  vtkSetClampMacro(NumberOfThreads, int, 0, 4096);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// Whether to output float32 Normals, -gradient/|gradient| (default on).
  vtkSetMacro(ComputeNormals, bool);
  vtkGetMacro(ComputeNormals, bool);
  vtkBooleanMacro(ComputeNormals, bool);
  ///@}

  ///@{
  /// Which normals: FLAT, each particle its tet's -g/|g| (constant per
  /// cell); SMOOTH (default), -normalize(Σ λ_i G_i) with G the points'
  /// gradients (each the volume-weighted mean of its tets' gradients,
  /// computed once per kept mesh) and λ the particle's barycentric
  /// coordinates. Cell scalars have no point gradients: FLAT there.
  enum NormalsType
  {
    FLAT = 0,
    SMOOTH = 1
  };
  vtkSetClampMacro(Normals, int, FLAT, SMOOTH);
  vtkGetMacro(Normals, int);
  ///@}

  ///@{
  /// A memory guard: above this many particles in one block the filter
  /// fails with an error that gives the count, and makes no output
  /// (default 200,000,000, about 3 GB without normals).
  vtkSetMacro(MaximumNumberOfParticles, vtkIdType);
  vtkGetMacro(MaximumNumberOfParticles, vtkIdType);
  ///@}

  ///@{
  /// Whether to output uint8 "Colors" from the LookupTable (default on).
  /// Off: the particles carry only their scalar, coloured at draw time.
  vtkSetMacro(MapColors, bool);
  vtkGetMacro(MapColors, bool);
  vtkBooleanMacro(MapColors, bool);
  ///@}

  ///@{
  /// A particle budget for the whole scene (all blocks and processes); 0
  /// (default): none. When the expected count at RepeatLevel is above it,
  /// R is lowered to fit (at least 1) with a warning, and PBVRRepeatLevel
  /// records the R used; particles sized for a camera still over it at R = 1
  /// are made coarser, level by level (GetLastCoarsening). The expected count is EXACT's analytic one
  /// whatever the method, made by a counting pass without placing.
  vtkSetMacro(ParticleBudget, vtkIdType);
  vtkGetMacro(ParticleBudget, vtkIdType);
  /// Whether passes the budget leaves out are drawn by other means (the
  /// PBVR representation's progressive passes): a lower R is then logged,
  /// not warned of (particles made coarser are still warned of).
  vtkSetMacro(BudgetPassesDrawnElsewhere, bool);
  vtkGetMacro(BudgetPassesDrawnElsewhere, bool);
  ///@}

  ///@{
  /// For vector arrays: -1 (default) samples the magnitude, 0, 1, 2 ... a
  /// component (one past the array's components: the magnitude too, as
  /// ParaView numbers it).
  vtkSetClampMacro(VectorComponent, int, -1, VTK_INT_MAX);
  vtkGetMacro(VectorComponent, int);
  ///@}

  ///@{
  /// The colour array (optional): input array 1,
  /// SetInputArrayToProcess(1, 0, 0, association, name). Unset or empty
  /// (default), each particle carries its sampled value (input array 0)
  /// under that array's name. Set, the density still follows input array 0
  /// through the opacity function, and each particle carries this array's
  /// value interpolated at its position, under this array's name: the value
  /// the lookup table colours (colour by one array, opacity by another, as
  /// ParaView's Volume with a separate opacity array). ColorComponent is
  /// VectorComponent's for it (default -1: the magnitude).
  vtkSetClampMacro(ColorComponent, int, -1, VTK_INT_MAX);
  vtkGetMacro(ColorComponent, int);
  ///@}

  ///@{
  /// The processes that share the scene (default: the global controller,
  /// ParaView's MPI processes under pvbatch or pvserver). Each samples the
  /// pieces it holds; the bounds, cell count and array range that set l, u
  /// and the default ramp are reduced over all of them, so the particles do
  /// not depend on the partition. Every process must execute the filter.
  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  ///@{
  /// Sampling for a view (the PBVR representation sets these from its
  /// camera). n planes (a, b, c, d), inside where a x + b y + c z + d >= 0:
  /// a cell wholly outside one makes no particle, every other cell the
  /// particles it makes without them. n = 0 (default): every cell.
  void SetViewPlanes(int n, const double* planes);
  int GetNumberOfViewPlanes() const { return static_cast<int>(this->ViewPlanes.size() / 4); }
  /// Particles sized for a camera instead of l = D / ImageResolution: each
  /// cell's side is the l_j = D 2^(-j/2) nearest the size of a pixel at its
  /// centroid, max(pixel, perDepth (centroid - eye) . dir), and its density
  /// 2^j that of side D (pbvr_sizing in Filters/Core/pbvr_sizing.h). eye
  /// and the unit view direction dir; perDepth a pixel's size per unit of
  /// depth (2 tan(view angle / 2) / image height), 0 for a parallel camera;
  /// pixel the smallest size (parallel: every pixel's). The particles of a
  /// cell depend on its level alone. Output field data PBVRLevelSides (K
  /// sides, coarsest first) and PBVRPassOffsets of K R + 1 offsets (by level,
  /// then pass); with several processes each particle's level in PBVRLevel.
  void SetCameraSizing(const double eye[3], const double dir[3], double perDepth, double pixel);
  void ClearCameraSizing();
  bool GetUseCameraSizing() const { return this->UseCameraSizing; }
#ifndef __VTK_WRAP__
  /// The camera sizing set, as the core reads it (levels not fitted yet).
  const pbvr_sizing& GetCameraSizing() const { return this->CameraSizing; }
#endif
  /// How many levels (each 2^(1/2) in side) the ParticleBudget coarsened the
  /// last execution's camera-sized particles by, R being 1 already (0: none).
  int GetLastCoarsening() const;
  /// What the last execution decided for the scene (nullptr before the
  /// first): the bounds of the whole scene (every block and process) that l
  /// and the levels were set from, its sizing with the levels fitted and
  /// coarsened, among others.
#ifndef __VTK_WRAP__
  const vtkPBVRScenePlan* GetLastPlan() const { return this->Plan.get(); }
  ///@}

  /// Passes first .. first + count - 1 of the last execution's scene,
  /// sampled anew from its plan and kept meshes (the progressive passes of
  /// a picture: they are not kept): one vtkPolyData a block, as the
  /// output's blocks are (field data included), in a vtkMultiBlockDataSet,
  /// their passes numbered from 0. The same particles as passes first ..
  /// of an execution with a RepeatLevel above them; an empty multiblock
  /// where the scene has no cells. nullptr before an execution, for
  /// Layered (paper) (its passes share one set), or when sampling fails.
  /// Not collective. With a region (pbvr_view.h, not NULL) only the cells
  /// whose particles can reach its open tiles are sampled, where the cells'
  /// n are known from an earlier run of the plan (every cell otherwise).
  vtkSmartPointer<vtkDataObject> SamplePasses(
    int first, int count, const struct pbvr_screen_region* region = nullptr);

  /// Why no block has the array to sample, as a user reads it.
  std::string NoArrayMessage(const std::vector<vtkPBVRBlock>& blocks);
  /// A block's arrays: the sampled one and the colour array, if any.
  void ChooseArrays(vtkPBVRBlock& block);
  /// The array named by input-array information (GetInputArrayInformation);
  /// nullptr when none is named.
  static const char* ChosenArrayName(vtkInformation* chosen);
  /// Whether one of the grids has a point or cell array at all.
  static bool AnyArray(const std::vector<vtkDataSet*>& grids);
  /// The grids of an input this filter samples: the input itself, or its
  /// tree's leaves with a 3D cell (or none), never polydata.
  static std::vector<vtkDataSet*> SampledGrids(vtkDataObject* input);
#endif

  /// Includes the transfer functions, so editing them re-executes the filter.
  vtkMTimeType GetMTime() override;

protected:
  vtkPBVRSamplingFilter();
  ~vtkPBVRSamplingFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestDataObject(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkPBVRSamplingFilter(const vtkPBVRSamplingFilter&) = delete;
  void operator=(const vtkPBVRSamplingFilter&) = delete;

  /* The steps of RequestData. */
  bool CollectBlocks(vtkDataObject* input, vtkDataObject* output, std::vector<vtkPBVRBlock>& blocks);
  void CollectLeaves(vtkDataObjectTree* tree, vtkDataObjectTree* outTree, std::vector<vtkPBVRBlock>& blocks);
  bool CheckSettings();
  bool PlanScene(std::vector<vtkPBVRBlock>& blocks);
  bool SampleBlocks(std::vector<vtkPBVRBlock>& blocks);
  int SampleBlock(vtkPBVRBlock& block, size_t index, double progressStart, double progressEnd);
  /* The block's kept mesh (converted the first time this execution asks);
   * nullptr, with an error when `report`, when it cannot be sampled. */
  vtkPBVRKeptMesh* BlockMesh(vtkPBVRBlock& block, size_t index, bool report);
  /* EXACT's expected count per pass over every block and process (one
   * all-reduce that every process makes). */
  double CountPerPass(std::vector<vtkPBVRBlock>& blocks);
  double BlockCountPerPass(vtkPBVRKeptMesh* mesh);
  /* The core's settings for this execution's method and R. */
  struct pbvr_params CoreParams(int method, int repeatLevel) const;
  /* The kept mesh's point gradients where the normals are smooth, else nullptr. */
  const float* PointGradientsOf(vtkPBVRKeptMesh* mesh) const;

  std::unique_ptr<vtkPBVRKeptMeshes> Meshes; /* per block, kept for the next execution */
  std::unique_ptr<vtkPBVRScenePlan> Plan;    /* the last execution's */

  int SamplingMethod = PBVR_LAYERED;
  vtkPiecewiseFunction* OpacityFunction = nullptr;
  vtkScalarsToColors* LookupTable = nullptr;
  vtkMultiProcessController* Controller = nullptr;
  double ScalarOpacityUnitDistance = 0.0;
  int ImageResolution = 512;
  int RepeatLevel = 144;
  double Delta = 1.0 / 1024.0;
  int PregeneratedParticles = 100000;
  int Seed = 1;
  int DensityTableResolution = 256;
  int NumberOfThreads = 0;
  bool ComputeNormals = true;
  int Normals = SMOOTH;
  vtkIdType MaximumNumberOfParticles = 200000000;
  int VectorComponent = -1;
  int ColorComponent = -1;
  bool MapColors = true;
  vtkIdType ParticleBudget = 0;
  bool BudgetPassesDrawnElsewhere = false;
  int LastWarned[2] = { 0, 0 };    /* the budget's (R, coarsening) last warned of: once per change */
  std::vector<double> ViewPlanes; /* 4 a plane */
  bool UseCameraSizing = false;
  pbvr_sizing CameraSizing{}; /* eye, dir, per depth, pixel (levels fitted by the plan) */
};

#endif
