/* One block's mesh as the sampling core reads it (Filters/Core/pbvr_mesh.h):
 * its points, the scalar to sample at each point, its cells as linear
 * tetrahedra, and the index that lets a run skip cells outside the transfer
 * function's support or the view. Kept between executions: what it was made
 * from is remembered, and an execution on the same grid and array, unchanged
 * since (a transfer-function edit, a camera move), reuses it. A new grid
 * with the same points and cells (a time step of a static mesh, which a
 * reader hands as a new grid; vtkPBVRKeptMeshStructure.h tells it) keeps
 * the structure: the tets, the points and the index's point keys and chunk
 * boxes; the arrays are read again (borrowed anew, the old grid's
 * released), the index's ranges recomputed and the gradients dropped.
 * Limit: a mesh whose points are its own because an array is cell data or
 * because higher-order cells added points (which interpolate the arrays)
 * is converted again.
 *
 * Arrays are borrowed from VTK where their layout is the core's (float32 or
 * float64 points and one-component scalars, a tets-only grid's 64-bit
 * connectivity), and held so that they stay valid; everything else is
 * converted into vectors of its own (the points of image data and
 * rectilinear grids, which have no point array). Cell scalars give each tet
 * four points of its own, all with the cell's value (constant per cell).
 * Quadratic, Lagrange and Bezier cells are subdivided by
 * vtkPBVRHigherOrderCells, whose new points follow the grid's (the mesh then
 * owns its points and point arrays, copied); other 3D cells are split by
 * their own vtkCell::Triangulate; the hexahedra
 * and voxels of structured data (image data, rectilinear and structured
 * grids) alternate between its two 5-tet splits by the parity of i + j + k,
 * as ParaView's Tetrahedralize does, so that neighbours share their face
 * diagonals; 0D to 2D cells are skipped and counted. The points' gradients of the scalar (pbvr_gradient.h), for
 * smooth normals, are computed the first time they are asked for and kept
 * with the mesh; cell scalars have none (each tet's points are its own, its
 * value constant: their particles keep the cell's normal).
 *
 * A second array (optional, Carried: the colour array when colour and
 * density come from different arrays) is what each particle carries, read
 * as the scalars are (borrowed or converted, a component or the magnitude);
 * when either array is cell data every tet has points of its own, each
 * array's value there its cell's or its point's. */
#ifndef vtkPBVRKeptMesh_h
#define vtkPBVRKeptMesh_h

#include "vtkPBVRKeptMeshStructure.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

extern "C"
{
#include "pbvr_mesh.h"
}

#include <memory>
#include <string>
#include <vector>

class vtkDataArray;
class vtkDataObject;
class vtkDataSet;
class vtkPBVRHigherOrderCells;

/* The grid of `data` to sample: a data set other than polydata (the
 * particles of the PBVR filter, shown as they are, or surfaces) that has a
 * 3D cell or no cell at all (an empty block's output is empty); nullptr
 * otherwise. `alone`: the input itself, not a tree's leaf, whose 0D to 2D
 * cells are then skipped and counted rather than the grid refused. */
vtkDataSet* vtkPBVRSampledGrid(vtkDataObject* data, bool alone);

/* What a block's mesh is made from: a grid (an unstructured grid, image
 * data, a rectilinear or structured grid) and the array sampled on it. */
struct vtkPBVRMeshSource
{
  vtkDataSet* Grid = nullptr;
  vtkDataArray* Array = nullptr;
  int Component = -1;       /* of a vector array; -1 (or past its components): its magnitude */
  bool CellScalars = false; /* the array is cell data */
  vtkDataArray* Carried = nullptr; /* what each particle carries instead of its sampled value */
  int CarriedComponent = -1;
  bool CarriedCells = false;
};

/* How an execution had a block's mesh: converted, the kept one as it was,
 * or the kept one's structure with its arrays read again. */
enum class vtkPBVRMeshUse
{
  Converted = 0,
  Reused = 1,
  StructureKept = 2
};

struct vtkPBVRKeptMesh
{
  pbvr_mesh Mesh{};
  pbvr_mesh_index Index{};
  vtkIdType Skipped = 0; /* 0D, 1D and 2D cells */

