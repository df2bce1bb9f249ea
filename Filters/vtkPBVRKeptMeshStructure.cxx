/* A kept mesh's structure (vtkPBVRKeptMeshStructure.h) and the kept mesh
 * re-reading its arrays on the same structure (vtkPBVRKeptMesh::KeepStructure);
 * the rest of the kept mesh: vtkPBVRKeptMesh.cxx. */
#include "vtkPBVRKeptMeshStructure.h"
#include "vtkPBVRKeptMesh.h"

#include "vtkCellArray.h"
#include "vtkDataArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkMatrix3x3.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkTypeInt64Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

extern "C"
{
#include "pbvr_error.h"
#include "pbvr_hash.h"
}

namespace
{
/* The kinds of grid whose structure is compared; -1 for others. */
int GridTypeOf(vtkDataSet* g)
{
  if (vtkUnstructuredGrid::SafeDownCast(g))
    return VTK_UNSTRUCTURED_GRID;
  if (vtkStructuredGrid::SafeDownCast(g))
    return VTK_STRUCTURED_GRID;
  if (vtkRectilinearGrid::SafeDownCast(g))
    return VTK_RECTILINEAR_GRID;
  if (vtkImageData::SafeDownCast(g))
    return VTK_IMAGE_DATA;
  return -1;
}

/* The arrays the conversion reads of `g`, in a fixed order (nullptr where
 * a kind of grid has none or this one lacks it); with `read` false, also
 * those it holds but does not read (a grid of tets' offsets), as the fast
 * path compares them. */
std::vector<vtkDataArray*> ArraysOf(vtkDataSet* g, bool read)
{
  std::vector<vtkDataArray*> arrays;
  auto ps = vtkPointSet::SafeDownCast(g);
  arrays.push_back(ps && ps->GetPoints() ? ps->GetPoints()->GetData() : nullptr);
  auto ug = vtkUnstructuredGrid::SafeDownCast(g);
  vtkCellArray* cells = ug ? ug->GetCells() : nullptr;
  arrays.push_back(cells ? cells->GetConnectivityArray() : nullptr);
  const bool offsetsRead = !read || !ug || !vtkPBVRAllTets(ug);
  arrays.push_back(cells && offsetsRead ? cells->GetOffsetsArray() : nullptr);
  arrays.push_back(ug ? ug->GetCellTypesArray() : nullptr);
  arrays.push_back(ug ? ug->GetFaces() : nullptr);
  arrays.push_back(ug ? ug->GetFaceLocations() : nullptr);
  auto rg = vtkRectilinearGrid::SafeDownCast(g);
  arrays.push_back(rg ? rg->GetXCoordinates() : nullptr);
  arrays.push_back(rg ? rg->GetYCoordinates() : nullptr);
  arrays.push_back(rg ? rg->GetZCoordinates() : nullptr);
  arrays.push_back(g->GetPointGhostArray());
  arrays.push_back(g->GetCellGhostArray());
  return arrays;
}

/* One array into hash h: its type and sizes, then its values' bytes (an
 * array of another memory layout read as doubles first). */
uint64_t HashArray(uint64_t h, vtkDataArray* a, int threads)
{
  if (!a)
    return pbvr_hash_combine(h, 0);
  const vtkIdType tuples = a->GetNumberOfTuples();
  const int components = a->GetNumberOfComponents();
  h = pbvr_hash_combine(h, static_cast<uint64_t>(a->GetDataType()) + 1);
  h = pbvr_hash_combine(h, static_cast<uint64_t>(components));
  h = pbvr_hash_combine(h, static_cast<uint64_t>(tuples));
  const size_t values = static_cast<size_t>(tuples) * static_cast<size_t>(components);
  if (a->HasStandardMemoryLayout())
    return pbvr_hash_bytes(values ? a->GetVoidPointer(0) : nullptr,
      values * static_cast<size_t>(a->GetDataTypeSize()), h, threads);
  std::vector<double> copy(values);
  for (size_t i = 0; i < values; ++i)
    copy[i] = a->GetComponent(static_cast<vtkIdType>(i / components), static_cast<int>(i % components));
  return pbvr_hash_bytes(copy.data(), sizeof(double) * values, h, threads);
}
}

bool vtkPBVRAllTets(vtkUnstructuredGrid* grid)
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

