#include "vtkPBVRLayeredSamplingFilter.h"

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTree.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationDoubleVectorKey.h"
#include "vtkInformationInformationVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkCommunicator.h"
#include "vtkCompositeDataSet.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"
#include "vtkUnstructuredGrid.h"

extern "C"
{
#include "pbvr_colors.h"
#include "pbvr_error.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"
}

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPBVRLayeredSamplingFilter);
vtkCxxSetObjectMacro(vtkPBVRLayeredSamplingFilter, OpacityFunction, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkPBVRLayeredSamplingFilter, LookupTable, vtkScalarsToColors);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* const MethodNames[] = { "Layered", "Exact", "Previous", "Metropolis",
  "Layered (paper)" };
const pbvr_method CoreMethods[] = { PBVR_LAYERED, PBVR_EXACT, PBVR_PREVIOUS, PBVR_METROPOLIS,
  PBVR_LAYERED };
constexpr int ColorTableSize = 4096;

}

/* One block, as the core reads it, with its index (pbvr_mesh.h). Arrays are
 * borrowed from VTK where their layout allows it (and held, so they stay
 * valid), else converted into the vectors here. Kept between executions:
 * what it was made from is remembered, and a re-execution on the same grid
 * and array (a transfer-function edit) reuses it. */
struct vtkPBVRLayeredSamplingFilter::CoreMesh
{
  pbvr_mesh Mesh{};
  pbvr_mesh_index Index{};
  std::vector<double> Points, Scalars;
  std::vector<int64_t> Tets;
  vtkSmartPointer<vtkDataArray> Borrowed[3]; /* points, scalars, connectivity */
  vtkIdType Skipped = 0;                     /* 0D, 1D and 2D cells */
  /* What it was made from. */
  const void* Grid = nullptr;
  const void* Array = nullptr;
  vtkMTimeType GridTime = 0, ArrayTime = 0;
  int Component = 0;
  bool CellScalars = false;
  CoreMesh() = default;
  CoreMesh(const CoreMesh&) = delete;
  CoreMesh& operator=(const CoreMesh&) = delete;
  ~CoreMesh() { pbvr_mesh_index_free(&this->Index); }
};

struct vtkPBVRLayeredSamplingFilter::Context
{
  pbvr_density_table Table{};
  pbvr_pregen Pregen{};
  double ParticleSide = 0.0, UnitDistance = 0.0;
  bool Distributed = false; // several processes share the scene
  std::vector<unsigned char> Colors; /* ColorTableSize RGB entries */
  double ColorRange[2] = { 0.0, 1.0 };
  vtkIdType Skipped = 0;
  int RepeatLevel = 0;       /* R used: RepeatLevel, or lower to fit ParticleBudget */
  std::vector<int> Reused;   /* per block: -1 not converted yet, else whether the kept mesh served */
  std::string ArrayName;     /* the sampled array's, for the particles' scalar */
  bool Sized = false;        /* particles sized for a camera (Sizing) */
  pbvr_sizing Sizing{};
  int Levels() const { return this->Sized ? this->Sizing.level_max - this->Sizing.level_min + 1 : 1; }
  ~Context()
  {
    pbvr_density_free(&this->Table);
    pbvr_pregen_free(&this->Pregen);
  }
};

vtkPBVRLayeredSamplingFilter::vtkPBVRLayeredSamplingFilter()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkPBVRLayeredSamplingFilter::~vtkPBVRLayeredSamplingFilter()
{
  this->SetOpacityFunction(nullptr);
  this->SetLookupTable(nullptr);
  this->SetController(nullptr);
}

vtkCxxSetObjectMacro(vtkPBVRLayeredSamplingFilter, Controller, vtkMultiProcessController);

void vtkPBVRLayeredSamplingFilter::SetViewPlanes(int n, const double* planes)
{
  std::vector<double> v(planes, planes + 4 * std::max(0, n));
  if (v != this->ViewPlanes)
  {
    this->ViewPlanes.swap(v);
    this->Modified();
  }
}

void vtkPBVRLayeredSamplingFilter::SetCameraSizing(
  const double eye[3], const double dir[3], double perDepth, double pixel)
{
  const double v[8] = { eye[0], eye[1], eye[2], dir[0], dir[1], dir[2], perDepth, pixel };
  if (!this->UseCameraSizing || !std::equal(v, v + 8, this->Sizing))
  {
    std::copy(v, v + 8, this->Sizing);
    this->UseCameraSizing = true;
    this->Modified();
  }
}

void vtkPBVRLayeredSamplingFilter::ClearCameraSizing()
{
  if (this->UseCameraSizing)
  {
    this->UseCameraSizing = false;
    this->Modified();
  }
}

void vtkPBVRLayeredSamplingFilter::ViewParams(pbvr_params& p, const Context& ctx) const
{
  p.view_planes = this->ViewPlanes.empty() ? nullptr : this->ViewPlanes.data();
  p.view_plane_count = this->GetNumberOfViewPlanes();
  p.sizing = ctx.Sized ? &ctx.Sizing : nullptr;
}

vtkMTimeType vtkPBVRLayeredSamplingFilter::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->OpacityFunction)
    t = std::max(t, this->OpacityFunction->GetMTime());
  if (this->LookupTable)
    t = std::max(t, this->LookupTable->GetMTime());
  return t;
}

int vtkPBVRLayeredSamplingFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObjectTree");
  return 1;
}

int vtkPBVRLayeredSamplingFilter::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject"); /* vtkPolyData, or a tree of them */
  return 1;
}

int vtkPBVRLayeredSamplingFilter::RequestDataObject(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkDataObject* output = vtkDataObject::GetData(outInfo);
  if (auto tree = vtkDataObjectTree::SafeDownCast(input))
  {
    if (!output || !output->IsA(tree->GetClassName()))
    {
      vtkSmartPointer<vtkDataObject> made = vtk::TakeSmartPointer(tree->NewInstance());
      outInfo->Set(vtkDataObject::DATA_OBJECT(), made);
    }
    return 1;
  }
  if (!vtkPolyData::SafeDownCast(output))
  {
    vtkNew<vtkPolyData> made;
    outInfo->Set(vtkDataObject::DATA_OBJECT(), made);
  }
  return 1;
}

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

