#include "pbvr_layered.h"

#include "pbvr_error.h"
#include "pbvr_rng.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int compare_double(const void* a, const void* b)
{
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

void pbvr_pregen_free(pbvr_pregen* pre)
{
  free(pre->s);
  free(pre->t1);
  free(pre->t2);
  memset(pre, 0, sizeof(*pre));
}

int pbvr_pregen_make(pbvr_pregen* pre, const pbvr_density_table* t, size_t N, uint64_t seed)
{
  memset(pre, 0, sizeof(*pre));
  if (N == 0 || N > UINT32_MAX)
    return PBVR_ERR_ARGUMENT;
  pre->M = t->M;
  if (t->n == 0 || !(t->M > 0.0))
    return PBVR_OK; /* an empty TF: nothing to pre-generate */
  pre->s = malloc(sizeof(double) * N);
  pre->t1 = malloc(sizeof(double) * N);
  pre->t2 = malloc(sizeof(double) * N);
  size_t intervals = (size_t)t->n - 1;
  size_t* count = malloc(sizeof(size_t) * intervals);
  double* remainder = malloc(sizeof(double) * intervals);
  if (!pre->s || !pre->t1 || !pre->t2 || !count || !remainder)
  {
    free(count);
    free(remainder);
    pbvr_pregen_free(pre);
    return PBVR_ERR_MEMORY;
  }
  pre->N = N;

  /* N m_i / M per interval (eq. 2), floors plus the largest remainders. */
  size_t total = 0;
  for (size_t i = 0; i < intervals; ++i)
  {
    double m = 0.5 * (t->rho[i] + t->rho[i + 1]) * (t->s[i + 1] - t->s[i]);
    double share = (double)N * m / t->M;
    if (!isfinite(share)) /* N m overflows where ρ is near double's largest */
      share = (double)N * (m / t->M);
    count[i] = (size_t)floor(share);
    remainder[i] = share - (double)count[i];
    total += count[i];
  }
  while (total < N) /* at most `intervals` rounds; each finds the largest */
  {
    size_t best = 0;
    for (size_t i = 1; i < intervals; ++i)
      if (remainder[i] > remainder[best])
        best = i;
    count[best] += 1;
    remainder[best] = -1.0;
    ++total;
  }

  /* The rejection method in each interval (von Neumann 1951). */
  pbvr_rng rng = pbvr_rng_make(seed, 0, PBVR_STREAM_PREGEN);
  size_t k = 0;
  for (size_t i = 0; i < intervals; ++i)
  {
    double s0 = t->s[i], w = t->s[i + 1] - s0;
    double r0 = t->rho[i], r1 = t->rho[i + 1];
    double top = r0 > r1 ? r0 : r1;
    size_t first = k;
    for (size_t j = 0; j < count[i]; ++j)
    {
      double f;
      do
        f = pbvr_rng_uniform(&rng);
      while (pbvr_rng_uniform(&rng) * top > r0 + f * (r1 - r0));
      pre->s[k++] = s0 + f * w;
    }
    qsort(pre->s + first, count[i], sizeof(double), compare_double);
  }
  for (size_t j = 0; j < N; ++j)
  {
    pre->t1[j] = pbvr_rng_uniform(&rng);
    pre->t2[j] = pbvr_rng_uniform(&rng);
  }
  free(count);
  free(remainder);
  return PBVR_OK;
}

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

double pbvr_layered_count(const pbvr_pregen* pre, const pbvr_layered_cell* cell, size_t N_in)
{
  if (pre->N == 0)
    return 0.0;
  return pre->M * (double)N_in /
    ((double)pre->N * fabs(cell->a[0] * cell->a[1] * cell->a[2]));
}

void pbvr_layered_to_local(
  const pbvr_pregen* pre, const pbvr_layered_cell* cell, uint32_t i, double x[3])
{
  double q[3] = { (pre->t1[i] - cell->b[0]) / cell->a[0], (pre->t2[i] - cell->b[1]) / cell->a[1],
    (pre->s[i] - cell->b[2]) / cell->a[2] };
  for (int c = 0; c < 3; ++c)
    x[c] = cell->L[0][c] * q[0] + cell->L[1][c] * q[1] + cell->L[2][c] * q[2];
}
