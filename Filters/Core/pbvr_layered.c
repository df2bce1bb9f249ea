/* Estimation (the paper's section 3.2), pbvr_layered.h: one tet fitted into
 * the regular box by the Transformation L (eqs. 3, 4) and A (eq. 5), the
 * slab [S_min, S_max) of the pre-generated particles, the Insertion test
 * (barycentric coordinates in the box) and its count N_in, by scan or by the
 * index; Integration by eq. 6, N_tet = M N_in / (N |a1 a2 a3|); and the
 * Inverse Transformation L^-1 A^-1 that maps a box point back to the tet.
 */
#include "pbvr_layered.h"

#include <math.h>

/* First index with s >= value. */
static size_t lower_bound(const double* s, size_t n, double value)
{
  size_t lo = 0, hi = n;
  while (lo < hi)
  {
    size_t mid = lo + (hi - lo) / 2;
    if (s[mid] < value)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

void pbvr_layered_fit(const pbvr_pregen* pre, const pbvr_tet* tet, pbvr_layered_cell* cell)
{
  /* Transformation: L (eqs. 3, 4). */
  double g[3];
  for (int c = 0; c < 3; ++c)
    g[c] = tet->g[c] / tet->gnorm;
  int small = 0;
  for (int c = 1; c < 3; ++c)
    if (fabs(g[c]) < fabs(g[small]))
      small = c;
  double u[3] = { 0.0, 0.0, 0.0 };
  u[small] = 1.0;
  double l1[3] = { u[1] * g[2] - u[2] * g[1], u[2] * g[0] - u[0] * g[2],
    u[0] * g[1] - u[1] * g[0] };
  double n1 = sqrt(l1[0] * l1[0] + l1[1] * l1[1] + l1[2] * l1[2]); /* >= sqrt(2/3) */
  for (int c = 0; c < 3; ++c)
    l1[c] /= n1;
  double l2[3] = { g[1] * l1[2] - g[2] * l1[1], g[2] * l1[0] - g[0] * l1[2],
    g[0] * l1[1] - g[1] * l1[0] };
  for (int c = 0; c < 3; ++c)
  {
    cell->L[0][c] = l1[c];
    cell->L[1][c] = l2[c];
    cell->L[2][c] = g[c];
  }

  /* A (eq. 5): the bounding box of Tet' = L Tet to [0,1]^2 x [S_min, S_max]. */
  double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
  for (int i = 0; i < 4; ++i)
    for (int r = 0; r < 3; ++r)
    {
      const double* row = cell->L[r];
      double v = row[0] * tet->p[i][0] + row[1] * tet->p[i][1] + row[2] * tet->p[i][2];
      if (v < lo[r])
        lo[r] = v;
      if (v > hi[r])
        hi[r] = v;
    }
  double S_min = tet->t0, S_max = tet->t0 + tet->d[3];
  cell->a[0] = 1.0 / (hi[0] - lo[0]);
  cell->a[1] = 1.0 / (hi[1] - lo[1]);
  cell->a[2] = (S_max - S_min) / (hi[2] - lo[2]);
  cell->b[0] = -cell->a[0] * lo[0];
  cell->b[1] = -cell->a[1] * lo[1];
  cell->b[2] = -cell->a[2] * lo[2] + S_min;

  /* The slab, and barycentric coordinates as an affine map of box points:
   * b = E^-T L^T A^-1 (q - b) = K q + k0. */
  cell->S_min = S_min;
  cell->S_max = S_max;
  cell->U0 = pbvr_pregen_cdf(pre, S_min);
  cell->U1 = pbvr_pregen_cdf(pre, S_max);
  cell->lo = lower_bound(pre->s, pre->N, S_min);
  cell->hi = lower_bound(pre->s, pre->N, S_max);
  for (int i = 0; i < 3; ++i)
  {
    for (int j = 0; j < 3; ++j)
    {
      const double* row = tet->inv_e[i];
      double m = row[0] * cell->L[j][0] + row[1] * cell->L[j][1] + row[2] * cell->L[j][2];
      cell->K[i][j] = m / cell->a[j];
    }
    cell->k0[i] = -(cell->K[i][0] * cell->b[0] + cell->K[i][1] * cell->b[1] +
      cell->K[i][2] * cell->b[2]);
  }
}

size_t pbvr_layered_insert(const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t* inside)
{
  size_t N_in = 0;
  if (!inside)
  {
    for (size_t j = cell->lo; j < cell->hi; ++j) /* branch-free: vectorises */
      N_in += (size_t)pbvr_layered_contains(pre, cell, j);
    return N_in;
  }
  for (size_t j = cell->lo; j < cell->hi; ++j)
    if (pbvr_layered_contains(pre, cell, j))
      inside[N_in++] = (uint32_t)j;
  return N_in;
}

#define PBVR_SCAN_MAX 1024
size_t pbvr_layered_count_inside(const pbvr_pregen* pre, const pbvr_layered_cell* cell)
{
  /* A short slab is scanned faster than the tree is walked. */
  if (cell->hi - cell->lo <= PBVR_SCAN_MAX)
    return pbvr_layered_insert(pre, cell, NULL);
  return pbvr_layered_index_count(&pre->index, cell->K, cell->k0, cell->S_min, cell->S_max);
}

double pbvr_layered_count(const pbvr_pregen* pre, const pbvr_layered_cell* cell, size_t N_in)
{
  if (pre->N == 0)
    return 0.0;
  return pre->M * (double)N_in /
    ((double)pre->N * fabs(cell->a[0] * cell->a[1] * cell->a[2]));
}

void pbvr_layered_box_to_local(const pbvr_layered_cell* cell, const double q[3], double x[3])
{
  double p[3] = { (q[0] - cell->b[0]) / cell->a[0], (q[1] - cell->b[1]) / cell->a[1],
    (q[2] - cell->b[2]) / cell->a[2] };
  for (int c = 0; c < 3; ++c)
    x[c] = cell->L[0][c] * p[0] + cell->L[1][c] * p[1] + cell->L[2][c] * p[2];
}

void pbvr_layered_to_local(
  const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t i, double x[3])
{
  const double q[3] = { pre->t1[i], pre->t2[i], pre->s[i] };
  pbvr_layered_box_to_local(cell, q, x);
}
