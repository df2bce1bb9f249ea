#include "vtkPBVRHigherOrderCells.h"

#include "vtkCell.h"
#include "vtkCellType.h"
#include "vtkGenericCell.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkHigherOrderTetra.h"
#include "vtkHigherOrderWedge.h"
#include "vtkIdList.h"

#include <algorithm>
#include <cmath>

namespace
{
/* How a family's parametric domain is split into tets: corner numbers into
 * the cell's own parametric coordinates (its first nodes are its corners),
 * or, for the pyramids whose functions collapse the unit cube's top face
 * onto the apex, into the unit cube's corners. */
enum Domain
{
  NONE,
  HEXAHEDRON, /* the unit cube, its corners the cell's first 8 nodes */
  TETRAHEDRON,
  WEDGE,
  COLLAPSED_CUBE, /* the unit cube itself (VTK_QUADRATIC_PYRAMID) */
  PYRAMID         /* the pyramid of the cell's 5 corners */
};

/* The cube's 6 tets around its diagonal from corner 0 to corner 6 (VTK's
 * hexahedron numbering): at every level their subdivisions together are the
 * lattice's cubes, each split the same way, so they fit face to face. */
const int CubeTets[6][4] = { { 0, 1, 2, 6 }, { 0, 1, 5, 6 }, { 0, 3, 2, 6 }, { 0, 3, 7, 6 },
  { 0, 4, 5, 6 }, { 0, 4, 7, 6 } };
const int TetTets[1][4] = { { 0, 1, 2, 3 } };
const int WedgeTets[3][4] = { { 0, 1, 2, 3 }, { 1, 2, 3, 4 }, { 2, 3, 4, 5 } };
const int PyramidTets[2][4] = { { 0, 1, 2, 4 }, { 0, 2, 3, 4 } };
const double UnitCube[8 * 3] = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };

Domain DomainOf(int type)
{
  switch (type)
  {
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_TRIQUADRATIC_HEXAHEDRON:
    case VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    case VTK_BEZIER_HEXAHEDRON:
      return HEXAHEDRON;
    case VTK_QUADRATIC_TETRA:
    case VTK_LAGRANGE_TETRAHEDRON:
    case VTK_BEZIER_TETRAHEDRON:
      return TETRAHEDRON;
    case VTK_QUADRATIC_WEDGE:
    case VTK_QUADRATIC_LINEAR_WEDGE:
    case VTK_BIQUADRATIC_QUADRATIC_WEDGE:
    case VTK_LAGRANGE_WEDGE:
    case VTK_BEZIER_WEDGE:
      return WEDGE;
    case VTK_QUADRATIC_PYRAMID:
      return COLLAPSED_CUBE;
    case VTK_TRIQUADRATIC_PYRAMID:
      return PYRAMID;
    default:
      return NONE;
  }
}

/* A point's key on the lattice of spacing 1 / (2n) in parametric space (the
 * wedge's and pyramid's corners lie on halves): 21 bits a coordinate. False
 * when the point is off that lattice (a node between its points). */
bool KeyOf(const double pc[3], int n, uint64_t& key)
{
  key = 0;
  for (int c = 0; c < 3; ++c)
  {
    const double scaled = pc[c] * 2 * n;
    const double rounded = std::round(scaled);
    if (std::fabs(scaled - rounded) > 1e-9 || rounded < 0 || rounded >= (1 << 21))
      return false;
    key = (key << 21) | static_cast<uint64_t>(rounded);
  }
  return true;
}
}

vtkPBVRHigherOrderCells::vtkPBVRHigherOrderCells(
  vtkIdType npoints, const double* scalars, const double* carried)
  : GridPoints(npoints)
  , GridScalars(scalars)
  , GridCarried(carried)
{
  if (scalars && npoints > 0)
  {
    const auto range = std::minmax_element(scalars, scalars + npoints);
    this->Range = *range.second - *range.first; /* NaN ends: 0, the shape alone decides */
    if (!(this->Range > 0.0 && std::isfinite(this->Range)))
      this->Range = 0.0;
  }
}

bool vtkPBVRHigherOrderCells::Splits(int type)
{
  return DomainOf(type) != NONE;
}

int vtkPBVRHigherOrderCells::OrderOf(vtkCell* cell)
{
  if (auto generic = vtkGenericCell::SafeDownCast(cell))
    cell = generic->GetRepresentativeCell();
  int order = 2; /* the quadratic cells */
  const int* axes = nullptr;
  if (auto hex = vtkHigherOrderHexahedron::SafeDownCast(cell))
    axes = hex->GetOrder();
  else if (auto wedge = vtkHigherOrderWedge::SafeDownCast(cell))
    axes = wedge->GetOrder();
  if (axes)
    order = std::max({ axes[0], axes[1], axes[2] });
  else if (auto tet = vtkHigherOrderTetra::SafeDownCast(cell))
    order = static_cast<int>(tet->GetOrder());
  return order;
}

/* The sub-tets of {n >= y1 >= y2 >= y3 >= 0}: from each lattice point a,
 * the 6 paths to a + (1, 1, 1) one unit step at a time, kept where all 4 of
 * their points are inside; n^3 of them. */
