/* Pre-generation (the paper's section 3.1), pbvr_layered.h: N particles in
 * the regular box (t1, t2, s), uniform in t1 and t2, of density ρ(s) along
 * s; interval [S_i, S_{i+1}] of the box's density gets N m_i / M of them
 * (eq. 2, the largest remainders making the total exactly N), placed by the
 * rejection method against max(ρ_i, ρ_{i+1}). The box spans the TF's range
 * (the paper's) or also the data's beyond it (the covering box); its mass
 * F(s) along s, the lookups of F^-1 and of u = F(s) / M, and the index that
 * counts N_in (pbvr_layered_index.h) are made here too.
 */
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

/* Eq. 2: N m_i / M particles in interval i of the box's density, floors
 * plus the largest remainders, so that the total is exactly N. */
static void shares(const pbvr_pregen* pre, size_t N, size_t* count, double* remainder)
{
  const double *S = pre->s_box, *rho = pre->rho_box, M = pre->M;
  const size_t intervals = (size_t)pre->n - 1;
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
}

/* The rejection method in each interval (von Neumann 1951), its particles
 * sorted by s, u = F(s) / M; then t1 and t2, uniform. */
static void draw(pbvr_pregen* pre, const size_t* count, uint64_t seed)
{
  const double *S = pre->s_box, *rho = pre->rho_box, M = pre->M;
  const size_t intervals = (size_t)pre->n - 1;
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
  for (size_t j = 0; j < pre->N; ++j)
  {
    pre->ttu[3 * j] = pre->t1[j] = pbvr_rng_uniform(&rng);
    pre->ttu[3 * j + 1] = pre->t2[j] = pbvr_rng_uniform(&rng);
  }
}

/* The particles of a box made by make_box: shares, draws, lookups, index. */
static int make_particles(pbvr_pregen* pre, size_t N, uint64_t seed)
{
  pre->s = pbvr_alloc_large(sizeof(double) * N);
  pre->t1 = pbvr_alloc_large(sizeof(double) * N);
  pre->t2 = pbvr_alloc_large(sizeof(double) * N);
  pre->ttu = pbvr_alloc_large(sizeof(double) * 3 * N);
  size_t intervals = (size_t)pre->n - 1;
  size_t* count = malloc(sizeof(size_t) * intervals);
  double* remainder = malloc(sizeof(double) * intervals);
  int err = PBVR_ERR_MEMORY;
  if (pre->s && pre->t1 && pre->t2 && pre->ttu && count && remainder)
  {
    pre->N = N;
    shares(pre, N, count, remainder);
    draw(pre, count, seed);
    err = make_lookups(pre);
  }
  free(count);
  free(remainder);
  /* The index weighs a side along s as ten times one along t1 or t2: a
   * tet's s range is that of its values, typically a tenth of the TF's or
   * less, while its t1 and t2 span [0, 1] (the measured best of 1, 0.1,
   * 0.03 and 0.01 on the benchmark's meshes, within 15 %). */
  if (err == PBVR_OK)
    err = pbvr_layered_index_build(&pre->index, pre->t1, pre->t2, pre->s, N, 0.1);
  return err;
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
  if (err == PBVR_OK)
    err = make_particles(pre, N, seed);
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
  return pbvr_knot_search(pre->s_box, lo, hi, s);
}

double pbvr_pregen_cdf(const pbvr_pregen* pre, double s)
{
  if (pre->n < 2)
    return 0.0;
  int k = box_interval(pre, s);
  double s0 = pre->s_box[k], w = pre->s_box[k + 1] - s0;
  double x = fmin(fmax(s - s0, 0.0), w);
  return fmin(1.0, fmax(0.0, mass_below(pre, k, x) / pre->M));
}
