/* The index of the pre-generated particles that counts N_in without testing
 * every particle of a tet's slab.
 *
 * A k-d tree over the particles in the regular box (t1, t2, s): each node
 * holds a contiguous run of a permuted copy of them and their tight bounding
 * box; a node is split at its median along its longest side, s measured in
 * units of `s_unit`. A count classifies nodes against Tet'': the four
 * barycentric coordinates are affine, so their least and greatest values
 * over a box are at its corners. A node inside by more than a rounding
 * margin adds its particles at once, one outside by more than the margin is
 * skipped, and only the leaves the surface crosses test their particles,
 * with the same arithmetic as the scan, and the same slab condition
 * (S_min <= s < S_max). So N_in is exactly the scan's. The margin is
 * 1e-12 of the magnitudes that enter the coordinates (the rounding of one
 * is below 1e-15 of them).
 */
#ifndef PBVR_LAYERED_INDEX_H
#define PBVR_LAYERED_INDEX_H

#include <stddef.h>

/* Barycentric coordinates K q + k0 of box point q all >= 0: the insertion
 * test, one expression for the scan and the index. */
static inline int pbvr_barycentric_inside(
  const double K[3][3], const double k0[3], double q0, double q1, double q2)
{
  double b0 = K[0][0] * q0 + K[0][1] * q1 + K[0][2] * q2 + k0[0];
  double b1 = K[1][0] * q0 + K[1][1] * q1 + K[1][2] * q2 + k0[1];
  double b2 = K[2][0] * q0 + K[2][1] * q1 + K[2][2] * q2 + k0[2];
  return (b0 >= 0.0) & (b1 >= 0.0) & (b2 >= 0.0) & (b0 + b1 + b2 <= 1.0);
}

#define PBVR_INDEX_LEAF 64

typedef struct pbvr_layered_index
{
  size_t n;      /* particles */
  double* box;   /* per node of the implicit tree (node i has children 2i+1,
                    2i+2): low corner, high corner */
  double* q;     /* the particles, permuted: all t1, then all t2, then all s */
} pbvr_layered_index;

/* Returns 0 or PBVR_ERR_MEMORY. */
int pbvr_layered_index_build(pbvr_layered_index* index, const double* t1, const double* t2,
  const double* s, size_t n, double s_unit);

void pbvr_layered_index_free(pbvr_layered_index* index);

/* The particles with S_min <= s < S_max inside K q + k0 >= 0. */
size_t pbvr_layered_index_count(const pbvr_layered_index* index, const double K[3][3],
  const double k0[3], double S_min, double S_max);

#endif
