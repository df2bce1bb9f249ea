/* What a kept mesh's structure was made from: enough of a grid to tell
 * whether a new grid has the same points and cells, so that a new time
 * step of a static mesh (a reader hands a new grid each step, its arrays
 * changed, its points and cells not) keeps the converted tets, the points
 * and the index's point keys and chunk boxes, and re-reads only the arrays
 * (vtkPBVRKeptMesh::KeepStructure).
 *
 * Compared, in this order: the kind of grid, its point and cell counts and
 * its shape (structured data's extent; image data's origin, spacing and
 * direction); then the arrays that the conversion reads: a point set's
 * points, an unstructured grid's connectivity, offsets (not of a grid of
 * tets alone, whose connectivity is read four ids a cell), cell types and
 * polyhedra's faces, a rectilinear grid's axes, and any grid's point and
 * cell ghost arrays (they blank structured cells). The same array objects,
 * their MTimes unchanged, need nothing more (the fast path); other arrays
 * are compared by a 64-bit hash of their type, sizes and bytes
 * (pbvr_hash.h: a change of one 8-byte word is always seen, other changes
 * are missed with odds of about 2^-64 per comparison). The hash of the
 * structure a mesh is made from is taken when it is made (its cost:
 * pbvr_hash.h, docs/static-mesh.md). Other data sets (an explicit
 * structured grid, say) are never found alike: they are converted again. */
#ifndef vtkPBVRKeptMeshStructure_h
#define vtkPBVRKeptMeshStructure_h

#include "vtkType.h"

#include <cstdint>
#include <vector>

class vtkDataSet;
class vtkUnstructuredGrid;

struct vtkPBVRMeshStructure
{
  int GridType = -1; /* VTK_UNSTRUCTURED_GRID, VTK_STRUCTURED_GRID, ...; -1: another kind */
  vtkIdType Points = 0, Cells = 0;
  std::vector<double> Shape;       /* vtkPBVRStructureOf */
  std::vector<const void*> Arrays; /* the arrays read, in order (nullptr: absent); not held */
  std::vector<vtkMTimeType> Times; /* and their MTimes */
  uint64_t Hash = 0;
  bool Hashed = false;

  /* Everything of `grid` but the hash. */
  static vtkPBVRMeshStructure Of(vtkDataSet* grid);
  /* The hash of `grid`'s arrays (the one Of was given), with `threads`. */
  void HashArrays(vtkDataSet* grid, int threads);
  /* Whether `now` (Of `grid`) has this structure: kind, counts and shape,
   * then the same arrays unchanged, else the hashes (now's taken here). */
  bool Matches(vtkPBVRMeshStructure& now, vtkDataSet* grid, int threads) const;
};

/* Whether every cell is a linear tet: then the connectivity is the core's
 * tet list as it stands, four ids a cell, and the offsets are not read. */
bool vtkPBVRAllTets(vtkUnstructuredGrid* grid);

/* The point extent of structured data (image data, a rectilinear or
 * structured grid); false for other data sets. */
bool vtkPBVRStructuredExtent(vtkDataSet* grid, int extent[6]);

/* What the conversion reads of structured data by value: its extent, and
 * image data's origin, spacing and direction; empty for other data sets. */
std::vector<double> vtkPBVRStructureOf(vtkDataSet* grid);

#endif