int ReportProgress(void* user, double fraction)
{
  auto* self = static_cast<std::pair<vtkAlgorithm*, double[2]>*>(user);
  self->first->UpdateProgress(self->second[0] + fraction * (self->second[1] - self->second[0]));
  return self->first->GetAbortExecute();
}

/* Tells a finished array its value ranges the way vtkDataArray caches them
 * (per component, finite or not, and of the tuples' lengths if it has
 * several components): GetRange and ParaView's data information then read
 * them instead of scanning the array. Any later change of the array drops
 * them (vtkDataArray::Modified). */
void SetKnownRanges(vtkDataArray* a, const double* range, const double* norm)
{
  vtkInformation* info = a->GetInformation();
  const int nc = a->GetNumberOfComponents();
  for (vtkInformationInformationVectorKey* key :
    { vtkAbstractArray::PER_COMPONENT(), vtkAbstractArray::PER_FINITE_COMPONENT() })
  {
    vtkNew<vtkInformationVector> perComponent;
    perComponent->SetNumberOfInformationObjects(nc);
    for (int c = 0; c < nc; ++c)
      perComponent->GetInformationObject(c)->Set(vtkDataArray::COMPONENT_RANGE(), range + 2 * c, 2);
    info->Set(key, perComponent);
  }
  if (norm && nc > 1)
  {
    info->Set(vtkDataArray::L2_NORM_RANGE(), norm, 2);
    info->Set(vtkDataArray::L2_NORM_FINITE_RANGE(), norm, 2);
  }
}

/* The scalar to sample at each point (or cell) of `array`. */
bool ScalarValues(vtkDataArray* array, int component, std::vector<double>& out)
{
  const vtkIdType n = array->GetNumberOfTuples();
  const int nc = array->GetNumberOfComponents();
  out.resize(static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    if (nc == 1)
      out[i] = array->GetComponent(i, 0);
    else if (component >= 0 && component < nc)
      out[i] = array->GetComponent(i, component);
    else
    {
      double m = 0.0;
      for (int c = 0; c < nc; ++c)
      {
        double v = array->GetComponent(i, c);
        m += v * v;
      }
      out[i] = std::sqrt(m);
    }
  }
  return true;
}

/* Whether every cell is a linear tet: then the connectivity is the core's
 * tet list as it stands. */
bool AllTets(vtkUnstructuredGrid* grid)
{
  vtkUnsignedCharArray* types = grid->GetCellTypesArray();
  if (!types)
    return false;
  const unsigned char* t = types->GetPointer(0);
  const vtkIdType n = types->GetNumberOfTuples();
  for (vtkIdType i = 0; i < n; ++i)
    if (t[i] != VTK_TETRA)
      return false;
  return true;
}

/* The block's cells as linear tets (point ids), 0D/1D/2D cells counted;
 * `source` (if not null) gets the input cell of each tet, for cell data. */
bool LinearTets(vtkUnstructuredGrid* grid, std::vector<int64_t>& tets, std::vector<vtkIdType>* source,
  vtkIdType& skipped)
{
  const vtkIdType ncells = grid->GetNumberOfCells();
  if (AllTets(grid))
  {
    vtkDataArray* conn = grid->GetCells()->GetConnectivityArray();
    tets.resize(4 * static_cast<size_t>(ncells));
    if (auto c64 = vtkTypeInt64Array::SafeDownCast(conn))
      std::copy(c64->GetPointer(0), c64->GetPointer(0) + tets.size(), tets.begin());
    else
      for (size_t i = 0; i < tets.size(); ++i)
        tets[i] = static_cast<int64_t>(conn->GetComponent(static_cast<vtkIdType>(i), 0));
    if (source)
    {
      source->resize(static_cast<size_t>(ncells));
      for (vtkIdType c = 0; c < ncells; ++c)
        (*source)[c] = c;
    }
    return true;
  }
  tets.reserve(4 * static_cast<size_t>(ncells));
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids;
  vtkNew<vtkPoints> pts;
  for (vtkIdType c = 0; c < ncells; ++c)
  {
    int type = grid->GetCellType(c);
    if (type == VTK_TETRA)
    {
      vtkIdType n;
      const vtkIdType* p;
      grid->GetCellPoints(c, n, p);
      for (int k = 0; k < 4; ++k)
        tets.push_back(p[k]);
      if (source)
        source->push_back(c);
      continue;
    }
    if (type == VTK_EMPTY_CELL)
      continue;
    vtkIdType n;
    const vtkIdType* p;
    grid->GetCellPoints(c, n, p);
    if (std::any_of(p, p + n, [grid](vtkIdType id) { return id < 0 || id >= grid->GetNumberOfPoints(); }))
      return false; /* VTK's cell would read past the points */
    grid->GetCell(c, cell);
    if (cell->GetCellDimension() != 3)
    {
      ++skipped;
      continue;
    }
    cell->Triangulate(0, ids, pts);
    for (vtkIdType k = 0; k + 3 < ids->GetNumberOfIds(); k += 4)
    {
      for (int j = 0; j < 4; ++j)
        tets.push_back(ids->GetId(k + j));
      if (source)
        source->push_back(c);
    }
  }
  return true;
}
}

/* The block's mesh as the core reads it: the one kept from the last
 * execution when it was made from this grid and array, unchanged since. */
