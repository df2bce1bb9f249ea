#include "vtkPBVRSamplingFilter.h"

#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataObjectTree.h"
#include "vtkDataSet.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPBVRKeptMesh.h"
#include "vtkPBVRParticleOutput.h"
#include "vtkPBVRScenePlan.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"

extern "C"
{
#include "pbvr_error.h"
#include "pbvr_hierarchy.h"
#include "pbvr_sampler.h"
}

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkPBVRSamplingFilter);
vtkCxxSetObjectMacro(vtkPBVRSamplingFilter, OpacityFunction, vtkPiecewiseFunction);
vtkCxxSetObjectMacro(vtkPBVRSamplingFilter, LookupTable, vtkScalarsToColors);
vtkCxxSetObjectMacro(vtkPBVRSamplingFilter, Controller, vtkMultiProcessController);

namespace
{
double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/* The core's progress reports as the filter's, over [range[0], range[1]]. */
struct ProgressRange
{
  vtkAlgorithm* Filter;
  double Range[2];
};

int ReportProgress(void* user, double fraction)
{
  auto* p = static_cast<ProgressRange*>(user);
  p->Filter->UpdateProgress(p->Range[0] + fraction * (p->Range[1] - p->Range[0]));
  return p->Filter->GetAbortExecute();
}

/* How messages name a block of a tree: "Block 3 'wall': ". */
std::string BlockLabel(vtkDataObjectTreeIterator* it)
{
  std::string label = "Block " + std::to_string(it->GetCurrentFlatIndex());
  if (it->HasCurrentMetaData() && it->GetCurrentMetaData()->Has(vtkCompositeDataSet::NAME()))
    label += std::string(" '") + it->GetCurrentMetaData()->Get(vtkCompositeDataSet::NAME()) + "'";
  return label + ": ";
}

}

vtkPBVRSamplingFilter::vtkPBVRSamplingFilter()
  : Meshes(new vtkPBVRKeptMeshes)
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkPBVRSamplingFilter::~vtkPBVRSamplingFilter()
{
  this->SetOpacityFunction(nullptr);
  this->SetLookupTable(nullptr);
  this->SetController(nullptr);
}

void vtkPBVRSamplingFilter::SetSamplingMethod(int method)
{
  /* The offered methods are the table's first. */
  int offered = 0;
  while (offered < PBVR_METHOD_COUNT && pbvr_method_offered(static_cast<pbvr_method>(offered)))
    ++offered;
  method = std::min(std::max(method, 0), offered - 1);
  if (method != this->SamplingMethod)
  {
    this->SamplingMethod = method;
    this->Modified();
  }
}

void vtkPBVRSamplingFilter::SetViewPlanes(int n, const double* planes)
{
  std::vector<double> v(planes, planes + 4 * std::max(0, n));
  if (v != this->ViewPlanes)
  {
    this->ViewPlanes.swap(v);
    this->Modified();
  }
}

void vtkPBVRSamplingFilter::SetCameraSizing(
  const double eye[3], const double dir[3], double perDepth, double pixel)
{
  pbvr_sizing z{};
  std::copy(eye, eye + 3, z.eye);
  std::copy(dir, dir + 3, z.dir);
  z.per_depth = perDepth;
  z.pixel = pixel;
  const pbvr_sizing& c = this->CameraSizing;
  const bool same = std::equal(z.eye, z.eye + 3, c.eye) && std::equal(z.dir, z.dir + 3, c.dir) &&
    z.per_depth == c.per_depth && z.pixel == c.pixel;
  if (!this->UseCameraSizing || !same)
  {
    this->CameraSizing = z;
    this->UseCameraSizing = true;
    this->Modified();
  }
}

void vtkPBVRSamplingFilter::ClearCameraSizing()
{
  if (this->UseCameraSizing)
  {
    this->UseCameraSizing = false;
    this->Modified();
  }
}

int vtkPBVRSamplingFilter::GetLastCoarsening() const
{
  return this->Plan ? this->Plan->Coarsening : 0;
}

vtkMTimeType vtkPBVRSamplingFilter::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->OpacityFunction)
    t = std::max(t, this->OpacityFunction->GetMTime());
  if (this->LookupTable)
    t = std::max(t, this->LookupTable->GetMTime());
  return t;
}

int vtkPBVRSamplingFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet"); /* vtkPBVRSampledGrid's */
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObjectTree");
  return 1;
}

int vtkPBVRSamplingFilter::FillOutputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkDataObject"); /* vtkPolyData, or a tree of them */
  return 1;
}

int vtkPBVRSamplingFilter::RequestDataObject(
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

std::vector<vtkDataSet*> vtkPBVRSamplingFilter::SampledGrids(vtkDataObject* input)
{
  auto tree = vtkDataObjectTree::SafeDownCast(input);
  if (!tree)
    return vtkPBVRSampledGrid(input, true) ? std::vector<vtkDataSet*>{ vtkDataSet::SafeDownCast(input) }
                                           : std::vector<vtkDataSet*>{};
  std::vector<vtkDataSet*> grids;
  vtkSmartPointer<vtkDataObjectTreeIterator> it = vtk::TakeSmartPointer(tree->NewTreeIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    if (vtkDataSet* grid = vtkPBVRSampledGrid(it->GetCurrentDataObject(), false))
      grids.push_back(grid);
  return grids;
}

/* The grids of a tree's leaves, at any depth (a multiblock, nested or not,
 * a partitioned dataset or collection): the output gets the same structure,
 * a vtkPolyData for each grid sampled. The leaves with no 3D cell are
 * skipped, their outputs left empty, with one warning for all of them. */
void vtkPBVRSamplingFilter::CollectLeaves(
  vtkDataObjectTree* tree, vtkDataObjectTree* outTree, std::vector<vtkPBVRBlock>& blocks)
{
  outTree->CopyStructure(tree);
  size_t leaves = 0, nskipped = 0;
  std::set<std::string> skipped; /* their types */
  vtkSmartPointer<vtkDataObjectTreeIterator> it = vtk::TakeSmartPointer(tree->NewTreeIterator());
  for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem(), ++leaves)
  {
    vtkPBVRBlock b;
    b.Grid = vtkPBVRSampledGrid(it->GetCurrentDataObject(), false);
    if (!b.Grid)
    {
      skipped.insert(it->GetCurrentDataObject()->GetClassName());
      ++nskipped;
      continue;
    }
    auto pd = vtkSmartPointer<vtkPolyData>::New();
    outTree->SetDataSet(it, pd);
    b.Output = pd;
    b.Label = BlockLabel(it);
    blocks.push_back(b);
  }
  std::string types;
  for (const std::string& t : skipped)
    types += (types.empty() ? "" : ", ") + t;
  if (nskipped > 0)
    vtkWarningMacro(<< nskipped << " of " << leaves << " blocks have no 3D cell (" << types
                  << "): skipped, only 3D cells are sampled.");
}

/* The blocks: one grid, or the grids of a tree; each with its array. */
bool vtkPBVRSamplingFilter::CollectBlocks(
  vtkDataObject* input, vtkDataObject* output, std::vector<vtkPBVRBlock>& blocks)
{
  auto tree = vtkDataObjectTree::SafeDownCast(input);
  auto outTree = vtkDataObjectTree::SafeDownCast(output);
  if (tree && outTree)
    this->CollectLeaves(tree, outTree, blocks);
  else
  {
    vtkPBVRBlock b;
    b.Grid = vtkPBVRSampledGrid(input, true);
    b.Output = vtkPolyData::SafeDownCast(output);
    b.Label = "Input: ";
    if (!b.Grid || !b.Output)
    {
      vtkErrorMacro("Input must be a grid (unstructured, structured, rectilinear, image data) "
                    "or a composite dataset of them.");
      return false;
    }
    blocks.push_back(b);
  }
  for (vtkPBVRBlock& b : blocks)
    this->ChooseArrays(b);
  return true;
}

bool vtkPBVRSamplingFilter::CheckSettings()
{
  if (this->ImageResolution < 1 || this->ImageResolution > 16384)
  {
    vtkErrorMacro("ImageResolution " << this->ImageResolution << " is outside [1, 16384].");
    return false;
  }
  if (this->RepeatLevel < 1 || this->RepeatLevel > 65535)
  {
    vtkErrorMacro("RepeatLevel " << this->RepeatLevel << " is outside [1, 65535].");
    return false;
  }
  return true;
}

pbvr_params vtkPBVRSamplingFilter::CoreParams(int method, int repeatLevel) const
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = static_cast<pbvr_method>(method);
  p.repeat_level = repeatLevel;
  p.seed = static_cast<uint64_t>(static_cast<uint32_t>(this->Seed));
  p.delta = this->Delta;
  p.pregen = this->Plan ? &this->Plan->Pregen : nullptr;
  p.threads = this->NumberOfThreads;
  p.compute_normals = this->ComputeNormals ? 1 : 0;
  p.max_particles = static_cast<size_t>(std::max<vtkIdType>(0, this->MaximumNumberOfParticles));
  p.view_planes = this->ViewPlanes.empty() ? nullptr : this->ViewPlanes.data();
  p.view_plane_count = this->GetNumberOfViewPlanes();
  p.sizing = this->Plan && this->Plan->Sized ? &this->Plan->Sizing : nullptr;
  p.thinning = 1; /* the same particles, fewer cells counted in full */
  return p;
}

