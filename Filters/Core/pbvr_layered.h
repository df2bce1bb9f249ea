/* Layered sampling: the paper's technique T1 (sections 3.1 to 3.3), and the
 * project's variant of it with independent passes.
 *
 * Pre-generation (3.1). N particles in the regular box with axes (t1, t2, s),
 * s the normalised scalar: uniform in t1, t2 in [0, 1], density ρ(s) along s.
 * Interval [S_i, S_{i+1}] of the box's density gets N m_i / M of them (eq. 2;
 * largest remainders so the total is exactly N), placed by the rejection
 * method against max(ρ_i, ρ_{i+1}) (eq. 1 is the density). They are kept
 * sorted by s, and indexed (pbvr_layered_index.h) so that N_in is counted
 * without testing every particle of a tet's slab [S_min, S_max].
 *
 * The box. The paper's spans the TF's range, s in [0, 1]
 * (pbvr_pregen_make): where a cell's values lie beyond it, it holds no
 * pre-generated particles and the cell gets none, although ρ keeps its end
 * value there. pbvr_pregen_make_covering widens it to the data's range on
 * each side where the end value is not zero, with ρ constant out there, so
 * those cells are counted too.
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
 * Generation (3.3), driven by the cell loop (pbvr_cells.c). The paper's
 * mode: each pass chooses N_tet of the same N_in particles without
 * replacement, mapped back by L^-1 A^-1. So the passes of a cell pick from
 * one finite set of positions and averaging more of them stops helping.
 * The independent mode gives every (cell, pass) its own random shift of the
 * box, a Cranley-Patterson rotation: t1 + r1 and t2 + r2 mod 1, and s through
 * the box's CDF F: s' = F^-1(F(s) / M + r3 mod 1). Each shifted set is again
 * exactly uniform in t1, t2 and ρ-distributed in s, without duplicates, and
 * the sets of different passes are independent; the pass picks its N_tet
 * among the shifted particles inside Tet''. The count, N_in of the unshifted
 * set, is the same in both modes. Any shortage N_tet - N_in is filled by
 * rejection sampling. A cell with S_max - S_min < δ (δ in normalised units)
 * takes single-point integration (ρ at the mean of the four values) and
 * rejection placement.
 *
 * The sources: pbvr_pregen.c (3.1, the box), pbvr_layered.c (3.2, one
 * cell), pbvr_layered_shift.c (the independent mode's shifted boxes).
 */
#ifndef PBVR_LAYERED_H
#define PBVR_LAYERED_H

#include "pbvr_density.h"
#include "pbvr_layered_index.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

#include <stddef.h>
#include <stdint.h>

typedef struct pbvr_pregen
{
  size_t N;
  double* s;  /* sorted */
  double* t1;
  double* t2;
  /* (t1, t2, u) of each, together (a shifted pass reads them at random), u
   * = F(s) / M in [0, 1] the particle's place in the box's mass, ascending */
  double* ttu;
  double M;   /* ∫ ρ ds over the box */
  /* The box's density along s: knots s_box[0] = the box's low end ..
   * s_box[n-1] = its high end, ρ there, and F at each knot. */
  int n;
  double *s_box, *rho_box, *cum_box;
  /* Lookups in O(1): u_first[j] is the first particle with u >= j / nu
   * (j = 0 .. nu), inv_first[j] the interval of the box's mass j M / ninv. */
  size_t nu;
  uint32_t* u_first;
  int ninv;
  int* inv_first;
  pbvr_layered_index index;
} pbvr_pregen;

/* The paper's box, s in [0, 1]. */
int pbvr_pregen_make(pbvr_pregen* pre, const pbvr_density_table* table, size_t N, uint64_t seed);

/* A box that also covers the data values [value_min, value_max] (data units)
 * beyond the TF's range, on each side where ρ's end value is not zero.
 * Where it adds nothing this is pbvr_pregen_make, particle for particle. */
int pbvr_pregen_make_covering(pbvr_pregen* pre, const pbvr_density_table* table,
  double value_min, double value_max, size_t N, uint64_t seed);

void pbvr_pregen_free(pbvr_pregen* pre);

/* F(s) / M, the box's mass below s as a fraction, clamped to [0, 1]. */
double pbvr_pregen_cdf(const pbvr_pregen* pre, double s);