vtkPBVRLayeredSamplingFilter::CoreMesh* vtkPBVRLayeredSamplingFilter::MeshFor(size_t block,
  const std::string& where, vtkUnstructuredGrid* input, vtkDataArray* array, bool cellScalars,
  bool& reused)
{
  if (this->Meshes.size() <= block)
    this->Meshes.resize(block + 1);
  std::unique_ptr<CoreMesh>& slot = this->Meshes[block];
  const int component = array->GetNumberOfComponents() == 1 ? 0 : this->VectorComponent;
  /* What the conversion reads: the points, the cells and their types (the
   * grid's own MTime moves on without them changing, under ParaView). */
  vtkMTimeType gridTime = input->GetPoints() ? input->GetPoints()->GetMTime() : 0;
  gridTime = std::max(gridTime, input->GetPoints() ? input->GetPoints()->GetData()->GetMTime() : 0);
  gridTime = std::max(gridTime, input->GetCells() ? input->GetCells()->GetMTime() : 0);
  gridTime = std::max(gridTime, input->GetCellTypesArray() ? input->GetCellTypesArray()->GetMTime() : 0);
  reused = slot && slot->Grid == input && slot->GridTime == gridTime &&
    slot->Array == array && slot->ArrayTime == array->GetMTime() &&
    slot->Component == component && slot->CellScalars == cellScalars;
  if (reused)
    return slot.get();
  slot.reset(); /* its memory first */
  auto made = std::unique_ptr<CoreMesh>(new CoreMesh);
  CoreMesh* m = made.get();
  m->Grid = input;
  m->GridTime = gridTime;
  m->Array = array;
  m->ArrayTime = array->GetMTime();
  m->Component = component;
  m->CellScalars = cellScalars;
  std::vector<vtkIdType> source; /* the input cell of each tet */
  size_t ntets = 0;
  vtkTypeInt64Array* conn = vtkTypeInt64Array::SafeDownCast(
    input->GetCells() ? input->GetCells()->GetConnectivityArray() : nullptr);
  if (!cellScalars && conn && AllTets(input))
  {
    /* The connectivity is the core's tet list as it stands: borrowed. */
    m->Borrowed[2] = conn;
    m->Mesh.tets = reinterpret_cast<const int64_t*>(conn->GetPointer(0)); /* both 64-bit */
    ntets = static_cast<size_t>(input->GetNumberOfCells());
  }
  else
  {
    const vtkIdType npoints = input->GetNumberOfPoints();
    if (!LinearTets(input, m->Tets, cellScalars ? &source : nullptr, m->Skipped) ||
      std::any_of(m->Tets.begin(), m->Tets.end(), [npoints](int64_t id) { return id < 0 || id >= npoints; }))
    {
      vtkErrorMacro(<< where << "a cell refers to a point that does not exist (the ids must lie in [0, "
                    << npoints << ")): not sampled.");
      return nullptr;
    }
    ntets = m->Tets.size() / 4;
  }

  if (cellScalars)
  {
    std::vector<double> values;
    ScalarValues(array, this->VectorComponent, values);
    /* Constant per cell: each tet gets four points of its own, all with the
     * cell's value. */
    m->Points.resize(12 * ntets);
    m->Scalars.resize(4 * ntets);
    std::vector<int64_t> own(4 * ntets);
    for (size_t t = 0; t < ntets; ++t)
      for (int k = 0; k < 4; ++k)
      {
        double x[3];
        input->GetPoint(m->Tets[4 * t + k], x);
        std::copy(x, x + 3, &m->Points[3 * (4 * t + k)]);
        m->Scalars[4 * t + k] = values[source[t]];
        own[4 * t + k] = static_cast<int64_t>(4 * t + k);
      }
    m->Tets.swap(own);
    m->Mesh.npoints = 4 * ntets;
    m->Mesh.points = m->Points.data();
    m->Mesh.points_type = PBVR_FLOAT64;
  }
  else
  {
    vtkDataArray* pts = input->GetPoints()->GetData();
    m->Mesh.npoints = static_cast<size_t>(input->GetNumberOfPoints());
    m->Borrowed[0] = pts;
    if (auto f = vtkFloatArray::SafeDownCast(pts))
    {
      m->Mesh.points = f->GetPointer(0);
      m->Mesh.points_type = PBVR_FLOAT32;
    }
    else if (auto d = vtkDoubleArray::SafeDownCast(pts))
    {
      m->Mesh.points = d->GetPointer(0);
      m->Mesh.points_type = PBVR_FLOAT64;
    }
    else
    {
      m->Points.resize(3 * m->Mesh.npoints);
      for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
        input->GetPoint(i, &m->Points[3 * i]);
      m->Mesh.points = m->Points.data();
      m->Mesh.points_type = PBVR_FLOAT64;
    }
  }
  m->Mesh.ncells = ntets;
  if (!m->Scalars.empty())
  {
    m->Mesh.scalars = m->Scalars.data();
    m->Mesh.scalars_type = PBVR_FLOAT64;
  }
  else if (array->GetNumberOfComponents() == 1 && vtkFloatArray::SafeDownCast(array))
  {
    m->Borrowed[1] = array;
    m->Mesh.scalars = vtkFloatArray::SafeDownCast(array)->GetPointer(0);
    m->Mesh.scalars_type = PBVR_FLOAT32;
  }
  else if (array->GetNumberOfComponents() == 1 && vtkDoubleArray::SafeDownCast(array))
  {
    m->Borrowed[1] = array;
    m->Mesh.scalars = vtkDoubleArray::SafeDownCast(array)->GetPointer(0);
    m->Mesh.scalars_type = PBVR_FLOAT64;
  }
  else
  {
    ScalarValues(array, this->VectorComponent, m->Scalars);
    m->Mesh.scalars = m->Scalars.data();
    m->Mesh.scalars_type = PBVR_FLOAT64;
  }
  if (!m->Borrowed[2])
    m->Mesh.tets = m->Tets.data();
  m->Mesh.cell_keys = nullptr; /* keys from point coordinates: partition-independent */


  const int err = pbvr_mesh_index_build(&m->Index, &m->Mesh, this->NumberOfThreads);
  if (err == PBVR_ERR_MESH)
  {
    vtkErrorMacro(<< where << "a cell refers to a point that does not exist (the ids must lie in [0, "
                  << m->Mesh.npoints << ")): not sampled.");
    return nullptr;
  }
  if (err != PBVR_OK)
  {
    vtkErrorMacro(<< where << "sampling failed: " << pbvr_strerror(err));
    return nullptr;
  }
  m->Mesh.index = &m->Index;
  slot = std::move(made);
  return m;
}