const float* vtkPBVRSamplingFilter::PointGradientsOf(vtkPBVRKeptMesh* mesh) const
{
  const bool smooth = this->ComputeNormals && this->Normals == SMOOTH;
  return smooth ? mesh->PointGradients(this->NumberOfThreads) : nullptr;
}

vtkPBVRKeptMesh* vtkPBVRSamplingFilter::BlockMesh(vtkPBVRBlock& b, size_t index, bool report)
{
  if (!b.Array || b.NoColorArray)
  {
    if (report)
      vtkErrorMacro(<< b.Label << this->NoArrayMessage({ b }));
    return nullptr;
  }
  const vtkPBVRMeshSource source{ b.Grid, b.Array, this->VectorComponent, b.CellScalars, b.Carried,
    this->ColorComponent, b.CarriedCells };
  vtkPBVRMeshUse use = vtkPBVRMeshUse::Converted;
  std::string error;
  const double T0 = Now();
  vtkPBVRKeptMesh* m = this->Meshes->For(index, source, this->NumberOfThreads, use, error);
  b.MeshSeconds += Now() - T0;
  if (!m)
    vtkErrorMacro(<< (report ? b.Label : std::string()) << error);
  if (m && b.MeshUse < 0)
    b.MeshUse = static_cast<int>(use);
  return m;
}

/* From the hierarchy's node summaries (pbvr_hierarchy.h), binned over the
 * scene's range (the same bins on every process); by the counting pass
 * where there is no index or the range is a single value. */
double vtkPBVRSamplingFilter::BlockCountPerPass(vtkPBVRKeptMesh* m)
{
  pbvr_params p = this->CoreParams(PBVR_EXACT, 1);
  p.max_particles = 0; /* a count, not a sampling: the guard is not its business */
  const double* range = this->Plan->ArrayRange;
  double estimate = 0.0;
  if (m->Mesh.index && pbvr_hierarchy_bin(&m->Index, range[0], range[1], p.threads) == PBVR_OK &&
    pbvr_hierarchy_estimate(&m->Mesh, &this->Plan->Table, &p, &estimate) == PBVR_OK)
    return estimate;
  this->Plan->BudgetCount = 0;
  pbvr_stats stats;
  return pbvr_count(&m->Mesh, &this->Plan->Table, &p, &stats) == PBVR_OK ? stats.estimate : 0.0;
}

double vtkPBVRSamplingFilter::CountPerPass(std::vector<vtkPBVRBlock>& blocks)
{
  double perPass = 0.0;
  this->Plan->BudgetCount = 1; /* until a block falls back to the counting pass */
  for (size_t i = 0; i < blocks.size(); ++i)
  {
    vtkPBVRBlock& b = blocks[i];
    if (b.Grid->GetNumberOfCells() == 0 || !b.Array)
      continue; /* SampleBlock reports a missing array, once */
    vtkPBVRKeptMesh* m = this->BlockMesh(b, i, false);
    if (!m)
      continue;
    perPass += this->BlockCountPerPass(m);
  }
  if (this->Plan->Distributed)
  {
    double all = 0.0;
    this->Controller->AllReduce(&perPass, &all, 1, vtkCommunicator::SUM_OP);
    perPass = all;
  }
  return perPass;
}

