/* Exact sampling (beyond the paper): the analytic particle count of a
 * linear tetrahedron and particles drawn from exactly the target density.
 *
 * The normalised scalar of a uniform point in a tet whose sorted vertex
 * values are t0 <= t1 <= t2 <= t3 has the quadratic B-spline density M(s)
 * with those knots, and V M(s) = A(s) / |g| with A(s) the area of the
 * cross-section at level s. The expected count is n = V ∫ ρ(s) M(s) ds.
 *
 * The integral is split into pieces at t1, t2 and every knot of ρ inside
 * (t0, t3). On a piece ρ is linear and M a single quadratic, so ρ M is a
 * cubic; in the Bernstein basis of the piece its four coefficients are
 * non-negative (M's Bernstein coefficients are, on any sub-interval of a
 * B-spline knot interval, and so are ρ's), which gives both
 *  - the integral exactly: h (c0 + c1 + c2 + c3) / 4, and
 *  - an exact draw without rejection: ρ M is a mixture of Beta(i+1, 4-i)
 *    densities with weights c_i, and Beta(i+1, 4-i) is the (i+1)-th
 *    smallest of four uniforms.
 * A particle is then a uniform point on the cross-section polygon at the
 * drawn s (a triangle below t1 and above t2, a quadrilateral between).
 *
 * All piece coordinates are x = s - t0, built from raw scalar differences,
 * so vertex values that differ by 1e-12 of the range lose nothing to
 * cancellation. Four equal values (a flat cell) are a single piece of mass
 * ρ(t0): n = V ρ(t0), uniform placement.
 */
#ifndef PBVR_EXACT_H
#define PBVR_EXACT_H

#include "pbvr_density.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

#include <stddef.h>
#include <stdint.h>

typedef struct pbvr_exact_piece
{
  double x0, h;  /* the piece is [x0, x0 + h] in x = s - t0 */
  double c[4];   /* Bernstein coefficients of ρ M on the piece */
  double cum;    /* mass of this and all earlier pieces: ∫ ρ M up to x0 + h */
  int section;   /* 0: below t1, 1: between t1 and t2, 2: above t2 */
} pbvr_exact_piece;

/* Upper bound on the number of pieces of any cell for this table. */
static inline size_t pbvr_exact_max_pieces(const pbvr_density_table* table)
{
  return (size_t)table->n + 4;
}

/* Fills pieces (room for pbvr_exact_max_pieces) and returns how many; the
 * last piece's cum is ∫ ρ M ds. Cells that are not PBVR_TET_OK or FLAT
 * have no pieces. */
size_t pbvr_exact_pieces(
  const pbvr_density_table* table, const pbvr_tet* tet, pbvr_exact_piece* pieces);

/* n = V ρ(mean value) where ρ is one linear piece over the cell's values
 * (then ∫ ρ M ds is ρ at M's mean, the mean of the four values): 1 and *n
 * set; 0 when it is not (or for an empty table or a cell not PBVR_TET_OK). */
int pbvr_exact_count_on_one_piece(const pbvr_density_table* table, const pbvr_tet* tet, double* n);
/* The expected number of particles: V ∫ ρ M ds. */
double pbvr_exact_count(
  const pbvr_density_table* table, const pbvr_tet* tet, pbvr_exact_piece* scratch);

/* Walker's alias table over the pieces (Vose's construction, O(pieces)):
 * a piece in O(1) with no search, worth building when a cell draws more
 * than a few particles. `work` has room for 2 npieces indices. */
typedef struct pbvr_exact_alias
{
  double prob;     /* keep this piece with this probability ... */
  uint32_t alias;  /* ... else take this one */
} pbvr_exact_alias;

void pbvr_exact_alias_build(
  const pbvr_exact_piece* pieces, size_t npieces, pbvr_exact_alias* table, uint32_t* work);

/* One particle from the pieces of a cell with positive mass: a local
 * position and its normalised scalar. `alias` is NULL (the piece is found by
 * search) or the cell's alias table. */
void pbvr_exact_draw(const pbvr_tet* tet, const pbvr_exact_piece* pieces, size_t npieces,
  const pbvr_exact_alias* alias, pbvr_rng* rng, double x[3], double* s);

#endif