vtkPBVRLayeredSamplingFilter::CoreMesh* vtkPBVRLayeredSamplingFilter::BlockMesh(size_t block,
  const std::string& where, vtkUnstructuredGrid* input, Context& ctx, vtkDataArray** array)
{
  int association = vtkDataObject::FIELD_ASSOCIATION_POINTS;
  *array = this->GetInputArrayToProcess(0, input, association);
  if (!*array)
  {
    vtkErrorMacro(<< where << this->NoArrayMessage({ input }));
    return nullptr;
  }
  if (ctx.Reused.size() <= block)
    ctx.Reused.resize(block + 1, -1);
  bool reused = false;
  CoreMesh* m = this->MeshFor(block, where, input, *array,
    association == vtkDataObject::FIELD_ASSOCIATION_CELLS, reused);
  if (m && ctx.Reused[block] < 0)
    ctx.Reused[block] = reused ? 1 : 0;
  return m;
}

/* Why no block has the array to sample, as a user reads it. */
std::string vtkPBVRLayeredSamplingFilter::NoArrayMessage(
  const std::vector<vtkUnstructuredGrid*>& grids)
{
  vtkInformation* chosen = this->GetInputArrayInformation(0);
  const char* name =
    chosen && chosen->Has(vtkDataObject::FIELD_NAME()) ? chosen->Get(vtkDataObject::FIELD_NAME()) : nullptr;
  if (name && *name)
    return std::string("the array '") + name +
      "' is not in the input's point or cell data: choose another with Scalars.";
  for (vtkUnstructuredGrid* g : grids)
    if (g && (g->GetPointData()->GetNumberOfArrays() > 0 || g->GetCellData()->GetNumberOfArrays() > 0))
      return "no array is chosen to sample, and the input has no active scalars: choose a point "
             "or cell array with Scalars.";
  return "the input has no point or cell array: there is nothing to sample.";
}

/* EXACT's expected count per pass over every block and process (a counting
 * pass, no placement). Every process calls it (one all-reduce). */
double vtkPBVRLayeredSamplingFilter::CountPerPass(
  const std::vector<vtkUnstructuredGrid*>& grids, Context& ctx)
{
  double perPass = 0.0;
  for (size_t b = 0; b < grids.size(); ++b)
  {
    int association;
    if (!grids[b] || grids[b]->GetNumberOfCells() == 0 ||
      !this->GetInputArrayToProcess(0, grids[b], association))
      continue; /* SampleBlock reports a missing array, once */
    vtkDataArray* array = nullptr;
    CoreMesh* m = this->BlockMesh(b, "", grids[b], ctx, &array);
    if (!m)
      continue;
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = PBVR_EXACT;
    p.repeat_level = 1;
    p.threads = this->NumberOfThreads;
    this->ViewParams(p, ctx);
    pbvr_stats stats;
    if (pbvr_count(&m->Mesh, &ctx.Table, &p, &stats) == PBVR_OK)
      perPass += stats.estimate;
  }
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1)
  {
    double all = 0.0;
    this->Controller->AllReduce(&perPass, &all, 1, vtkCommunicator::SUM_OP);
    perPass = all;
  }
  return perPass;
}

/* The largest R <= RepeatLevel whose expected count fits the budget; with
 * particles sized for a camera and R = 1 still over it, the particles are
 * coarsened by whole levels (each halves the density) until they fit. */
int vtkPBVRLayeredSamplingFilter::FitRepeatLevel(
  const std::vector<vtkUnstructuredGrid*>& grids, Context& ctx)
{
  double perPass = this->CountPerPass(grids, ctx);
  const double wanted = perPass * this->RepeatLevel;
  int R = this->RepeatLevel;
  if (perPass * R > static_cast<double>(this->ParticleBudget))
    R = static_cast<int>(std::max(1.0, std::floor(this->ParticleBudget / perPass)));
  int coarsened = 0;
  while (ctx.Sized && perPass > static_cast<double>(this->ParticleBudget) && coarsened < 16)
  {
    /* Each level halves the density (cells clamped at the coarsest level
     * do not shrink): a first guess of log2 of the excess, then level by level. */
    const int step = coarsened == 0
      ? std::max(1, static_cast<int>(std::ceil(std::log2(perPass / this->ParticleBudget))))
      : 1;
    pbvr_sizing_coarsen(&ctx.Sizing, step); /* every cell's side 2^(step/2) larger */
    coarsened += step;
    perPass = this->CountPerPass(grids, ctx);
  }
  this->LastCoarsening = coarsened;
  if ((R < this->RepeatLevel || coarsened > 0) &&
    (R != this->LastFittedRepeatLevel || coarsened != this->LastWarnedCoarsening))
  {
    std::ostringstream what;
    what << "About " << static_cast<vtkIdType>(wanted) << " particles at RepeatLevel "
         << this->RepeatLevel << " are above the ParticleBudget of " << this->ParticleBudget;
    if (coarsened > 0)
      what << " even at RepeatLevel 1: sampled with RepeatLevel 1 and particles "
           << std::pow(2.0, 0.5 * coarsened) << " times larger (coarser). Raise the budget, or zoom out.";
    else
      what << ": sampled with RepeatLevel " << R
           << " (noisier). Raise the budget, or lower ImageResolution.";
    vtkWarningMacro(<< what.str());
  }
  this->LastFittedRepeatLevel = R;
  this->LastWarnedCoarsening = coarsened;
  return R;
}