/* The scene's plan, kept as the last execution's however far it gets. */
bool vtkPBVRSamplingFilter::PlanScene(std::vector<vtkPBVRBlock>& blocks)
{
  this->Plan.reset(new vtkPBVRScenePlan);
  vtkPBVRScenePlan& plan = *this->Plan;
  plan.Reduce(this, blocks);
  if (plan.Cells == 0)
    return true; /* nothing to sample */
  /* A process without cells goes on with empty blocks: the budget's count
   * below is an all-reduce every process makes. */
  if (!plan.SizeParticles(this) || !plan.BuildDensity(this, blocks) || !plan.Pregenerate(this))
    return false;
  plan.SampleColors(this->LookupTable);
  this->Meshes->Resize(blocks.size()); /* blocks no longer there are released */
  plan.RepeatLevel = this->RepeatLevel;
  if (this->ParticleBudget > 0)
    plan.FitBudget(this, [this, &blocks]() { return this->CountPerPass(blocks); }, this->LastWarned);
  return true;
}

int vtkPBVRSamplingFilter::SampleBlock(vtkPBVRBlock& b, size_t index, double p0, double p1)
{
  vtkPolyData* output = b.Output;
  output->Initialize();
  if (b.Grid->GetNumberOfCells() == 0)
    return 1;
  const double earlier = b.MeshSeconds;
  const double T0 = Now(); /* conversion, sampling and packing are timed */
  vtkPBVRKeptMesh* m = this->BlockMesh(b, index, true);
  if (!m)
    return 0;
  b.Skipped = m->Skipped;
  const vtkPBVRScenePlan& plan = *this->Plan;
  pbvr_params p = this->CoreParams(this->SamplingMethod, plan.RepeatLevel);
  p.point_gradients = this->PointGradientsOf(m);
  ProgressRange progress{ this, { p0, p1 } };
  p.progress = ReportProgress;
  p.progress_user = &progress;
  vtkPBVRBlockRecord record;
  pbvr_particles parts;
  const double T1 = Now();
  const int err = pbvr_sample(&m->Mesh, &plan.Table, &p, &parts, &record.Stats);
  const double T2 = Now();
  if (err == PBVR_ERR_TOO_MANY)
  {
    vtkErrorMacro(<< b.Label << "sampling would make " << record.Stats.particles
                  << " particles, above MaximumNumberOfParticles = " << this->MaximumNumberOfParticles
                  << ". Lower ImageResolution (the count grows with its square) or RepeatLevel, or "
                     "raise the maximum.");
    return 0;
  }
  if (err == PBVR_ERR_ABORTED)
    return 0;
  if (err != PBVR_OK)
  {
    vtkErrorMacro(<< b.Label << "sampling failed: " << pbvr_strerror(err));
    return 0;
  }
  if (record.Stats.cells_invalid > 0)
    vtkWarningMacro(<< b.Label << record.Stats.cells_invalid
                    << " cells have a NaN or infinite value or coordinate: they make no particles.");
  const std::vector<vtkIdType> offsets =
    vtkPBVRPackParticles(parts, plan, this->MapColors, this->NumberOfThreads, output);
  record.Method = pbvr_method_label(static_cast<pbvr_method>(this->SamplingMethod));
  record.Tets = static_cast<vtkIdType>(m->Mesh.ncells);
  /* The conversion: here, and where the execution asked for the mesh before (the budget's count). */
  const double seconds[3] = { earlier + (T1 - T0), T2 - T1, Now() - T2 };
  std::copy(seconds, seconds + 3, record.Seconds);
  record.RequestedRepeatLevel = this->RepeatLevel;
  record.MeshReused = b.MeshUse == static_cast<int>(vtkPBVRMeshUse::Reused);
  record.MeshStructureKept = b.MeshUse == static_cast<int>(vtkPBVRMeshUse::StructureKept);
  record.Seed = this->Seed;
  record.PregeneratedParticles = this->IsLayered() ? this->PregeneratedParticles : 0;
  record.Delta = this->Delta;
  vtkPBVRRecordParticles(plan, record, offsets, output);
  return 1;
}

/* Each block, with its share of the progress bar by cells; a failed block's
 * output is empty, the others complete. */