const vtkPBVRHigherOrderCells::Lattice& vtkPBVRHigherOrderCells::SubTets(int n)
{
  Lattice& lattice = this->Lattices[n];
  if (!lattice.empty())
    return lattice;
  static const int paths[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 },
    { 2, 1, 0 } };
  auto inside = [n](const int* y) { return n >= y[0] && y[0] >= y[1] && y[1] >= y[2] && y[2] >= 0; };
  for (int a1 = 0; a1 < n; ++a1)
    for (int a2 = 0; a2 <= a1; ++a2)
      for (int a3 = 0; a3 <= a2; ++a3)
        for (const int* path : paths)
        {
          std::array<int, 12> t{ a1, a2, a3 };
          bool in = true;
          for (int m = 1; m < 4 && in; ++m)
          {
            std::copy(&t[3 * (m - 1)], &t[3 * m], &t[3 * m]);
            ++t[3 * m + path[m - 1]];
            in = inside(&t[3 * m]);
          }
          if (in)
            lattice.push_back(t);
        }
  return lattice;
}

/* An interpolating cell's nodes on the lattice are the grid's own points. */
void vtkPBVRHigherOrderCells::ShareNodes(vtkCell* cell, int n)
{
  const int type = cell->GetCellType();
  if (type == VTK_BEZIER_HEXAHEDRON || type == VTK_BEZIER_TETRAHEDRON || type == VTK_BEZIER_WEDGE)
    return; /* control points, off the cell */
  const double* pc = cell->GetParametricCoords();
  const vtkIdType nodes = cell->GetNumberOfPoints();
  uint64_t key;
  for (vtkIdType i = 0; pc && i < nodes; ++i)
    if (KeyOf(pc + 3 * i, n, key))
      this->Seen.emplace(key, static_cast<int64_t>(cell->GetPointId(i)));
}

/* The cell's map and field at parametric coordinates `pc`. */
void vtkPBVRHigherOrderCells::Evaluate(vtkCell* cell, const double pc[3], double x[3], double& f)
{
  const vtkIdType nodes = cell->GetNumberOfPoints();
  this->Weights.resize(static_cast<size_t>(nodes));
  int subId = 0;
  cell->EvaluateLocation(subId, pc, x, this->Weights.data());
  f = this->GridScalars ? this->Interpolate(cell, this->GridScalars) : 0.0;
}

/* A point array at the point Evaluate last found, by the cell's weights there. */
double vtkPBVRHigherOrderCells::Interpolate(vtkCell* cell, const double* values) const
{
  double f = 0.0;
  for (vtkIdType i = 0; i < cell->GetNumberOfPoints(); ++i)
    f += this->Weights[i] * values[cell->GetPointId(i)];
  return f;
}

/* The point of parametric coordinates `pc`: a node or a point already made
 * for this cell, else a new one, where the cell maps pc, with its scalar. */
int64_t vtkPBVRHigherOrderCells::PointAt(vtkCell* cell, const double pc[3], int n)
{
  uint64_t key = 0;
  const bool keyed = KeyOf(pc, n, key);
  if (keyed)
  {
    auto found = this->Seen.find(key);
    if (found != this->Seen.end())
      return found->second;
  }
  double x[3], f;
  this->Evaluate(cell, pc, x, f);
  const int64_t id = static_cast<int64_t>(this->GridPoints) + static_cast<int64_t>(this->Points.size() / 3);
  this->Points.insert(this->Points.end(), x, x + 3);
  if (this->GridScalars)
    this->Scalars.push_back(f);
  if (this->GridCarried)
    this->Carried.push_back(this->Interpolate(cell, this->GridCarried));
  if (keyed)
    this->Seen.emplace(key, id);
  return id;
}

/* The corners of each parametric tet of the cell's domain, 12 doubles each. */
std::vector<std::array<double, 12>> vtkPBVRHigherOrderCells::DomainTets(vtkCell* cell)
{
  const int(*split)[4] = CubeTets;
  size_t nsplit = 6;
  switch (DomainOf(cell->GetCellType()))
  {
    case NONE:
      return {};
    case TETRAHEDRON:
      split = TetTets, nsplit = 1;
      break;
    case WEDGE:
      split = WedgeTets, nsplit = 3;
      break;
    case PYRAMID:
      split = PyramidTets, nsplit = 2;
      break;
    default:
      break;
  }
  const double* corners =
    DomainOf(cell->GetCellType()) == COLLAPSED_CUBE ? UnitCube : cell->GetParametricCoords();
  std::vector<std::array<double, 12>> domain(nsplit);
  for (size_t t = 0; t < nsplit; ++t)
    for (int k = 0; k < 4; ++k)
      std::copy(corners + 3 * split[t][k], corners + 3 * split[t][k] + 3, &domain[t][3 * k]);
  return domain;
}

