/* Linear tetrahedron geometry: volume, scalar gradient, sorted vertex scalars,
 * uniform points, and the degenerate cases.
 *
 * Everything is held relative to vertex 0 (a local frame): coordinates far
 * from the origin lose nothing to cancellation in the edges, and positions
 * are offset by v0 only when a particle is written.
 *
 * Gradient. s is linear in the cell, s(x) = s0 + g·(x - v0), so the edge
 * vectors e_i = v_i - v0 satisfy e_i·g = s_i - s0: g solves E g = Δs with the
 * edges as the rows of E (not its columns, the bug in KVS, see prior-art).
 * By Cramer's rule g = (Δs1 e2×e3 + Δs2 e3×e1 + Δs3 e1×e2) / det E.
 *
 * Degenerate cells (status):
 * - PBVR_TET_INVALID: a coordinate or scalar is NaN or infinite, or a
 *   coordinate lies beyond float32's range (particle positions are float32),
 *   or the values normalised by the TF's range, or the gradient, overflow.
 *   No particles.
 * - PBVR_TET_ZERO_VOLUME: |det E| <= 16 ε |e1||e2||e3|, i.e. the volume is
 *   below the rounding error of the determinant itself (ε = DBL_EPSILON), so
 *   neither volume nor gradient means anything. The integral of any density
 *   over such a cell is 0 to within that rounding: no particles.
 * - PBVR_TET_FLAT: the four scalars are equal. The gradient is zero, the
 *   density is the constant ρ(s0), placement is uniform and the normal is
 *   zero (there is no surface to shade).
 * Slivers and needles that pass the volume test are valid cells: every
 * quantity below stays finite and is used as is.
 */
#ifndef PBVR_TET_H
#define PBVR_TET_H

#include "pbvr_rng.h"

enum
{
  PBVR_TET_OK = 0,
  PBVR_TET_FLAT = 1,
  PBVR_TET_ZERO_VOLUME = 2,
  PBVR_TET_INVALID = 3
};

typedef struct pbvr_tet
{
  double v0[3];     /* vertex 0, object space: origin of the local frame */
  double p[4][3];   /* vertices in the local frame (p[0] = 0) */
  double t[4];      /* normalised scalars at the vertices, in vertex order */
  int order[4];     /* vertex indices sorted by scalar: t[order[0]] <= ... */
  double t0;        /* smallest normalised scalar, t[order[0]] */
  double d[4];      /* d[k] = t[order[k]] - t0, from raw differences; d[0] = 0 */
  double det;       /* det E (sign = orientation) */
  double volume;    /* |det E| / 6 */
  double g[3];      /* gradient of the normalised scalar, per unit length */
  double gnorm;     /* |g| */
  double inv_e[3][3]; /* E^-1 (columns scaled by 1/det): barycentric coordinates */
  int status;
} pbvr_tet;

/* Set up a cell from its four vertices (object space) and data values S;
 * the normalised scalar is (S - range_min) * inv_width. */
void pbvr_tet_setup(pbvr_tet* tet, const double v[4][3], const double S[4], double range_min,
  double inv_width);

/* Normalised scalar at a local position. */
static inline double pbvr_tet_scalar(const pbvr_tet* tet, const double x[3])
{
  return tet->t[0] + tet->g[0] * x[0] + tet->g[1] * x[1] + tet->g[2] * x[2];
}

/* A uniform point in the cell, local frame (Rocchini and Cignoni's folding
 * of the unit cube into the unit simplex: 3 uniforms, no rejection). */
void pbvr_tet_uniform_point(const pbvr_tet* tet, pbvr_rng* rng, double x[3]);

/* Barycentric coordinates (of vertices 1, 2, 3) of a local position. */
void pbvr_tet_barycentric(const pbvr_tet* tet, const double x[3], double b[3]);

/* A uniform point in the triangle a, b, c (3-vectors). */
void pbvr_uniform_in_triangle(
  const double a[3], const double b[3], const double c[3], pbvr_rng* rng, double x[3]);

#endif
