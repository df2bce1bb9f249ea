/* Layered sampling: the paper's technique T1 (sections 3.1 to 3.3).
 *
 * Pre-generation (3.1). N particles in the regular box [0,1]^3 with axes
 * (t1, t2, s), s the normalised scalar: uniform in t1 and t2, density ρ(s)
 * along s. Interval [S_i, S_{i+1}] of the density table gets N m_i / M of
 * them (eq. 2; largest remainders so the total is exactly N), placed by the
 * rejection method against max(ρ_i, ρ_{i+1}) (eq. 1 is the density).
 * The particles are kept sorted by s: a tet then scans only the slab
 * [S_min, S_max] (binary search) instead of all N, as KVS does.
 *
 * Estimation (3.2). Transformation: L (eqs. 3, 4) turns the normalised
 * gradient g into the z axis, with u the unit axis of g's smallest
 * component, l1 = u × g and l2 = g × (u × g). The paper does not normalise
 * l1 and l2; they are normalised here, because eq. 6 divides by |a1 a2 a3|
 * alone and so needs det L = 1. A (eq. 5) scales the bounding box of Tet' =
 * L Tet to [0,1]^2 x [S_min, S_max]. Insertion: a pre-generated particle is
 * inside Tet'' when its barycentric coordinates are all >= 0. Integration
 * (eq. 6): N_tet = M N_in / (N |a1 a2 a3|) particles per pass.
 *
 * Generation (3.3) is driven by the cell loop: N_tet of the N_in are chosen
 * without replacement (a partial Fisher-Yates shuffle), mapped back by
 * L^-1 A^-1, and any shortage N_tet - N_in is filled by rejection sampling.
 * A cell with S_max - S_min < δ (δ in normalised units) takes single-point
 * integration (ρ at the mean of the four values) and rejection placement.
 *
 * The box spans s in [0, 1]: the part of a cell whose values lie outside
 * the TF's range holds no pre-generated particles and gets none, although
 * ρ is clamped (constant) there. That is the paper's method; EXACT counts it.
 */
#ifndef PBVR_LAYERED_H
#define PBVR_LAYERED_H

#include "pbvr_density.h"
#include "pbvr_tet.h"

#include <stddef.h>
#include <stdint.h>

typedef struct pbvr_pregen
{
  size_t N;
  double* s;  /* sorted */
  double* t1;
  double* t2;
  double M;   /* ∫_0^1 ρ ds of the table they were made from */
} pbvr_pregen;

int pbvr_pregen_make(pbvr_pregen* pre, const pbvr_density_table* table, size_t N, uint64_t seed);
void pbvr_pregen_free(pbvr_pregen* pre);

/* One tet fitted into the regular box. */
typedef struct pbvr_layered_cell
{
  double L[3][3];   /* rows: l1, l2, g (unit) */
  double a[3], b[3]; /* A = diag(a) + translation b */
  double K[3][3], k0[3]; /* barycentric coordinates in the box: K q + k0 */
  size_t lo, hi;    /* the slab: pre-generated indices with s in [S_min, S_max] */
} pbvr_layered_cell;

/* Transformation: L, A and the slab. Needs a cell with status PBVR_TET_OK. */
void pbvr_layered_fit(const pbvr_pregen* pre, const pbvr_tet* tet, pbvr_layered_cell* cell);

/* Insertion: N_in, the number of pre-generated particles inside Tet''; their
 * indices go to `inside` unless it is NULL (room for hi - lo). */
size_t pbvr_layered_insert(const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t* inside);

/* Whether pre-generated particle i is inside Tet''. */
static inline int pbvr_layered_contains(
  const pbvr_pregen* pre, const pbvr_layered_cell* c, size_t i)
{
  double q0 = pre->t1[i], q1 = pre->t2[i], q2 = pre->s[i];
  double b0 = c->K[0][0] * q0 + c->K[0][1] * q1 + c->K[0][2] * q2 + c->k0[0];
  double b1 = c->K[1][0] * q0 + c->K[1][1] * q1 + c->K[1][2] * q2 + c->k0[1];
  double b2 = c->K[2][0] * q0 + c->K[2][1] * q1 + c->K[2][2] * q2 + c->k0[2];
  return (b0 >= 0.0) & (b1 >= 0.0) & (b2 >= 0.0) & (b0 + b1 + b2 <= 1.0);
}

/* Integration, eq. 6: N_tet = M N_in / (N |a1 a2 a3|), per pass. */
double pbvr_layered_count(const pbvr_pregen* pre, const pbvr_layered_cell* cell, size_t N_in);

/* Inverse Transformation: pre-generated particle `i` to the tet's local frame. */
void pbvr_layered_to_local(
  const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t i, double x[3]);

#endif
