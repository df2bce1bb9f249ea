/* Point gradients of the scalar, and the smooth normals interpolated from
 * them inside a cell.
 *
 * A linear tet's gradient g_t is constant, so the per-cell normal -g_t/|g_t|
 * jumps across every face and shading shows the mesh's facets. A point's
 * gradient is here the volume-weighted mean of the gradients of the tets
 * around it,
 *   G_p = Σ_t V_t g_t / Σ_t V_t   (t over the tets that hold p),
 * exact for a linear field (every g_t is the field's gradient). Inside a
 * tet the normal at barycentric coordinates λ is
 *   N(x) = -(Σ_i λ_i G_i) / |Σ_i λ_i G_i|,
 * continuous across a shared face (λ of the opposite vertex is 0 on it, so
 * both tets interpolate the same three G_i there). Where the sum is zero
 * (or not finite) the caller keeps the cell's normal.
 *
 * Units: the gradients are of the data values (not normalised by the TF's
 * range), per unit length, stored as float32: only their direction reaches
 * the particles. A gradient beyond float32's range becomes infinite and its
 * particles take the cell's normal.
 *
 * Cells left out of the mean: those whose point ids are out of range, and
 * zero-volume or invalid cells (pbvr_tet.h: no meaningful gradient); a flat
 * cell (four equal values) counts with g_t = 0. A point of no counted cell
 * gets G_p = 0.
 *
 * Threads: each tet's V_t g_t and V_t are computed in parallel into a slot
 * of their own; the sums over the tets are then made in tet order on one
 * thread, so the result is byte-identical for any thread count.
 * Memory while it runs: 32 bytes per tet and 32 per point.
 */
#ifndef PBVR_GRADIENT_H
#define PBVR_GRADIENT_H

#include "pbvr_mesh.h"

#include <math.h>

/* Fills gradients (3 floats per point of mesh, the caller's) with
 * `threads` OpenMP threads (0: the default). Returns PBVR_OK,
 * PBVR_ERR_MEMORY, or PBVR_ERR_MESH for a point id out of range (the
 * gradients are then still those of the other cells). */
int pbvr_point_gradients(const pbvr_mesh* mesh, int threads, float* gradients);

/* The smooth normal at barycentric coordinates lam from the four vertices'
 * gradients G; returns 0, leaving n as it was, where Σ λ_i G_i is zero or
 * not finite. */
static inline int pbvr_gradient_normal(const double G[4][3], const double lam[4], float n[3])
{
  double s[3];
  for (int c = 0; c < 3; ++c)
    s[c] = lam[0] * G[0][c] + lam[1] * G[1][c] + lam[2] * G[2][c] + lam[3] * G[3][c];
  const double len = sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  if (!(len > 0.0) || !isfinite(len))
    return 0;
  for (int c = 0; c < 3; ++c)
    n[c] = (float)(-s[c] / len);
  return 1;
}

#endif
