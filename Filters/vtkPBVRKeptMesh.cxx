#include "vtkPBVRKeptMesh.h"
#include "vtkPBVRHigherOrderCells.h"
#include "vtkPBVRKeptMeshStructure.h"

#include "vtkCellArray.h"
#include "vtkCellTypes.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkGenericCell.h"
#include "vtkIdList.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPolyData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredData.h"
#include "vtkStructuredGrid.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

extern "C"
{
#include "pbvr_error.h"
#include "pbvr_gradient.h"
}

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace
{
/* The scalar to sample at each point (or cell) of `array`: its one
 * component, component `component`, or else the magnitude. */
void ScalarValues(vtkDataArray* array, int component, std::vector<double>& out)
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
}

/* A tets-only grid's connectivity as point ids, each tet its own input cell. */
void CopyTets(vtkUnstructuredGrid* grid, std::vector<int64_t>& tets, std::vector<vtkIdType>* source)
{
  const vtkIdType ncells = grid->GetNumberOfCells();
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
}

/* Which of its two 5-tet splits a cell's vtkCell::Triangulate takes: for
 * structured data the parity of the cell's i + j + k in the whole extent
 * (neighbours then share their face diagonals, also across pieces), as
 * ParaView's Tetrahedralize splits; 0 for an unstructured grid's cells. */
int SplitOf(vtkIdType cell, const int* extent)
{
  if (!extent)
    return 0;
  int ijk[3];
  vtkStructuredData::ComputeCellStructuredCoordsForExtent(cell, extent, ijk);
  return ((ijk[0] + ijk[1] + ijk[2]) % 2 + 2) % 2;
}

/* The block's cells as linear tets (point ids), 0D/1D/2D cells counted in
 * `skipped`; `source` (if not null) gets the input cell of each tet, for
 * cell data; higher-order cells subdivided by `refiner` where there is one.
 * False when a cell refers to a point that does not exist. */