/* Lattice point y of a parametric tet's subdivision at level n. */
static void ParametricPoint(const std::array<double, 12>& P, const int* y, int n, double pc[3])
{
  for (int c = 0; c < 3; ++c)
    pc[c] = P[c] +
      (y[0] * (P[3 + c] - P[c]) + y[1] * (P[6 + c] - P[3 + c]) + y[2] * (P[9 + c] - P[6 + c])) / n;
}

/* The largest gap, over the edges of the sub-tets at level n, between the
 * cell at the edge's middle and the chord (the mean of its ends), in units
 * of the tolerance: the field's gap over FIELD_TOLERANCE times the scalars'
 * range, the point's over GEOMETRY_TOLERANCE times the edge's length. The
 * cell is evaluated once a point of the lattice at level 2n. */
double vtkPBVRHigherOrderCells::Gap(vtkCell* cell, const std::vector<std::array<double, 12>>& domain, int n)
{
  std::unordered_map<uint64_t, std::array<double, 4>> at; /* x, f by key at level 2n */
  auto sample = [&](const double pc[3]) {
    uint64_t key = 0;
    const bool keyed = KeyOf(pc, 2 * n, key);
    auto found = keyed ? at.find(key) : at.end();
    if (found != at.end())
      return found->second;
    std::array<double, 4> v;
    this->Evaluate(cell, pc, v.data(), v[3]);
    if (keyed)
      at.emplace(key, v);
    return v;
  };
  static const int edges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  double worst = 0.0;
  for (const std::array<double, 12>& P : domain)
    for (const std::array<int, 12>& s : this->SubTets(n))
    {
      double pc[4][3];
      std::array<double, 4> v[4];
      for (int k = 0; k < 4; ++k)
        ParametricPoint(P, &s[3 * k], n, pc[k]), v[k] = sample(pc[k]);
      for (const int* e : edges)
      {
        double mid[3], gap2 = 0.0, length2 = 0.0;
        for (int c = 0; c < 3; ++c)
          mid[c] = 0.5 * (pc[e[0]][c] + pc[e[1]][c]);
        const std::array<double, 4> m = sample(mid);
        for (int c = 0; c < 3; ++c)
        {
          gap2 += std::pow(m[c] - 0.5 * (v[e[0]][c] + v[e[1]][c]), 2);
          length2 += std::pow(v[e[1]][c] - v[e[0]][c], 2);
        }
        if (length2 > 0.0)
          worst = std::max(worst, std::sqrt(gap2 / length2) / GEOMETRY_TOLERANCE);
        if (this->Range > 0.0)
          worst = std::max(worst,
            std::fabs(m[3] - 0.5 * (v[e[0]][3] + v[e[1]][3])) / (FIELD_TOLERANCE * this->Range));
      }
    }
  return worst;
}

int vtkPBVRHigherOrderCells::LevelOf(vtkCell* cell)
{
  const int order = OrderOf(cell);
  const std::vector<std::array<double, 12>> domain = DomainTets(cell);
  if (domain.empty() || order < 2)
    return 0;
  /* The gap shrinks as 1 / m^2 at level m p. */
  const double gap = this->Gap(cell, domain, order);
  const int most = std::max(1, std::min(MOST_SUBDIVISIONS, MOST_LEVEL / order));
  const int m = std::min(most, std::max(1, static_cast<int>(std::ceil(std::sqrt(gap) - 1e-9))));
  return m * order;
}

/* Whether vtkCell::Triangulate splits the type into tets at its nodes: the
 * types that are not (a triquadratic or biquadratic-quadratic hexahedron
 * gives 2 ids, the quadratic-linear and biquadratic-quadratic wedges give
 * wedges, Bezier cells their control points) are subdivided here at m = 1
 * too. */
static bool SplitAtNodesByVTK(int type)
{
  switch (type)
  {
    case VTK_QUADRATIC_TETRA:
    case VTK_QUADRATIC_HEXAHEDRON:
    case VTK_QUADRATIC_WEDGE:
    case VTK_QUADRATIC_PYRAMID:
    case VTK_LAGRANGE_TETRAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
    case VTK_LAGRANGE_WEDGE:
      return true;
    default:
      return false;
  }
}

size_t vtkPBVRHigherOrderCells::Append(vtkCell* cell, std::vector<int64_t>& tets)
{
  const int n = this->LevelOf(cell);
  if (n == 0)
    return 0; /* not split here, or of order 1: split as its linear cell is */
  if (n == OrderOf(cell) && SplitAtNodesByVTK(cell->GetCellType()))
  {
    ++this->Levels[n];
    return 0; /* at its nodes: vtkCell::Triangulate's split, fewer tets */
  }
  const std::vector<std::array<double, 12>> domain = DomainTets(cell);
  const Lattice& sub = this->SubTets(n);
  this->Seen.clear();
  this->ShareNodes(cell, n);
  for (const std::array<double, 12>& P : domain)
    for (const std::array<int, 12>& s : sub)
      for (int v = 0; v < 4; ++v)
      {
        double pc[3];
        ParametricPoint(P, &s[3 * v], n, pc);
        tets.push_back(this->PointAt(cell, pc, n));
      }
  ++this->Levels[n];
  return domain.size() * sub.size();
}
