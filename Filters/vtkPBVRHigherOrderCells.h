/* A higher-order 3D cell (quadratic, Lagrange or Bezier, of the orders VTK
 * gives them) as linear tetrahedra, for the core, which samples a linear
 * scalar per tet exactly.
 *
 * The cell's parametric domain (the unit cube of the hexahedra; the
 * reference tet; the wedge's triangle times [0, 1]; the pyramid's) is split
 * into a few parametric tets, and each of those into n^3 tets by the
 * uniform (Kuhn, or Freudenthal) subdivision at level n: a tet with corners
 * P0..P3 is the image of {n >= y1 >= y2 >= y3 >= 0}, ξ = P0 + (y1/n)(P1 - P0)
 * + (y2/n)(P2 - P1) + (y3/n)(P3 - P2), and its sub-tets are the lattice's
 * unit cubes cut along their diagonal, those inside. At every lattice point
 * ξ the cell's own map (vtkCell::EvaluateLocation) gives the point x(ξ) and
 * its interpolation functions w_i(ξ) the sampled scalar Σ w_i s_i: the
 * sub-tets' corners lie on the curved cell and carry its field exactly, and
 * inside a sub-tet the core samples the linear interpolant of its four
 * values. What is left is that interpolant's error, O((h/n)^2 f''), and the
 * chords of a curved cell, O((h/n)^2 x''), h the cell's size.
 *
 * The level is chosen per cell, a multiple m p of its order p (2 for the
 * quadratic cells): at level p (the nodes of a Lagrange cell), the gap
 * between the cell and the chord at the middle of every sub-tet edge is
 * measured, for the field against FIELD_TOLERANCE times the grid's range of
 * the scalar and for the point against GEOMETRY_TOLERANCE times the edge's
 * length; gaps shrink as 1 / m^2, so m is the least that brings the largest
 * within both, at most MOST_SUBDIVISIONS and a level of MOST_LEVEL. A cell
 * whose field and shape are nearly linear over its node spacing is split at
 * its nodes alone (m = 1: no new point for an interpolating cell; by the
 * cell's own vtkCell::Triangulate where that is such a split).
 *
 * A lattice point that is one of the cell's nodes (an interpolating cell's,
 * not a Bezier control point) is that node, shared with the cell's
 * neighbours; the others are new points, numbered from the grid's point
 * count, shared between the cell's own sub-tets. */
#ifndef vtkPBVRHigherOrderCells_h
#define vtkPBVRHigherOrderCells_h

#include "vtkType.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

class vtkCell;

class vtkPBVRHigherOrderCells
{
public:
  /* The gaps allowed: one step of a 256-colour map over the scalar's range;
   * a hundredth of the sub-tet's edge. */
  static constexpr double FIELD_TOLERANCE = 1.0 / 256;
  static constexpr double GEOMETRY_TOLERANCE = 0.01;
  static constexpr int MOST_SUBDIVISIONS = 4; /* m */
  static constexpr int MOST_LEVEL = 16;       /* n = m p */

  /* `npoints`: the grid's points; `scalars`: the sampled scalar at each of
   * them, or nullptr (cell scalars: the new points get none, and the level
   * follows the shape alone); `carried`: a second point array the new
   * points interpolate alike (the particles' colour array), or nullptr. */
  vtkPBVRHigherOrderCells(vtkIdType npoints, const double* scalars, const double* carried = nullptr);

  /* Whether cells of `type` are split here: the non-linear 3D types whose
   * parametric domain is known. */
  static bool Splits(int type);
  /* A cell's order: the largest of its axes', 2 for the quadratic cells. */
  static int OrderOf(vtkCell* cell);
  /* The level the cell is subdivided at; 0 for a type not split here or a
   * cell of order 1 (a linear cell, split by vtkCell::Triangulate). */
  int LevelOf(vtkCell* cell);
  /* Appends the cell's sub-tets (4 point ids each) to `tets`; returns their
   * number, 0 where LevelOf is, and at level p (m = 1) for the types whose
   * vtkCell::Triangulate is a split at their nodes (quadratic tetra,
   * hexahedron, wedge, pyramid; Lagrange cells): the caller splits those so,
   * into fewer tets (8 for a quadratic tet, 22 for a quadratic hexahedron). */
  size_t Append(vtkCell* cell, std::vector<int64_t>& tets);

  /* The new points, 3 doubles each, their scalars and carried values
   * (where given). */
  std::vector<double> Points, Scalars, Carried;
  /* The cells split, by level. */
  std::map<int, size_t> Levels;

private:
  using Lattice = std::vector<std::array<int, 12>>; /* each sub-tet's 4 y */
  const Lattice& SubTets(int n);
  static std::vector<std::array<double, 12>> DomainTets(vtkCell* cell);
  double Gap(vtkCell* cell, const std::vector<std::array<double, 12>>& domain, int n);
  void Evaluate(vtkCell* cell, const double pc[3], double x[3], double& f);
  double Interpolate(vtkCell* cell, const double* values) const;
  int64_t PointAt(vtkCell* cell, const double pc[3], int n);
  void ShareNodes(vtkCell* cell, int n);

  vtkIdType GridPoints;
  const double* GridScalars;
  const double* GridCarried;
  double Range = 0.0; /* of the grid's scalars */
  std::map<int, Lattice> Lattices;
  std::unordered_map<uint64_t, int64_t> Seen; /* this cell's points, by parametric key */
  std::vector<double> Weights;
};

#endif