bool LinearTets(vtkDataSet* grid, std::vector<int64_t>& tets, std::vector<vtkIdType>* source,
  vtkIdType& skipped, vtkPBVRHigherOrderCells* refiner)
{
  auto unstructured = vtkUnstructuredGrid::SafeDownCast(grid);
  if (unstructured && vtkPBVRAllTets(unstructured))
  {
    CopyTets(unstructured, tets, source);
    return true;
  }
  int extentStorage[6];
  const int* extent = vtkPBVRStructuredExtent(grid, extentStorage) ? extentStorage : nullptr;
  const vtkIdType ncells = grid->GetNumberOfCells();
  tets.reserve(4 * static_cast<size_t>(ncells));
  vtkNew<vtkGenericCell> cell;
  vtkNew<vtkIdList> ids, cellIds;
  vtkNew<vtkPoints> pts;
  for (vtkIdType c = 0; c < ncells; ++c)
  {
    const int type = grid->GetCellType(c);
    if (type == VTK_EMPTY_CELL)
      continue;
    vtkIdType n;
    const vtkIdType* p;
    grid->GetCellPoints(c, n, p, cellIds);
    if (type == VTK_TETRA)
    {
      tets.insert(tets.end(), p, p + 4);
      if (source)
        source->push_back(c);
      continue;
    }
    if (std::any_of(p, p + n, [grid](vtkIdType id) { return id < 0 || id >= grid->GetNumberOfPoints(); }))
      return false; /* VTK's cell would read past the points */
    grid->GetCell(c, cell);
    if (cell->GetCellDimension() != 3)
    {
      ++skipped;
      continue;
    }
    const size_t refined = refiner ? refiner->Append(cell, tets) : 0;
    if (source)
      source->insert(source->end(), refined, c);
    if (refined > 0)
      continue;
    cell->Triangulate(SplitOf(c, extent), ids, pts);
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

/* What the conversion reads of the grid's arrays: the points, the cells and
 * their types, a rectilinear grid's axes (the grid's own MTime moves on
 * without them changing, under ParaView: the pipeline touches structured
 * data's own MTime at every execution). */
vtkMTimeType GridTimeOf(vtkDataSet* g)
{
  vtkMTimeType t = 0;
  if (auto ps = vtkPointSet::SafeDownCast(g))
  {
    t = ps->GetPoints() ? ps->GetPoints()->GetMTime() : 0;
    t = std::max(t, ps->GetPoints() ? ps->GetPoints()->GetData()->GetMTime() : 0);
  }
  if (auto ug = vtkUnstructuredGrid::SafeDownCast(g))
  {
    t = std::max(t, ug->GetCells() ? ug->GetCells()->GetMTime() : 0);
    t = std::max(t, ug->GetCellTypesArray() ? ug->GetCellTypesArray()->GetMTime() : 0);
  }
  if (auto rg = vtkRectilinearGrid::SafeDownCast(g))
    for (vtkDataArray* axis : { rg->GetXCoordinates(), rg->GetYCoordinates(), rg->GetZCoordinates() })
      t = std::max(t, axis ? axis->GetMTime() : 0);
  return t;
}

std::string MissingPoint(size_t npoints)
{
  return "a cell refers to a point that does not exist (the ids must lie in [0, " +
    std::to_string(npoints) + ")): not sampled.";
}

/* The component the conversion reads: 0 of a one-component array. */
int ComponentRead(vtkDataArray* array, int component)
{
  return array->GetNumberOfComponents() == 1 ? 0 : component;
}
}

/* The cell types a grid holds, each once (an unstructured grid keeps them). */
static std::vector<unsigned char> DistinctCellTypes(vtkDataSet* grid)
{
  std::vector<unsigned char> distinct;
  if (auto ug = vtkUnstructuredGrid::SafeDownCast(grid))
  {
    vtkUnsignedCharArray* types = ug->GetDistinctCellTypesArray();
    for (vtkIdType i = 0; types && i < types->GetNumberOfTuples(); ++i)
      distinct.push_back(types->GetValue(i));
  }
  else
  {
    vtkNew<vtkCellTypes> types;
    grid->GetCellTypes(types);
    for (vtkIdType i = 0; i < types->GetNumberOfTypes(); ++i)
      distinct.push_back(types->GetCellType(i));
  }
  return distinct;
}

/* Structured data's cells are 3D when its extent is (a slab of image data
 * has quads or pixels); other grids say which types they hold. */
static bool Has3DCell(vtkDataSet* grid)
{
  int extent[6];
  if (vtkPBVRStructuredExtent(grid, extent))
    return vtkStructuredData::GetDataDimension(extent) == 3;
  const std::vector<unsigned char> distinct = DistinctCellTypes(grid);
  return std::any_of(distinct.begin(), distinct.end(),
    [](unsigned char type) { return vtkCellTypes::GetDimension(type) == 3; });
}

vtkDataSet* vtkPBVRSampledGrid(vtkDataObject* data, bool alone)
{
  auto grid = vtkDataSet::SafeDownCast(data);
  if (!grid || vtkPolyData::SafeDownCast(grid))
    return nullptr;
  return alone || grid->GetNumberOfCells() == 0 || Has3DCell(grid) ? grid : nullptr;
}

bool vtkPBVRKeptMesh::MadeFrom(const vtkPBVRMeshSource& s) const
{
  const bool carriedSame = this->CarriedArray == s.Carried &&
    (!s.Carried ||
      (this->CarriedTime == s.Carried->GetMTime() &&
        this->CarriedComponent == ComponentRead(s.Carried, s.CarriedComponent) &&
        this->CarriedCells == s.CarriedCells));
  return this->Grid == s.Grid && this->GridTime == GridTimeOf(s.Grid) &&
    this->Made.Shape == vtkPBVRStructureOf(s.Grid) && this->Array == s.Array &&
    this->ArrayTime == s.Array->GetMTime() && this->Component == ComponentRead(s.Array, s.Component) &&
    this->CellScalars == s.CellScalars && carriedSame;
}

/* Whether the grid has a cell that vtkPBVRHigherOrderCells subdivides
 * (only unstructured grids hold them). */
static bool HasHigherOrderCell(vtkDataSet* grid)
{
  if (!vtkUnstructuredGrid::SafeDownCast(grid))
    return false;
  const std::vector<unsigned char> distinct = DistinctCellTypes(grid);
  return std::any_of(distinct.begin(), distinct.end(), vtkPBVRHigherOrderCells::Splits);
}

/* The tets: a tets-only grid's 64-bit connectivity borrowed as it stands
 * (shared points only), else converted; with OwnPoints, `source` gets the
 * input cell of each tet. Higher-order cells are subdivided, their new
 * points interpolating the point arrays (KeepNewPoints). */
bool vtkPBVRKeptMesh::ConvertCells(
  const vtkPBVRMeshSource& s, std::vector<vtkIdType>& source, std::string& error)
{
  vtkDataSet* grid = s.Grid;
  const bool ownPoints = this->OwnPoints;
  auto unstructured = vtkUnstructuredGrid::SafeDownCast(grid);
  vtkTypeInt64Array* conn = vtkTypeInt64Array::SafeDownCast(
    unstructured && unstructured->GetCells() ? unstructured->GetCells()->GetConnectivityArray()
                                             : nullptr);
  if (!ownPoints && conn && vtkPBVRAllTets(unstructured))
  {
    this->Borrowed[2] = conn;
    this->Mesh.tets = reinterpret_cast<const int64_t*>(conn->GetPointer(0)); /* both 64-bit */
    this->Mesh.ncells = static_cast<size_t>(grid->GetNumberOfCells());
    return true;
  }
  const vtkIdType npoints = grid->GetNumberOfPoints();
  std::unique_ptr<vtkPBVRHigherOrderCells> refiner;
  if (HasHigherOrderCell(grid))
  {
    if (!s.CellScalars)
      ScalarValues(s.Array, s.Component, this->Scalars);
    if (s.Carried && !s.CarriedCells)
      ScalarValues(s.Carried, s.CarriedComponent, this->Carried);
    refiner.reset(new vtkPBVRHigherOrderCells(npoints,
      this->Scalars.empty() ? nullptr : this->Scalars.data(),
      this->Carried.empty() ? nullptr : this->Carried.data()));
  }
  const bool converted =
    LinearTets(grid, this->Tets, ownPoints ? &source : nullptr, this->Skipped, refiner.get());
  const int64_t all = npoints + (refiner ? static_cast<int64_t>(refiner->Points.size() / 3) : 0);
  if (!converted ||
    std::any_of(this->Tets.begin(), this->Tets.end(), [all](int64_t id) { return id < 0 || id >= all; }))
  {
    error = MissingPoint(static_cast<size_t>(npoints));
    return false;
  }
  this->Mesh.ncells = this->Tets.size() / 4;
  this->Refined = refiner && !refiner->Points.empty();
  if (this->Refined)
    this->KeepNewPoints(grid, *refiner);
  else /* nothing new: the arrays are borrowed */
  {
    this->Scalars.clear();
    this->Carried.clear();
  }
  return true;
}

/* The new points of higher-order cells, numbered after the grid's: the
 * grid's points copied and the new ones appended, and so each point array
 * (read into Scalars and Carried by ConvertCells): the mesh owns them. */
void vtkPBVRKeptMesh::KeepNewPoints(vtkDataSet* grid, vtkPBVRHigherOrderCells& refiner)
{
  const vtkIdType n = grid->GetNumberOfPoints();
  this->Points.resize(3 * static_cast<size_t>(n));
  for (vtkIdType i = 0; i < n; ++i)
    grid->GetPoint(i, &this->Points[3 * i]);
  this->Points.insert(this->Points.end(), refiner.Points.begin(), refiner.Points.end());
  this->Scalars.insert(this->Scalars.end(), refiner.Scalars.begin(), refiner.Scalars.end());
  this->Carried.insert(this->Carried.end(), refiner.Carried.begin(), refiner.Carried.end());
}

/* Cell data, constant per cell: each tet gets four points of its own, each
 * array's value there its cell's (cell data) or its point's (point data). */
void vtkPBVRKeptMesh::OwnPointsPerTet(const vtkPBVRMeshSource& s, const std::vector<vtkIdType>& source)
{
  const size_t ntets = this->Mesh.ncells;
  /* Each array's values: a point array's as KeepNewPoints extended it to
   * higher-order cells' new points, or read here. */
  std::vector<double> values, carried, points;
  values.swap(this->Scalars);
  carried.swap(this->Carried);
  points.swap(this->Points); /* the grid's and the new points, or none */
  if (values.empty())
    ScalarValues(s.Array, s.Component, values);
  if (s.Carried && carried.empty())
    ScalarValues(s.Carried, s.CarriedComponent, carried);
  this->Points.resize(12 * ntets);
  this->Scalars.resize(4 * ntets);
  this->Carried.resize(s.Carried ? 4 * ntets : 0);
  std::vector<int64_t> own(4 * ntets);
  for (size_t t = 0; t < ntets; ++t)
    for (int k = 0; k < 4; ++k)
    {
      const vtkIdType point = this->Tets[4 * t + k];
      double x[3];
      if (points.empty())
        s.Grid->GetPoint(point, x);
      else
        std::copy(&points[3 * point], &points[3 * point] + 3, x);
      std::copy(x, x + 3, &this->Points[3 * (4 * t + k)]);
      this->Scalars[4 * t + k] = values[s.CellScalars ? source[t] : point];
      if (s.Carried)
        this->Carried[4 * t + k] = carried[s.CarriedCells ? source[t] : point];
      own[4 * t + k] = static_cast<int64_t>(4 * t + k);
    }
  this->Tets.swap(own);
  this->Mesh.npoints = 4 * ntets;
  this->Mesh.points = this->Points.data();
  this->Mesh.points_type = PBVR_FLOAT64;
}

/* Point scalars: the grid's float32 or float64 points as they are, others
 * (and the implicit points of image data and rectilinear grids) converted;
 * those of a grid with higher-order cells are already the mesh's own. */
void vtkPBVRKeptMesh::BorrowPoints(vtkDataSet* grid)
{
  if (!this->Points.empty())
  {
    this->Mesh.npoints = this->Points.size() / 3;
    this->Mesh.points = this->Points.data();
    this->Mesh.points_type = PBVR_FLOAT64;
    return;
  }
  auto pointSet = vtkPointSet::SafeDownCast(grid);
  vtkDataArray* pts = pointSet && pointSet->GetPoints() ? pointSet->GetPoints()->GetData() : nullptr;
  this->Mesh.npoints = static_cast<size_t>(grid->GetNumberOfPoints());
  this->Borrowed[0] = vtkFloatArray::SafeDownCast(pts) || vtkDoubleArray::SafeDownCast(pts) ? pts : nullptr;
  if (auto f = vtkFloatArray::SafeDownCast(pts))
  {
    this->Mesh.points = f->GetPointer(0);
    this->Mesh.points_type = PBVR_FLOAT32;
  }
  else if (auto d = vtkDoubleArray::SafeDownCast(pts))
  {
    this->Mesh.points = d->GetPointer(0);
    this->Mesh.points_type = PBVR_FLOAT64;
  }
  else
  {
    this->Points.resize(3 * this->Mesh.npoints);
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
      grid->GetPoint(i, &this->Points[3 * i]);
    this->Mesh.points = this->Points.data();
    this->Mesh.points_type = PBVR_FLOAT64;
  }
}

void vtkPBVRKeptMesh::BorrowValues(vtkDataArray* array, int component, std::vector<double>& own,
  vtkSmartPointer<vtkDataArray>& borrowed, const void*& data, pbvr_type& type)
{
  const bool one = array->GetNumberOfComponents() == 1;
  if (!own.empty())
  {
    data = own.data();
    type = PBVR_FLOAT64;
  }
  else if (one && vtkFloatArray::SafeDownCast(array))
  {
    borrowed = array;
    data = vtkFloatArray::SafeDownCast(array)->GetPointer(0);
    type = PBVR_FLOAT32;
  }
  else if (one && vtkDoubleArray::SafeDownCast(array))
  {
    borrowed = array;
    data = vtkDoubleArray::SafeDownCast(array)->GetPointer(0);
    type = PBVR_FLOAT64;
  }
  else
  {
    ScalarValues(array, component, own);
    data = own.data();
    type = PBVR_FLOAT64;
  }
}

void vtkPBVRKeptMesh::ReadArrays(const vtkPBVRMeshSource& s)
{
  BorrowValues(s.Array, s.Component, this->Scalars, this->Borrowed[1], this->Mesh.scalars,
    this->Mesh.scalars_type);
  if (s.Carried)
    BorrowValues(s.Carried, s.CarriedComponent, this->Carried, this->Borrowed[3], this->Mesh.carried,
      this->Mesh.carried_type);
}

void vtkPBVRKeptMesh::Remember(const vtkPBVRMeshSource& s, const vtkPBVRMeshStructure& made)
{
  this->Grid = s.Grid;
  this->GridTime = GridTimeOf(s.Grid);
  this->Made = made;
  this->Array = s.Array;
  this->ArrayTime = s.Array->GetMTime();
  this->Component = ComponentRead(s.Array, s.Component);
  this->CellScalars = s.CellScalars;
  this->CarriedArray = s.Carried;
  this->CarriedTime = s.Carried ? s.Carried->GetMTime() : 0;
  this->CarriedComponent = s.Carried ? ComponentRead(s.Carried, s.CarriedComponent) : 0;
  this->CarriedCells = s.Carried && s.CarriedCells;
}

std::unique_ptr<vtkPBVRKeptMesh> vtkPBVRKeptMesh::Make(
  const vtkPBVRMeshSource& s, vtkPBVRMeshStructure made, int threads, std::string& error)
{
  auto m = std::unique_ptr<vtkPBVRKeptMesh>(new vtkPBVRKeptMesh);
  m->Remember(s, made);
  m->OwnPoints = s.CellScalars || m->CarriedCells;
  std::vector<vtkIdType> source; /* the input cell of each tet */
  if (!m->ConvertCells(s, source, error))
    return nullptr;
  if (!m->OwnPoints && !m->Refined && !m->Made.Hashed) /* what a later grid is compared with */
    m->Made.HashArrays(s.Grid, threads);
  if (m->OwnPoints)
    m->OwnPointsPerTet(s, source);
  else
    m->BorrowPoints(s.Grid);
  m->ReadArrays(s);
  if (!m->Borrowed[2])
    m->Mesh.tets = m->Tets.data();
  m->Mesh.cell_keys = nullptr; /* keys from point coordinates: partition-independent */
  const int err = pbvr_mesh_index_build(&m->Index, &m->Mesh, threads);
  if (err != PBVR_OK)
  {
    error = err == PBVR_ERR_MESH ? MissingPoint(m->Mesh.npoints)
                                 : std::string("sampling failed: ") + pbvr_strerror(err);
    return nullptr;
  }
  m->Mesh.index = &m->Index;
  return m;
}

const float* vtkPBVRKeptMesh::PointGradients(int threads)
{
  if (this->OwnPoints || this->Mesh.npoints == 0)
    return nullptr;
  if (this->Gradients.empty())
  {
    this->Gradients.resize(3 * this->Mesh.npoints);
    if (pbvr_point_gradients(&this->Mesh, threads, this->Gradients.data()) != PBVR_OK)
      this->Gradients.clear(); /* ids were checked with the index: memory */
  }
  return this->Gradients.empty() ? nullptr : this->Gradients.data();
}

vtkPBVRKeptMesh* vtkPBVRKeptMeshes::For(size_t block, const vtkPBVRMeshSource& source, int threads,
  vtkPBVRMeshUse& use, std::string& error)
{
  if (this->Meshes.size() <= block)
    this->Meshes.resize(block + 1);
  std::unique_ptr<vtkPBVRKeptMesh>& slot = this->Meshes[block];
  use = vtkPBVRMeshUse::Reused;
  if (slot && slot->MadeFrom(source))
    return slot.get();
  vtkPBVRMeshStructure now = vtkPBVRMeshStructure::Of(source.Grid);
  use = vtkPBVRMeshUse::StructureKept;
  if (slot && slot->KeepStructure(source, now, threads))
    return slot.get();
  use = vtkPBVRMeshUse::Converted;
  slot.reset(); /* its memory first */
  slot = vtkPBVRKeptMesh::Make(source, now, threads, error);
  return slot.get();
}