int vtkPBVRLayeredSamplingFilter::SampleBlock(size_t block, const std::string& where,
  vtkUnstructuredGrid* input, vtkPolyData* output, Context& ctx, double p0, double p1)
{
  output->Initialize();
  if (!input || input->GetNumberOfCells() == 0)
    return 1;
  const double T0 = Now(); /* conversion, sampling and packing are timed */
  vtkDataArray* array = nullptr;
  CoreMesh* m = this->BlockMesh(block, where, input, ctx, &array);
  if (!m)
    return 0;
  const bool reused = ctx.Reused[block] == 1;
  ctx.Skipped += m->Skipped;

  pbvr_params p;
  pbvr_params_default(&p);
  p.method = CoreMethods[this->SamplingMethod];
  p.layered = this->SamplingMethod == LAYERED_PAPER ? PBVR_LAYERED_PAPER : PBVR_LAYERED_INDEPENDENT;
  p.repeat_level = ctx.RepeatLevel;
  p.seed = static_cast<uint64_t>(static_cast<uint32_t>(this->Seed));
  p.delta = this->Delta;
  p.pregen = &ctx.Pregen;
  p.threads = this->NumberOfThreads;
  p.compute_normals = this->ComputeNormals ? 1 : 0;
  p.max_particles = static_cast<size_t>(std::max<vtkIdType>(0, this->MaximumNumberOfParticles));
  this->ViewParams(p, ctx);
  std::pair<vtkAlgorithm*, double[2]> progress;
  progress.first = this;
  progress.second[0] = p0;
  progress.second[1] = p1;
  p.progress = ReportProgress;
  p.progress_user = &progress;

  pbvr_particles parts;
  pbvr_stats stats;
  const double T1 = Now();
  int err = pbvr_sample(&m->Mesh, &ctx.Table, &p, &parts, &stats);
  const double T2 = Now();
  if (err == PBVR_ERR_TOO_MANY)
  {
    vtkErrorMacro(<< where << "sampling would make " << stats.particles
                                         << " particles, above MaximumNumberOfParticles = "
                                         << this->MaximumNumberOfParticles
                                         << ". Lower ImageResolution (the count grows with its "
                                            "square) or RepeatLevel, or raise the maximum.");
    return 0;
  }
  if (err == PBVR_ERR_ABORTED)
    return 0;
  if (err != PBVR_OK)
  {
    vtkErrorMacro(<< where << "sampling failed: " << pbvr_strerror(err));
    return 0;
  }
  if (stats.cells_invalid > 0)
    vtkWarningMacro(<< where << stats.cells_invalid
                    << " cells have a NaN or infinite value or coordinate: they make no particles.");

  /* Pack: the core's arrays, in pass order already, become the output's
   * (no copy); the colours are mapped in parallel. Every array's value ranges
   * are set as ParaView's data information reads them, so that it does not
   * scan the particles again (5 s per 10 million particles on this build). */
  const int R = ctx.RepeatLevel, K = ctx.Levels();
  const size_t n = parts.count;
  std::vector<vtkIdType> offsets(static_cast<size_t>(K) * R + 1, 0); /* by level, then pass */
  for (size_t r = 0; r < offsets.size(); ++r)
    offsets[r] = static_cast<vtkIdType>(parts.pass_offsets[r]);
  /* Each array's ranges, set once it is in the output (attaching may rename it). */
  struct Known
  {
    vtkDataArray* Array;
    double Range[6], Norm[2];
  };
  std::vector<Known> known;
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  known.push_back({ xyz, {}, {} });
  pbvr_vec3_ranges(parts.xyz, n, this->NumberOfThreads, known.back().Range, known.back().Norm);
  xyz->SetArray(parts.xyz, static_cast<vtkIdType>(3 * n), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  parts.xyz = nullptr;
  vtkNew<vtkFloatArray> scalar; /* each particle's value, for colouring at draw time */
  scalar->SetName(ctx.ArrayName.c_str());
  known.push_back({ scalar, {}, {} });
  pbvr_scalar_range(parts.scalar, n, this->NumberOfThreads, known.back().Range);
  scalar->SetArray(parts.scalar, static_cast<vtkIdType>(n), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  parts.scalar = nullptr;
  vtkSmartPointer<vtkUnsignedCharArray> rgb;
  if (this->MapColors)
  {
    rgb = vtkSmartPointer<vtkUnsignedCharArray>::New();
    rgb->SetName("Colors");
    rgb->SetNumberOfComponents(3);
    rgb->SetNumberOfTuples(static_cast<vtkIdType>(n));
    known.push_back({ rgb, {}, {} });
    pbvr_map_colors(scalar->GetPointer(0), n, ctx.Colors.data(), ColorTableSize, ctx.ColorRange[0],
      ctx.ColorRange[1], rgb->GetPointer(0), this->NumberOfThreads, known.back().Range,
      known.back().Norm);
  }
  vtkSmartPointer<vtkFloatArray> normals;
  if (parts.normal)
  {
    normals = vtkSmartPointer<vtkFloatArray>::New();
    normals->SetName("Normals");
    normals->SetNumberOfComponents(3);
    known.push_back({ normals, {}, {} });
    pbvr_vec3_ranges(parts.normal, n, this->NumberOfThreads, known.back().Range, known.back().Norm);
    normals->SetArray(
      parts.normal, static_cast<vtkIdType>(3 * n), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
    parts.normal = nullptr;
  }
  /* With several processes ParaView appends the ranks' outputs before it
   * renders them, which breaks the pass order: each particle then carries
   * its pass (2 bytes more per particle, only then). */
  vtkSmartPointer<vtkUnsignedShortArray> passOfParticle;
  if (ctx.Distributed)
  {
    passOfParticle = vtkSmartPointer<vtkUnsignedShortArray>::New();
    passOfParticle->SetName("PBVRPass");
    passOfParticle->SetArray(parts.pass, static_cast<vtkIdType>(n), 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
    parts.pass = nullptr;
    double passRange[2] = { R - 1.0, 0.0 }; /* the first and last pass with particles */
    for (int k = 0; k < K * R; ++k)
      if (offsets[k + 1] > offsets[k])
      {
        passRange[0] = std::min(passRange[0], k % R + 0.0);
        passRange[1] = std::max(passRange[1], k % R + 0.0);
      }
    if (n == 0)
      passRange[0] = 0.0;
    known.push_back({ passOfParticle, { passRange[0], passRange[1] }, { 0.0, 0.0 } });
  }
  vtkSmartPointer<vtkUnsignedCharArray> levelOfParticle; /* the same, for the levels */
  if (ctx.Distributed && ctx.Sized)
  {
    levelOfParticle = vtkSmartPointer<vtkUnsignedCharArray>::New();
    levelOfParticle->SetName("PBVRLevel");
    levelOfParticle->SetNumberOfTuples(static_cast<vtkIdType>(n));
    for (int k = 0; k < K; ++k)
      std::fill(levelOfParticle->GetPointer(offsets[k * R]),
        levelOfParticle->GetPointer(0) + offsets[(k + 1) * R], static_cast<unsigned char>(k));
    double levelRange[2] = { 0.0, K - 1.0 };
    known.push_back({ levelOfParticle, { levelRange[0], levelRange[1] }, { 0.0, 0.0 } });
  }
  pbvr_particles_free(&parts);
  const double seconds[3] = { T1 - T0, T2 - T1, Now() - T2 };

  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  output->SetPoints(points);
  output->GetPointData()->SetScalars(scalar);
  if (rgb)
    output->GetPointData()->AddArray(rgb);
  if (passOfParticle)
    output->GetPointData()->AddArray(passOfParticle);
  if (levelOfParticle)
    output->GetPointData()->AddArray(levelOfParticle);
  if (normals)
    output->GetPointData()->SetNormals(normals);
  for (const Known& k : known)
    SetKnownRanges(k.Array, k.Range, k.Norm);

  vtkFieldData* fd = output->GetFieldData();
  auto addDouble = [fd](const char* name, const double* v, vtkIdType count) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(count);
    std::copy(v, v + count, a->GetPointer(0));
    fd->AddArray(a);
  };
  vtkNew<vtkStringArray> method;
  method->SetName("PBVRMethod");
  method->InsertNextValue(MethodNames[this->SamplingMethod]);
  fd->AddArray(method);
  std::vector<double> sides; /* the levels' sides, coarsest first */
  for (int k = 0; k < K; ++k)
    sides.push_back(ctx.Sized ? ctx.ParticleSide * std::pow(2.0, -0.5 * (ctx.Sizing.level_min + k))
                              : ctx.ParticleSide);
  addDouble("PBVRParticleSide", sides.data(), 1);
  if (ctx.Sized)
    addDouble("PBVRLevelSides", sides.data(), K);
  const double cellCounts[3] = { static_cast<double>(m->Mesh.ncells),
    static_cast<double>(stats.cells_culled), static_cast<double>(stats.cells_outside_view) };
  addDouble("PBVRCellCounts", cellCounts, 3);
  addDouble("PBVRUnitDistance", &ctx.UnitDistance, 1);
  double scalarRange[2] = { ctx.Table.range_min, ctx.Table.range_max };
  addDouble("PBVRScalarRange", scalarRange, 2);
  addDouble("PBVRDensityKnots", ctx.Table.s, ctx.Table.n);
  addDouble("PBVRDensityValues", ctx.Table.rho, ctx.Table.n);
  addDouble("PBVRExpectedCount", &stats.estimate, 1);
  double generated = static_cast<double>(n);
  addDouble("PBVRGeneratedCount", &generated, 1);
  double delta = this->Delta;
  addDouble("PBVRDelta", &delta, 1);
  addDouble("PBVRSeconds", seconds, 3);
  vtkNew<vtkIntArray> ints;
  ints->SetName("PBVRRepeatLevel");
  ints->InsertNextValue(R);
  fd->AddArray(ints);
  vtkNew<vtkIntArray> requested;
  requested->SetName("PBVRRequestedRepeatLevel");
  requested->InsertNextValue(this->RepeatLevel);
  fd->AddArray(requested);
  vtkNew<vtkIntArray> meshReused;
  meshReused->SetName("PBVRMeshReused"); /* 1: the mesh as converted by the last execution */
  meshReused->InsertNextValue(reused ? 1 : 0);
  fd->AddArray(meshReused);
  vtkNew<vtkIntArray> seed;
  seed->SetName("PBVRSeed");
  seed->InsertNextValue(this->Seed);
  fd->AddArray(seed);
  vtkNew<vtkIntArray> pregen;
  pregen->SetName("PBVRPregeneratedParticles");
  pregen->InsertNextValue(this->IsLayered() ? this->PregeneratedParticles : 0);
  fd->AddArray(pregen);
  vtkNew<vtkIdTypeArray> passes;
  passes->SetName("PBVRPassOffsets");
  passes->SetNumberOfTuples(static_cast<vtkIdType>(offsets.size()));
  std::copy(offsets.begin(), offsets.end(), passes->GetPointer(0));
  fd->AddArray(passes);
  return 1;
}

int vtkPBVRLayeredSamplingFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataObject* input = vtkDataObject::GetData(inputVector[0], 0);
  vtkDataObject* output = vtkDataObject::GetData(outputVector, 0);

  /* The blocks: one grid, or every leaf of a tree. */
  std::vector<vtkUnstructuredGrid*> grids;
  std::vector<vtkSmartPointer<vtkPolyData>> outs;
  std::vector<std::string> labels; /* how errors name each block */
  auto tree = vtkDataObjectTree::SafeDownCast(input);
  auto outTree = vtkDataObjectTree::SafeDownCast(output);
  if (tree && outTree)
  {
    outTree->CopyStructure(tree);
    vtkSmartPointer<vtkDataObjectTreeIterator> it = vtk::TakeSmartPointer(tree->NewTreeIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      auto grid = vtkUnstructuredGrid::SafeDownCast(it->GetCurrentDataObject());
      if (!grid)
      {
        vtkWarningMacro("Block " << it->GetCurrentFlatIndex() << " is a "
                                 << it->GetCurrentDataObject()->GetClassName()
                                 << ", not an unstructured grid: not sampled.");
        continue;
      }
      auto pd = vtkSmartPointer<vtkPolyData>::New();
      outTree->SetDataSet(it, pd);
      grids.push_back(grid);
      outs.push_back(pd);
      std::string label = "Block " + std::to_string(it->GetCurrentFlatIndex());
      if (it->HasCurrentMetaData() && it->GetCurrentMetaData()->Has(vtkCompositeDataSet::NAME()))
        label += std::string(" '") + it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME()) + "'";
      labels.push_back(label + ": ");
    }
  }
  else
  {
    grids.push_back(vtkUnstructuredGrid::SafeDownCast(input));
    outs.push_back(vtkPolyData::SafeDownCast(output));
    labels.push_back("Input: ");
    if (!grids[0] || !outs[0])
    {
      vtkErrorMacro("Input must be a vtkUnstructuredGrid or a composite dataset of them.");
      return 0;
    }
  }

  if (this->ImageResolution < 1 || this->ImageResolution > 16384)
  {
    vtkErrorMacro("ImageResolution " << this->ImageResolution << " is outside [1, 16384].");
    return 0;
  }
  if (this->RepeatLevel < 1 || this->RepeatLevel > 65535)
  {
    vtkErrorMacro("RepeatLevel " << this->RepeatLevel << " is outside [1, 65535].");
    return 0;
  }

  /* Scene size: the diagonal of all blocks' bounds, and their cells, over
   * every process (each samples the pieces it holds; the scene is the same). */
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  vtkIdType localCells = 0;
  for (vtkUnstructuredGrid* g : grids)
  {
    if (!g || g->GetNumberOfPoints() == 0)
      continue;
    double b[6];
    g->GetBounds(b);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = std::min(lo[k], b[2 * k]);
      hi[k] = std::max(hi[k], b[2 * k + 1]);
    }
    localCells += g->GetNumberOfCells();
  }
  /* The array's range, for the default opacity ramp. */
  const bool defaultOpacity = !this->OpacityFunction || this->OpacityFunction->GetSize() == 0;
  double arrayRange[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  std::string arrayName;
  for (vtkUnstructuredGrid* g : grids)
  {
    int association;
    vtkDataArray* arr = g ? this->GetInputArrayToProcess(0, g, association) : nullptr;
    if (arr && arrayName.empty())
      arrayName = arr->GetName() && *arr->GetName() ? arr->GetName() : "Scalars";
    if (!arr || arr->GetNumberOfTuples() == 0)
      continue;
    if (defaultOpacity || this->IsLayered()) /* LAYERED: its box covers the data's range */
    {
      double r[2];
      arr->GetRange(r, arr->GetNumberOfComponents() == 1 ? 0 : this->VectorComponent);
      arrayRange[0] = std::min(arrayRange[0], r[0]);
      arrayRange[1] = std::max(arrayRange[1], r[1]);
    }
  }
  vtkIdType cells = localCells;
  if (this->Controller && this->Controller->GetNumberOfProcesses() > 1)
  {
    /* Minima of (lo, -hi, range min, -range max) and the sum of the cells:
     * every process makes these two calls, whatever it holds. */
    double mins[8] = { lo[0], lo[1], lo[2], -hi[0], -hi[1], -hi[2], arrayRange[0], -arrayRange[1] };
    double globalMins[8];
    this->Controller->AllReduce(mins, globalMins, 8, vtkCommunicator::MIN_OP);
    for (int k = 0; k < 3; ++k)
    {
      lo[k] = globalMins[k];
      hi[k] = -globalMins[3 + k];
    }
    arrayRange[0] = globalMins[6];
    arrayRange[1] = -globalMins[7];
    this->Controller->AllReduce(&localCells, &cells, 1, vtkCommunicator::SUM_OP);
  }
  for (int k = 0; k < 3; ++k)
  {
    this->SceneBounds[2 * k] = lo[k];
    this->SceneBounds[2 * k + 1] = hi[k];
  }
  if (cells == 0)
  {
    vtkWarningMacro("The input has no cells: there is nothing to sample.");
    return 1;
  }
  /* A process without cells goes on with empty blocks: the budget's count
   * below is an all-reduce every process makes. */
  const double D = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
    (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!std::isfinite(D))
  {
    vtkErrorMacro("The input's bounds are not finite (an infinite coordinate): the particle size "
                  "cannot be set. Remove the points with infinite coordinates.");
    return 0;
  }
  if (!(D > 0.0))
  {
    vtkErrorMacro("The input's bounds have zero size: there is no volume to sample.");
    return 0;
  }

  Context ctx;
  ctx.Distributed = this->Controller && this->Controller->GetNumberOfProcesses() > 1;
  ctx.ParticleSide = D / this->ImageResolution;
  if (this->UseCameraSizing)
  {
    /* The ladder D 2^(-j/2): the levels of the scene's box. */
    ctx.Sized = true;
    ctx.ParticleSide = D;
    pbvr_sizing& z = ctx.Sizing;
    std::copy(this->Sizing, this->Sizing + 3, z.eye);
    std::copy(this->Sizing + 3, this->Sizing + 6, z.dir);
    z.per_depth = this->Sizing[6];
    z.pixel = this->Sizing[7];
    const double box[6] = { lo[0], lo[1], lo[2], hi[0], hi[1], hi[2] };
    if (!(z.pixel > 0.0) || !(z.per_depth >= 0.0) || !std::isfinite(z.pixel) ||
      !std::isfinite(z.per_depth))
    {
      vtkErrorMacro("The camera sizing needs a pixel size above 0 and a size per unit depth of "
                    "0 or more (got "
        << z.pixel << " and " << z.per_depth << ").");
      return 0;
    }
    pbvr_sizing_fit(&z, D, box);
  }
  ctx.UnitDistance = this->ScalarOpacityUnitDistance > 0.0
    ? this->ScalarOpacityUnitDistance
    : D / std::cbrt(static_cast<double>(cells));
  /* Without an opacity function: ParaView's default, a ramp from 0 to 1
   * over the array's range (over all blocks and processes). */
  vtkSmartPointer<vtkPiecewiseFunction> opacity = this->OpacityFunction;
  if (defaultOpacity)
  {
    const double lo = arrayRange[0], hi = arrayRange[1];
    if (lo == VTK_DOUBLE_MAX) /* no block of any process has the array */
    {
      vtkErrorMacro(<< "Input: " << this->NoArrayMessage(grids));
      return 0;
    }
    if (!(hi > lo))
    {
      vtkErrorMacro("No OpacityFunction, and the array to sample has one value only ("
        << lo << "): there is no range to put a default ramp on. Give the filter an opacity "
                 "transfer function.");
      return 0;
    }
    opacity = vtkSmartPointer<vtkPiecewiseFunction>::New();
    opacity->AddPoint(lo, 0.0);
    opacity->AddPoint(hi, 1.0);
  }
  std::vector<double> x, a;
  OpacityPoints(opacity, x, a);
  double range[2];
  opacity->GetRange(range);
  int err = pbvr_density_build(&ctx.Table, x.data(), a.data(), static_cast<int>(x.size()), range[0],
    range[1], ctx.UnitDistance, ctx.ParticleSide, this->DensityTableResolution);
  if (err != PBVR_OK)
  {
    vtkErrorMacro("The opacity function cannot be used (range " << range[0] << " to " << range[1]
                                                                << "): " << pbvr_strerror(err));
    return 0;
  }
  if (this->IsLayered())
  {
    /* The default box covers the data's range where ρ's end values are not
     * zero (beyond the TF's range ρ keeps them); the paper's spans the TF's
     * range only. */
    const size_t N = static_cast<size_t>(this->PregeneratedParticles);
    const uint64_t seed = static_cast<uint64_t>(static_cast<uint32_t>(this->Seed));
    err = this->SamplingMethod == LAYERED_PAPER
      ? pbvr_pregen_make(&ctx.Pregen, &ctx.Table, N, seed)
      : pbvr_pregen_make_covering(&ctx.Pregen, &ctx.Table, arrayRange[0], arrayRange[1], N, seed);
    if (err != PBVR_OK)
    {
      vtkErrorMacro("Pre-generation failed: " << pbvr_strerror(err));
      return 0;
    }
    const pbvr_density_table& t = ctx.Table;
    if (this->SamplingMethod == LAYERED_PAPER && t.n > 0 &&
      ((arrayRange[0] < t.range_min && t.rho[0] > 0.0) ||
        (arrayRange[1] > t.range_max && t.rho[t.n - 1] > 0.0)))
      vtkWarningMacro("The data reach beyond the opacity function's range ["
        << t.range_min << ", " << t.range_max << "], where its end opacity is not zero: "
        << "the paper's layered sampling pre-generates particles over that range only, so cells "
           "beyond it get too few. Widen the opacity function's range to the data's ["
        << arrayRange[0] << ", " << arrayRange[1] << "], or use Layered or Exact.");
  }

  /* Colours: the lookup table sampled at ColorTableSize values over its range. */
  ctx.Colors.assign(3 * ColorTableSize, 255);
  if (this->LookupTable)
  {
    const double* lr = this->LookupTable->GetRange();
    ctx.ColorRange[0] = lr[0];
    ctx.ColorRange[1] = lr[1];
    vtkNew<vtkDoubleArray> samples;
    samples->SetNumberOfTuples(ColorTableSize);
    for (int k = 0; k < ColorTableSize; ++k)
      samples->SetValue(k, lr[0] + (lr[1] - lr[0]) * k / (ColorTableSize - 1.0));
    vtkSmartPointer<vtkUnsignedCharArray> mapped = vtk::TakeSmartPointer(
      this->LookupTable->MapScalars(samples, VTK_COLOR_MODE_MAP_SCALARS, -1, VTK_RGB));
    const int nc = mapped->GetNumberOfComponents();
    for (int k = 0; k < ColorTableSize; ++k)
      for (int c = 0; c < 3; ++c)
        ctx.Colors[3 * k + c] = mapped->GetValue(k * nc + std::min(c, nc - 1));
  }

  this->Meshes.resize(grids.size()); /* blocks no longer there are released */
  ctx.ArrayName = arrayName;
  this->LastCoarsening = 0;
  ctx.RepeatLevel = this->ParticleBudget > 0 ? this->FitRepeatLevel(grids, ctx) : this->RepeatLevel;
  /* Each block, with its share of the progress bar by cells. */
  vtkIdType done = 0;
  std::vector<std::string> failed;
  for (size_t b = 0; b < grids.size(); ++b)
  {
    const vtkIdType nb = grids[b] ? grids[b]->GetNumberOfCells() : 0;
    const double p0 = static_cast<double>(done) / cells;
    const double p1 = static_cast<double>(done + nb) / cells;
    if (!this->SampleBlock(b, labels[b], grids[b], outs[b], ctx, p0, p1))
    {
      if (this->GetAbortExecute() || grids.size() == 1)
      {
        for (auto& pd : outs) /* an abort, or the only block: no output */
          pd->Initialize();
        return 0;
      }
      failed.push_back(labels[b].substr(0, labels[b].size() - 2));
    }
    done += nb;
  }
  if (!failed.empty())
  {
    /* The failed blocks' outputs are empty, the others are complete. */
    std::string names;
    for (const std::string& f : failed)
      names += (names.empty() ? "" : ", ") + f;
    vtkErrorMacro(<< failed.size() << " of " << grids.size() << " blocks failed (" << names
                  << "; see above): their outputs are empty, the other blocks were sampled.");
    if (failed.size() == grids.size())
      return 0;
  }
  if (ctx.Skipped > 0)
    vtkWarningMacro(<< ctx.Skipped << " cells that are not 3D (vertices, lines, polygons) were skipped.");
  return 1;
}

void vtkPBVRLayeredSamplingFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SamplingMethod: " << MethodNames[this->SamplingMethod] << "\n";
  os << indent << "OpacityFunction: " << this->OpacityFunction << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "LookupTable: " << this->LookupTable << "\n";
  os << indent << "ScalarOpacityUnitDistance: " << this->ScalarOpacityUnitDistance << "\n";
  os << indent << "ImageResolution: " << this->ImageResolution << "\n";
  os << indent << "RepeatLevel: " << this->RepeatLevel << "\n";
  os << indent << "Delta: " << this->Delta << "\n";
  os << indent << "PregeneratedParticles: " << this->PregeneratedParticles << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "DensityTableResolution: " << this->DensityTableResolution << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ComputeNormals: " << this->ComputeNormals << "\n";
  os << indent << "MaximumNumberOfParticles: " << this->MaximumNumberOfParticles << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
}