bool vtkPBVRSamplingFilter::SampleBlocks(std::vector<vtkPBVRBlock>& blocks)
{
  const double cells = static_cast<double>(this->Plan->Cells);
  vtkIdType done = 0, skipped = 0;
  std::string failed;
  size_t nfailed = 0;
  for (size_t i = 0; i < blocks.size(); ++i)
  {
    const vtkIdType nb = blocks[i].Grid->GetNumberOfCells();
    if (!this->SampleBlock(blocks[i], i, done / cells, (done + nb) / cells))
    {
      if (this->GetAbortExecute() || blocks.size() == 1)
      {
        for (vtkPBVRBlock& b : blocks) /* an abort, or the only block: no output */
          b.Output->Initialize();
        return false;
      }
      const std::string& label = blocks[i].Label;
      failed += (failed.empty() ? "" : ", ") + label.substr(0, label.size() - 2);
      ++nfailed;
    }
    skipped += blocks[i].Skipped;
    done += nb;
  }
  if (nfailed > 0)
  {
    vtkErrorMacro(<< nfailed << " of " << blocks.size() << " blocks failed (" << failed
                  << "; see above): their outputs are empty, the other blocks were sampled.");
    if (nfailed == blocks.size())
      return false;
  }
  if (skipped > 0)
    vtkWarningMacro(<< skipped << " cells that are not 3D (vertices, lines, polygons) were skipped.");
  return true;
}

int vtkPBVRSamplingFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  std::vector<vtkPBVRBlock> blocks;
  if (!this->CollectBlocks(vtkDataObject::GetData(inputVector[0], 0),
        vtkDataObject::GetData(outputVector, 0), blocks) ||
    !this->CheckSettings())
    return 0;
  if (!this->PlanScene(blocks))
    return 0;
  if (this->Plan->Cells == 0)
  {
    vtkWarningMacro("The input has no cells: there is nothing to sample.");
    return 1;
  }
  return this->SampleBlocks(blocks) ? 1 : 0;
}

void vtkPBVRSamplingFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SamplingMethod: " << pbvr_method_label(static_cast<pbvr_method>(this->SamplingMethod)) << "\n";
  os << indent << "OpacityFunction: " << this->OpacityFunction << "\n";
  os << indent << "LookupTable: " << this->LookupTable << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "ScalarOpacityUnitDistance: " << this->ScalarOpacityUnitDistance << "\n";
  os << indent << "ImageResolution: " << this->ImageResolution << "\n";
  os << indent << "RepeatLevel: " << this->RepeatLevel << "\n";
  os << indent << "Delta: " << this->Delta << "\n";
  os << indent << "PregeneratedParticles: " << this->PregeneratedParticles << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "DensityTableResolution: " << this->DensityTableResolution << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ComputeNormals: " << this->ComputeNormals << "\n";
  os << indent << "Normals: " << (this->Normals == SMOOTH ? "Smooth" : "Flat") << "\n";
  os << indent << "MaximumNumberOfParticles: " << this->MaximumNumberOfParticles << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  const char* color = ChosenArrayName(this->GetInputArrayInformation(1));
  os << indent << "ColorArray: " << (color ? color : "(none: the sampled array)") << "\n";
  os << indent << "ColorComponent: " << this->ColorComponent << "\n";
  os << indent << "MapColors: " << this->MapColors << "\n";
  os << indent << "ParticleBudget: " << this->ParticleBudget << "\n";
  os << indent << "ViewPlanes: " << this->GetNumberOfViewPlanes();
  for (double v : this->ViewPlanes)
    os << " " << v;
  os << "\n" << indent << "CameraSizing: ";
  if (this->UseCameraSizing)
  {
    const pbvr_sizing& z = this->CameraSizing;
    os << "eye (" << z.eye[0] << ", " << z.eye[1] << ", " << z.eye[2] << "), dir (" << z.dir[0] << ", "
       << z.dir[1] << ", " << z.dir[2] << "), per depth " << z.per_depth << ", pixel " << z.pixel << "\n";
  }
  else
    os << "off\n";
  if (const vtkPBVRScenePlan* plan = this->Plan.get())
  {
    const double* b = plan->Bounds;
    os << indent << "SceneBounds: (" << b[0] << ", " << b[1] << ", " << b[2] << ", " << b[3] << ", "
       << b[4] << ", " << b[5] << ")\n";
  }
  else
    os << indent << "SceneBounds: (not executed)\n";
  os << indent << "LastCoarsening: " << this->GetLastCoarsening() << "\n";
}
