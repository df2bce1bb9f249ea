#include "pbvr_layered.h"

#include "pbvr_alloc.h"
#include "pbvr_error.h"
#include "pbvr_rng.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Sorts a[0, n) ascending: quicksort with a three-way partition around the
 * median of three, insertion sort below 16, the smaller side first. (The
 * order of doubles is unique, so any correct sort gives the same array.) */
static void sort_doubles(double* a, size_t n)
{
  while (n > 16)
  {
    double x = a[0], y = a[n / 2], z = a[n - 1];
    double pivot = x < y ? (y < z ? y : (x < z ? z : x)) : (x < z ? x : (y < z ? z : y));
    size_t lt = 0, i = 0, gt = n; /* [0, lt) < pivot, [lt, i) == pivot, [gt, n) > pivot */
    while (i < gt)
    {
      double v = a[i];
      if (v < pivot)
      {
        a[i++] = a[lt];
        a[lt++] = v;
      }
      else if (v > pivot)
      {
        a[i] = a[--gt];
        a[gt] = v;
      }
      else
        ++i;
    }
    if (lt < n - gt)
    {
      sort_doubles(a, lt);
      a += gt;
      n -= gt;
    }
    else
    {
      sort_doubles(a + gt, n - gt);
      n = lt;
    }
  }
  for (size_t i = 1; i < n; ++i)
  {
    double v = a[i];
    size_t j = i;
    for (; j > 0 && a[j - 1] > v; --j)
      a[j] = a[j - 1];
    a[j] = v;
  }
}

void pbvr_pregen_free(pbvr_pregen* pre)
{
  free(pre->s);
  free(pre->t1);
  free(pre->t2);
  free(pre->ttu);
  free(pre->s_box);
  free(pre->rho_box);
  free(pre->cum_box);
  free(pre->u_first);
  free(pre->inv_first);
  pbvr_layered_index_free(&pre->index);
  memset(pre, 0, sizeof(*pre));
}

/* The box's density: the table's knots, and one more at each end where the
 * box reaches beyond [0, 1] (lo < 0, hi > 1), with ρ constant out there. */
static int make_box(pbvr_pregen* pre, const pbvr_density_table* t, double lo, double hi)
{
  int extra = (lo < 0.0) + (hi > 1.0);
  int n = t->n + extra;
  pre->s_box = malloc(sizeof(double) * (size_t)n);
  pre->rho_box = malloc(sizeof(double) * (size_t)n);
  pre->cum_box = malloc(sizeof(double) * (size_t)n);
  if (!pre->s_box || !pre->rho_box || !pre->cum_box)
    return PBVR_ERR_MEMORY;
  int k = 0;
  if (lo < 0.0)
  {
    pre->s_box[k] = lo;
    pre->rho_box[k++] = t->rho[0];
  }
  for (int i = 0; i < t->n; ++i)
  {
    pre->s_box[k] = t->s[i];
    pre->rho_box[k++] = t->rho[i];
  }
  if (hi > 1.0)
  {
    pre->s_box[k] = hi;
    pre->rho_box[k++] = t->rho[t->n - 1];
  }
  pre->n = n;
  pre->cum_box[0] = 0.0;
  for (int i = 0; i + 1 < n; ++i)
    pre->cum_box[i + 1] = pre->cum_box[i] +
      0.5 * (pre->rho_box[i] + pre->rho_box[i + 1]) * (pre->s_box[i + 1] - pre->s_box[i]);
  /* Over [0, 1] exactly the table's M, so that the paper's box is unchanged. */
  pre->M = extra ? pre->cum_box[n - 1] : t->M;
  return PBVR_OK;
}

/* The box's mass below s = S_k + x in interval k (0 <= x <= its width). */
static double mass_below(const pbvr_pregen* pre, int k, double x)
{
  double w = pre->s_box[k + 1] - pre->s_box[k];
  double r0 = pre->rho_box[k], r1 = pre->rho_box[k + 1];
  return pre->cum_box[k] + (w > 0.0 ? x * (r0 + 0.5 * (r1 - r0) * x / w) : 0.0);
}