bool vtkPBVRStructuredExtent(vtkDataSet* grid, int extent[6])
{
  if (auto image = vtkImageData::SafeDownCast(grid))
    image->GetExtent(extent);
  else if (auto rectilinear = vtkRectilinearGrid::SafeDownCast(grid))
    rectilinear->GetExtent(extent);
  else if (auto structured = vtkStructuredGrid::SafeDownCast(grid))
    structured->GetExtent(extent);
  else
    return false;
  return true;
}

std::vector<double> vtkPBVRStructureOf(vtkDataSet* g)
{
  int extent[6];
  if (!vtkPBVRStructuredExtent(g, extent))
    return {};
  std::vector<double> structure(extent, extent + 6);
  if (auto image = vtkImageData::SafeDownCast(g))
  {
    structure.insert(structure.end(), image->GetOrigin(), image->GetOrigin() + 3);
    structure.insert(structure.end(), image->GetSpacing(), image->GetSpacing() + 3);
    const double* direction = image->GetDirectionMatrix()->GetData();
    structure.insert(structure.end(), direction, direction + 9);
  }
  return structure;
}

vtkPBVRMeshStructure vtkPBVRMeshStructure::Of(vtkDataSet* grid)
{
  vtkPBVRMeshStructure s;
  s.GridType = GridTypeOf(grid);
  s.Points = grid->GetNumberOfPoints();
  s.Cells = grid->GetNumberOfCells();
  s.Shape = vtkPBVRStructureOf(grid);
  for (vtkDataArray* a : ArraysOf(grid, false))
  {
    s.Arrays.push_back(a);
    s.Times.push_back(a ? a->GetMTime() : 0);
  }
  return s;
}

void vtkPBVRMeshStructure::HashArrays(vtkDataSet* grid, int threads)
{
  uint64_t h = pbvr_hash_combine(0, static_cast<uint64_t>(this->GridType + 1));
  for (vtkDataArray* a : ArraysOf(grid, true))
    h = HashArray(h, a, threads);
  this->Hash = h;
  this->Hashed = true;
}

bool vtkPBVRMeshStructure::Matches(vtkPBVRMeshStructure& now, vtkDataSet* grid, int threads) const
{
  if (this->GridType < 0 || !this->Hashed || now.GridType != this->GridType ||
    now.Points != this->Points || now.Cells != this->Cells || now.Shape != this->Shape)
    return false;
  if (now.Arrays == this->Arrays && now.Times == this->Times)
  {
    now.Hash = this->Hash; /* the same arrays, unchanged: no need to read them */
    now.Hashed = true;
    return true;
  }
  if (!now.Hashed)
    now.HashArrays(grid, threads);
  return now.Hash == this->Hash;
}

/* The same structure: the tets, the points and the index's point keys and
 * chunk boxes kept; what was borrowed of the structure is borrowed again
 * from the new grid (its byte-identical arrays; the old grid's are
 * released), the arrays re-read, the index's ranges recomputed, the
 * gradients dropped. Not for points of the mesh's own (cell data, or new
 * points of higher-order cells, which interpolate the arrays). */
bool vtkPBVRKeptMesh::KeepStructure(
  const vtkPBVRMeshSource& s, vtkPBVRMeshStructure& now, int threads)
{
  const bool ownPoints = s.CellScalars || (s.Carried && s.CarriedCells);
  if (this->OwnPoints || this->Refined || ownPoints || !this->Made.Matches(now, s.Grid, threads))
    return false;
  if (this->Borrowed[2])
  {
    auto ug = vtkUnstructuredGrid::SafeDownCast(s.Grid);
    auto conn = vtkTypeInt64Array::SafeDownCast(ug->GetCells()->GetConnectivityArray());
    if (!conn) /* the hash says it is: never so */
      return false;
    this->Borrowed[2] = conn;
    this->Mesh.tets = reinterpret_cast<const int64_t*>(conn->GetPointer(0));
  }
  if (this->Borrowed[0])
    this->BorrowPoints(s.Grid);
  this->Scalars.clear();
  this->Carried.clear();
  this->Borrowed[1] = nullptr;
  this->Borrowed[3] = nullptr;
  this->Mesh.carried = nullptr;
  this->ReadArrays(s);
  std::vector<float>().swap(this->Gradients);
  this->Mesh.index = nullptr;
  if (pbvr_mesh_index_update_ranges(&this->Index, &this->Mesh, threads) != PBVR_OK)
    return false; /* converted again, which reports what is wrong */
  this->Mesh.index = &this->Index;
  this->Remember(s, now);
  return true;
}