  /* The mesh of `source` (with its index), or nullptr with `error` set;
   * `made` is vtkPBVRMeshStructure::Of its grid, hashed here if not yet. */
  static std::unique_ptr<vtkPBVRKeptMesh> Make(const vtkPBVRMeshSource& source,
    vtkPBVRMeshStructure made, int threads, std::string& error);
  /* Whether it was made from `source`, neither changed since. */
  bool MadeFrom(const vtkPBVRMeshSource& source) const;
  /* Whether `source`'s grid (its structure `now`) has the points and cells
   * this mesh was made from: then its arrays are read in and true returned
   * (vtkPBVRKeptMeshStructure.cxx); false, unchanged or not, when the mesh
   * must be made again. */
  bool KeepStructure(const vtkPBVRMeshSource& source, vtkPBVRMeshStructure& now, int threads);
  /* The points' gradients, 3 floats a point, computed on the first call;
   * nullptr for cell scalars or when they could not be computed. */
  const float* PointGradients(int threads);

  vtkPBVRKeptMesh() = default;
  vtkPBVRKeptMesh(const vtkPBVRKeptMesh&) = delete;
  vtkPBVRKeptMesh& operator=(const vtkPBVRKeptMesh&) = delete;
  ~vtkPBVRKeptMesh() { pbvr_mesh_index_free(&this->Index); }

private:
  bool ConvertCells(const vtkPBVRMeshSource& s, std::vector<vtkIdType>& source, std::string& error);
  void KeepNewPoints(vtkDataSet* grid, vtkPBVRHigherOrderCells& refiner);
  void OwnPointsPerTet(const vtkPBVRMeshSource& s, const std::vector<vtkIdType>& source);
  void BorrowPoints(vtkDataSet* grid);
  /* The scalars and the carried array, borrowed or converted. */
  void ReadArrays(const vtkPBVRMeshSource& s);
  /* What it is made from now: `s`, whose grid's structure is `made`. */
  void Remember(const vtkPBVRMeshSource& s, const vtkPBVRMeshStructure& made);
  /* A one-component float32 or float64 array as it is (held in `borrowed`),
   * else converted into `own`; `own` already filled (points per tet) is used as it is. */
  static void BorrowValues(vtkDataArray* array, int component, std::vector<double>& own,
    vtkSmartPointer<vtkDataArray>& borrowed, const void*& data, pbvr_type& type);

  std::vector<double> Points, Scalars, Carried;
  std::vector<float> Gradients; /* empty until PointGradients */
  std::vector<int64_t> Tets;
  vtkSmartPointer<vtkDataArray> Borrowed[4]; /* points, scalars, connectivity, carried */
  /* What it was made from. */
  const void* Grid = nullptr;
  const void* Array = nullptr;
  const void* CarriedArray = nullptr;
  vtkMTimeType GridTime = 0, ArrayTime = 0, CarriedTime = 0;
  vtkPBVRMeshStructure Made; /* its grid's structure, hashed */
  int Component = 0, CarriedComponent = 0;
  bool CellScalars = false, CarriedCells = false;
  bool OwnPoints = false; /* each tet its own four points: an array is cell data */
  bool Refined = false;   /* new points of higher-order cells, the arrays interpolated there */
};

/* The kept meshes of every block, by block number. */
class vtkPBVRKeptMeshes
{
public:
  /* Block `block`'s mesh: the kept one when it was made from `source`, or
   * its structure with `source`'s arrays when its grid has the same points
   * and cells, else made anew (the old one released first); nullptr with
   * `error` set when the grid cannot be sampled. `use` tells which. */
  vtkPBVRKeptMesh* For(size_t block, const vtkPBVRMeshSource& source, int threads,
    vtkPBVRMeshUse& use, std::string& error);
  /* Keeps the first `blocks` (those of the input now). */
  void Resize(size_t blocks) { this->Meshes.resize(blocks); }
  /* The blocks, and block `block`'s kept mesh (nullptr: none kept). */
  size_t Size() const { return this->Meshes.size(); }
  vtkPBVRKeptMesh* At(size_t block) const { return this->Meshes[block].get(); }

private:
  std::vector<std::unique_ptr<vtkPBVRKeptMesh>> Meshes;
};

#endif