static int make_lookups(pbvr_pregen* pre)
{
  pre->nu = pre->N / 4 + 1;
  pre->u_first = malloc(sizeof(uint32_t) * (pre->nu + 1));
  pre->ninv = 4 * pre->n;
  pre->inv_first = malloc(sizeof(int) * ((size_t)pre->ninv + 1));
  if (!pre->u_first || !pre->inv_first)
    return PBVR_ERR_MEMORY;
  size_t i = 0;
  for (size_t j = 0; j <= pre->nu; ++j)
  {
    double x = (double)j / (double)pre->nu;
    while (i < pre->N && pre->ttu[3 * i + 2] < x)
      ++i;
    pre->u_first[j] = (uint32_t)i;
  }
  int k = 0;
  for (int j = 0; j <= pre->ninv; ++j)
  {
    double T = (double)j / pre->ninv * pre->M;
    while (k + 2 < pre->n && pre->cum_box[k + 1] <= T)
      ++k;
    pre->inv_first[j] = k;
  }
  return PBVR_OK;
}

static int make(pbvr_pregen* pre, const pbvr_density_table* t, double lo, double hi, size_t N,
  uint64_t seed)
{
  memset(pre, 0, sizeof(*pre));
  if (N == 0 || N > UINT32_MAX)
    return PBVR_ERR_ARGUMENT;
  pre->M = t->M;
  if (t->n == 0 || !(t->M > 0.0))
    return PBVR_OK; /* an empty TF: nothing to pre-generate */
  int err = make_box(pre, t, lo, hi);
  if (err != PBVR_OK)
  {
    pbvr_pregen_free(pre);
    return err;
  }
  pre->s = pbvr_alloc_large(sizeof(double) * N);
  pre->t1 = pbvr_alloc_large(sizeof(double) * N);
  pre->t2 = pbvr_alloc_large(sizeof(double) * N);
  pre->ttu = pbvr_alloc_large(sizeof(double) * 3 * N);
  size_t intervals = (size_t)pre->n - 1;
  size_t* count = malloc(sizeof(size_t) * intervals);
  double* remainder = malloc(sizeof(double) * intervals);
  if (!pre->s || !pre->t1 || !pre->t2 || !pre->ttu || !count || !remainder)
  {
    free(count);
    free(remainder);
    pbvr_pregen_free(pre);
    return PBVR_ERR_MEMORY;
  }
  pre->N = N;
  const double *S = pre->s_box, *rho = pre->rho_box, M = pre->M;

  /* N m_i / M per interval (eq. 2), floors plus the largest remainders. */
  size_t total = 0;
  for (size_t i = 0; i < intervals; ++i)
  {
    double m = 0.5 * (rho[i] + rho[i + 1]) * (S[i + 1] - S[i]);
    double share = (double)N * m / M;
    if (!isfinite(share)) /* N m overflows where ρ is near double's largest */
      share = (double)N * (m / M);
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

  /* The rejection method in each interval (von Neumann 1951); u = F(s) / M. */
  pbvr_rng rng = pbvr_rng_make(seed, 0, PBVR_STREAM_PREGEN);
  size_t k = 0;
  for (size_t i = 0; i < intervals; ++i)
  {
    double s0 = S[i], w = S[i + 1] - s0;
    double r0 = rho[i], r1 = rho[i + 1];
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
    sort_doubles(pre->s + first, count[i]);
    for (size_t j = first; j < k; ++j)
      pre->ttu[3 * j + 2] = fmin(1.0, fmax(0.0, mass_below(pre, (int)i, pre->s[j] - s0) / M));
  }
  for (size_t j = 0; j < N; ++j)
  {
    pre->ttu[3 * j] = pre->t1[j] = pbvr_rng_uniform(&rng);
    pre->ttu[3 * j + 1] = pre->t2[j] = pbvr_rng_uniform(&rng);
  }
  free(count);
  free(remainder);
  err = make_lookups(pre);
  if (err != PBVR_OK)
  {
    pbvr_pregen_free(pre);
    return err;
  }
  /* The index weighs a side along s as ten times one along t1 or t2: a
   * tet's s range is that of its values, typically a tenth of the TF's or
   * less, while its t1 and t2 span [0, 1] (the measured best of 1, 0.1,
   * 0.03 and 0.01 on the benchmark's meshes, within 15 %). */
  err = pbvr_layered_index_build(&pre->index, pre->t1, pre->t2, pre->s, N, 0.1);
  if (err != PBVR_OK)
    pbvr_pregen_free(pre);
  return err;
}

int pbvr_pregen_make(pbvr_pregen* pre, const pbvr_density_table* t, size_t N, uint64_t seed)
{
  return make(pre, t, 0.0, 1.0, N, seed);
}

int pbvr_pregen_make_covering(pbvr_pregen* pre, const pbvr_density_table* t,
  double value_min, double value_max, size_t N, uint64_t seed)
{
  double lo = 0.0, hi = 1.0;
  if (t->n > 0 && t->range_max > t->range_min)
  {
    double width = t->range_max - t->range_min;
    double a = (value_min - t->range_min) / width, b = (value_max - t->range_min) / width;
    if (t->rho[0] > 0.0 && isfinite(a) && a < 0.0)
      lo = a;
    if (t->rho[t->n - 1] > 0.0 && isfinite(b) && b > 1.0)
      hi = b;
  }
  return make(pre, t, lo, hi, N, seed);
}

/* Interval k of the box with s_box[k] <= s < s_box[k+1], clamped. */
static int box_interval(const pbvr_pregen* pre, double s)
{
  int lo = 0, hi = pre->n - 1; /* s_box[lo] <= s < s_box[hi] */
  if (!(s > pre->s_box[0]))
    return 0;
  if (s >= pre->s_box[hi])
    return hi - 1;
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (pre->s_box[mid] <= s)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* F(s) / M, clamped to [0, 1]. */
static double box_cdf(const pbvr_pregen* pre, double s)
{
  if (pre->n < 2)
    return 0.0;
  int k = box_interval(pre, s);
  double s0 = pre->s_box[k], w = pre->s_box[k + 1] - s0;
  double x = fmin(fmax(s - s0, 0.0), w);
  return fmin(1.0, fmax(0.0, mass_below(pre, k, x) / pre->M));
}

/* The interval of the box whose mass holds u M: cum_box[k] <= u M. */
static int inverse_interval(const pbvr_pregen* pre, double u)
{
  double T = u * pre->M;
  double jf = u * pre->ninv;
  int k = pre->inv_first[jf <= 0.0 ? 0 : (jf >= pre->ninv ? pre->ninv : (int)jf)];
  while (k + 2 < pre->n && pre->cum_box[k + 1] <= T)
    ++k;
  return k;
}

/* F^-1 within interval k: r0 x + (r1 - r0) x^2 / (2 w) = u M - cum_box[k],
 * the root in [0, w], in the form without cancellation. */
static double inverse_in(const pbvr_pregen* pre, int k, double u)
{
  double s0 = pre->s_box[k], w = pre->s_box[k + 1] - s0;
  double r0 = pre->rho_box[k], r1 = pre->rho_box[k + 1];
  double d = u * pre->M - pre->cum_box[k];
  double a = 0.5 * (r1 - r0) / w;
  double disc = r0 * r0 + 4.0 * a * d;
  double den = r0 + sqrt(disc > 0.0 ? disc : 0.0);
  double x = den > 0.0 ? 2.0 * d / den : 0.0;
  x = x > 0.0 ? x : 0.0;
  return s0 + (x < w ? x : w);
}

double pbvr_pregen_inverse(const pbvr_pregen* pre, double u)
{
  return inverse_in(pre, inverse_interval(pre, u), u);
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
  cell->S_min = S_min;
  cell->S_max = S_max;
  cell->U0 = box_cdf(pre, S_min);
  cell->U1 = box_cdf(pre, S_max);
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

/* ---- the independent mode ---- */

static double wrap(double v)
{
  return v >= 1.0 ? v - 1.0 : v;
}

pbvr_layered_shift pbvr_layered_pass_shift(uint64_t seed, uint64_t key, int pass)
{
  pbvr_rng rng = pbvr_rng_make(seed, key, PBVR_STREAM_SHIFT + 4 * (uint64_t)pass);
  pbvr_layered_shift r;
  r.t1 = pbvr_rng_uniform(&rng);
  r.t2 = pbvr_rng_uniform(&rng);
  r.u = pbvr_rng_uniform(&rng);
  return r;
}

void pbvr_layered_shifted(
  const pbvr_pregen* pre, const pbvr_layered_shift* r, uint32_t i, double q[3])
{
  const double* p = pre->ttu + 3 * (size_t)i;
  q[0] = wrap(p[0] + r->t1);
  q[1] = wrap(p[1] + r->t2);
  q[2] = pbvr_pregen_inverse(pre, wrap(p[2] + r->u)); /* as shifted_inside solves it */
}

/* The first particle with u >= x, and the first with u > x. */
static size_t u_bound(const pbvr_pregen* pre, double x)
{
  double jf = x * (double)pre->nu;
  size_t i = pre->u_first[jf <= 0.0 ? 0 : (jf >= (double)pre->nu ? pre->nu : (size_t)jf)];
  while (i < pre->N && pre->ttu[3 * i + 2] < x)
    ++i;
  return i;
}

static size_t u_after(const pbvr_pregen* pre, double x)
{
  size_t i = u_bound(pre, x);
  while (i < pre->N && pre->ttu[3 * i + 2] <= x)
    ++i;
  return i;
}

/* The shifted set's slab: the unshifted indices whose shifted u lies in the
 * slab's [F(S_min), F(S_max)] / M (a hair wider: a particle just outside
 * fails the insertion test anyway), one run or two where it wraps. */
typedef struct runs
{
  size_t b[2], e[2], W;
} runs;

static runs shifted_slab(const pbvr_pregen* pre, const pbvr_layered_cell* cell, double r)
{
  double U0 = cell->U0 - 1e-12, U1 = cell->U1 + 1e-12;
  double A = U0 - r, B = U1 - r;
  runs R = { { 0, 0 }, { 0, 0 }, 0 };
  if (B - A >= 1.0)
  {
    R.e[0] = pre->N;
  }
  else if (A >= 0.0)
  {
    R.b[0] = u_bound(pre, A);
    R.e[0] = u_after(pre, B);
  }
  else if (B < 0.0)
  {
    R.b[0] = u_bound(pre, A + 1.0);
    R.e[0] = u_after(pre, B + 1.0);
  }
  else
  {
    R.b[0] = u_bound(pre, A + 1.0);
    R.e[0] = pre->N;
    R.b[1] = 0;
    R.e[1] = u_after(pre, B);
  }
  for (int k = 0; k < 2; ++k)
    R.e[k] = R.e[k] > R.b[k] ? R.e[k] : R.b[k];
  R.W = (R.e[0] - R.b[0]) + (R.e[1] - R.b[1]);
  return R;
}

static uint32_t run_index(const runs* R, size_t j)
{
  size_t first = R->e[0] - R->b[0];
  return (uint32_t)(j < first ? R->b[0] + j : R->b[1] + (j - first));
}

/* The prefilter of shifted_inside: each coordinate b_c = w_c (t1, t2) +
 * K_c2 s, with the rounding margin of the box's largest magnitudes. */
typedef struct prefilter
{
  double w[4][3]; /* K_c0, K_c1, k0_c; the fourth is the sum */
  double ks[4];   /* K_c2 */
  double m[4];
} prefilter;

static void prefilter_make(prefilter* f, const pbvr_pregen* pre, const pbvr_layered_cell* cell)
{
  const double S = fmax(fabs(pre->s_box[0]), fabs(pre->s_box[pre->n - 1]));
  for (int j = 0; j < 3; ++j)
    f->w[3][j] = 0.0;
  f->ks[3] = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    f->w[c][0] = cell->K[c][0];
    f->w[c][1] = cell->K[c][1];
    f->w[c][2] = cell->k0[c];
    f->ks[c] = cell->K[c][2];
    f->m[c] = 1e-9 * (fabs(f->w[c][0]) + fabs(f->w[c][1]) + fabs(f->ks[c]) * S + fabs(f->w[c][2]) + 1.0);
    for (int j = 0; j < 3; ++j)
      f->w[3][j] += f->w[c][j];
    f->ks[3] += f->ks[c];
  }
  f->m[3] = f->m[0] + f->m[1] + f->m[2];
}

/* Whether shifted particle i is inside Tet''. Before its s is solved for,
 * the interval of the box that holds it bounds s, and a coordinate that is
 * negative over that whole interval (by more than a rounding margin) rules
 * the particle out: most candidates outside go without the square root. */
static int shifted_inside(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const prefilter* f, const pbvr_layered_shift* r, uint32_t i)
{
  const double* p = pre->ttu + 3 * (size_t)i;
  const double t1 = wrap(p[0] + r->t1), t2 = wrap(p[1] + r->t2), u = wrap(p[2] + r->u);
  const int k = inverse_interval(pre, u);
  const double s_lo = pre->s_box[k], s_hi = pre->s_box[k + 1];
  int out = 0;
  for (int c = 0; c < 3; ++c)
  {
    double v = f->w[c][0] * t1 + f->w[c][1] * t2 + f->w[c][2];
    out |= v + (f->ks[c] > 0.0 ? f->ks[c] * s_hi : f->ks[c] * s_lo) < -f->m[c];
  }
  /* the fourth: b0 + b1 + b2 <= 1 */
  double v3 = f->w[3][0] * t1 + f->w[3][1] * t2 + f->w[3][2];
  out |= v3 + (f->ks[3] > 0.0 ? f->ks[3] * s_lo : f->ks[3] * s_hi) > 1.0 + f->m[3];
  if (out)
    return 0;
  return pbvr_layered_inside(cell, t1, t2, inverse_in(pre, k, u));
}

/* Inserts i into the open-addressed set (capacity mask + 1, empty slots
 * UINT32_MAX); returns 0 when it was there already. */
static int set_insert(uint32_t* set, uint32_t mask, uint32_t i)
{
  uint32_t h = (uint32_t)((i * 0x9E3779B1u) & mask);
  while (set[h] != UINT32_MAX)
  {
    if (set[h] == i)
      return 0;
    h = (h + 1) & mask;
  }
  set[h] = i;
  return 1;
}

#define PBVR_SHIFT_LINEAR 32
size_t pbvr_layered_choose_shifted(const pbvr_pregen* pre, const pbvr_layered_cell* cell,
  const pbvr_layered_shift* r, size_t take, size_t N_in, pbvr_rng* rng, uint32_t* chosen,
  uint32_t* table)
{
  if (take == 0)
    return 0;
  runs R = shifted_slab(pre, cell, r->u);
  if (R.W == 0)
    return 0;
  prefilter f;
  prefilter_make(&f, pre, cell);
  /* Uniform candidates from the shifted slab, kept if inside and new (a
   * uniform subset), at about take W / N_in tests; given up for the full
   * list after eight times that (N_in' may be short of take). */
  size_t cap = 1; /* the set of the chosen: a power of two, at least 2 take */
  while (cap < 2 * take)
    cap *= 2;
  if (take <= N_in && (take <= PBVR_SHIFT_LINEAR || cap <= pre->N))
  {
    uint32_t mask = 0;
    if (take > PBVR_SHIFT_LINEAR)
    {
      mask = (uint32_t)(cap - 1);
      memset(table, 0xff, sizeof(uint32_t) * cap);
    }
    double expected = (double)take * (double)R.W / (double)N_in;
    size_t budget = 64 + (size_t)(8.0 * expected);
    size_t found = 0;
    for (size_t tries = 0; tries < budget && found < take; ++tries)
    {
      uint32_t i = run_index(&R, pbvr_rng_below(rng, (uint32_t)R.W));
      if (!shifted_inside(pre, cell, &f, r, i))
        continue;
      int fresh = 1;
      if (take > PBVR_SHIFT_LINEAR)
        fresh = set_insert(table, mask, i);
      else
        for (size_t q = 0; q < found && fresh; ++q)
          fresh = chosen[q] != i;
      if (fresh)
        chosen[found++] = i;
    }
    if (found == take)
      return take;
  }
  /* The list of the shifted set's particles inside, and a partial
   * Fisher-Yates shuffle of it. */
  size_t n = 0;
  for (int k = 0; k < 2; ++k)
    for (size_t i = R.b[k]; i < R.e[k]; ++i)
      if (shifted_inside(pre, cell, &f, r, (uint32_t)i))
        chosen[n++] = (uint32_t)i;
  size_t m = take < n ? take : n;
  pbvr_rng_choose(rng, chosen, n, m);
  return m;
}