/* F^-1: the s at which the box's mass below is u M (u in [0, 1]). */
double pbvr_pregen_inverse(const pbvr_pregen* pre, double u);

/* One tet fitted into the regular box. */
typedef struct pbvr_layered_cell
{
  double L[3][3];   /* rows: l1, l2, g (unit) */
  double a[3], b[3]; /* A = diag(a) + translation b */
  double K[3][3], k0[3]; /* barycentric coordinates in the box: K q + k0 */
  double S_min, S_max;
  double U0, U1;    /* F(S_min) / M, F(S_max) / M */
  size_t lo, hi;    /* the slab: pre-generated indices with s in [S_min, S_max) */
} pbvr_layered_cell;

/* Transformation: L, A and the slab. Needs a cell with status PBVR_TET_OK. */
void pbvr_layered_fit(const pbvr_pregen* pre, const pbvr_tet* tet, pbvr_layered_cell* cell);

/* Whether box point q is inside Tet''. */
static inline int pbvr_layered_inside(const pbvr_layered_cell* c, double q0, double q1, double q2)
{
  /* pbvr_barycentric_inside's expression, written out on the cell's own K
   * and k0: through pbvr_barycentric_inside's pointers the scan's loop
   * (pbvr_layered_insert) ran 2 % slower, and 20 % in the sanitized build. */
  double b0 = c->K[0][0] * q0 + c->K[0][1] * q1 + c->K[0][2] * q2 + c->k0[0];
  double b1 = c->K[1][0] * q0 + c->K[1][1] * q1 + c->K[1][2] * q2 + c->k0[1];
  double b2 = c->K[2][0] * q0 + c->K[2][1] * q1 + c->K[2][2] * q2 + c->k0[2];
  return (b0 >= 0.0) & (b1 >= 0.0) & (b2 >= 0.0) & (b0 + b1 + b2 <= 1.0);
}

/* Whether pre-generated particle i is inside Tet''. */
static inline int pbvr_layered_contains(
  const pbvr_pregen* pre, const pbvr_layered_cell* c, size_t i)
{
  return pbvr_layered_inside(c, pre->t1[i], pre->t2[i], pre->s[i]);
}

/* Insertion: N_in, the pre-generated particles of the slab inside Tet'',
 * by testing each; their indices go to `inside` in ascending order unless
 * it is NULL (room for hi - lo). */
size_t pbvr_layered_insert(const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t* inside);

/* N_in by the index: the same number as pbvr_layered_insert's, in a time
 * that follows the surface of Tet'' rather than the particles of its slab. */
size_t pbvr_layered_count_inside(const pbvr_pregen* pre, const pbvr_layered_cell* cell);

/* Integration, eq. 6: N_tet = M N_in / (N |a1 a2 a3|), per pass. */
double pbvr_layered_count(const pbvr_pregen* pre, const pbvr_layered_cell* cell, size_t N_in);

/* Inverse Transformation: box point q to the tet's local frame. */
void pbvr_layered_box_to_local(const pbvr_layered_cell* cell, const double q[3], double x[3]);

/* Pre-generated particle `i` to the tet's local frame. */
void pbvr_layered_to_local(
  const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t i, double x[3]);

/* ---- the independent mode: one pass of one cell ---- */

/* A Cranley-Patterson rotation of the box (each in [0, 1)). */
typedef struct pbvr_layered_shift
{
  double t1, t2, u;
} pbvr_layered_shift;

/* The shift of pass `pass` of the cell with key `key`: a function of the three. */
pbvr_layered_shift pbvr_layered_pass_shift(uint64_t seed, uint64_t key, int pass);

/* Pre-generated particle i as the shift moves it, in box coordinates. */
void pbvr_layered_shifted(
  const pbvr_pregen* pre, const pbvr_layered_shift* r, uint32_t i, double q[3]);

/* Chooses min(take, N_in') distinct particles of the shifted set inside
 * Tet'' (N_in' its inside count), uniformly, into chosen[] (room for N);
 * `N_in` is the unshifted count, the expected size of N_in'. `table` has
 * room for N. Returns how many were chosen: fewer than take
 * is a shortage, for the caller to fill. */
size_t pbvr_layered_choose_shifted(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const pbvr_layered_shift* r, size_t take, size_t N_in, pbvr_rng* rng, uint32_t* chosen,
  uint32_t* table);

#endif
