#include "pbvr_density.h"

#include "pbvr_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double pbvr_opacity_eval(const double* x, const double* alpha, int npoints, double S)
{
  if (npoints <= 0)
    return 0.0;
  if (S <= x[0])
    return alpha[0];
  if (S >= x[npoints - 1])
    return alpha[npoints - 1];
  int lo = 0, hi = npoints - 1; /* x[lo] <= S < x[hi] */
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (x[mid] <= S)
      lo = mid;
    else
      hi = mid;
  }
  double w = x[hi] - x[lo];
  if (w <= 0.0)
    return alpha[hi];
  double f = (S - x[lo]) / w;
  return alpha[lo] + f * (alpha[hi] - alpha[lo]);
}

static double density_of_opacity(double a, double u, double l)
{
  if (a <= 0.0)
    return 0.0;
  if (a > PBVR_ALPHA_CAP)
    a = PBVR_ALPHA_CAP;
  return -log1p(-a) / (u * l * l);
}

static int compare_double(const void* a, const void* b)
{
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

int pbvr_density_build(pbvr_density_table* t, const double* x, const double* alpha,
  int npoints, double range_min, double range_max, double u, double l, int resolution)
{
  memset(t, 0, sizeof(*t));
  t->range_min = range_min;
  t->range_max = range_max;
  t->unit_distance = u;
  t->particle_side = l;
  if (npoints < 1 || resolution < 1 || !(u > 0.0) || !(l > 0.0) || !isfinite(u) ||
    !isfinite(l) || !isfinite(range_min) || !isfinite(range_max) || !(range_max > range_min))
    return PBVR_ERR_ARGUMENT;
  int any = 0;
  for (int i = 0; i < npoints; ++i)
  {
    if (!isfinite(x[i]) || !(alpha[i] >= 0.0 && alpha[i] <= 1.0))
      return PBVR_ERR_ARGUMENT;
    if (i > 0 && x[i] < x[i - 1])
      return PBVR_ERR_ARGUMENT;
    any |= alpha[i] > 0.0;
  }
  if (!any)
    return PBVR_OK; /* the empty table */

  /* Knot positions: the uniform grid, then every control point inside (0, 1).
   * A control point repeated at one x (a step in α) gives two knots at one s:
   * an interval of zero width that carries the jump. */
  int cap = resolution + 1 + 2 * npoints;
  t->s = malloc(sizeof(double) * (size_t)cap);
  t->rho = malloc(sizeof(double) * (size_t)cap);
  t->cum = malloc(sizeof(double) * (size_t)cap);
  if (!t->s || !t->rho || !t->cum)
  {
    pbvr_density_free(t);
    return PBVR_ERR_MEMORY;
  }
  double width = range_max - range_min;
  int n = 0;
  double* xn = malloc(sizeof(double) * (size_t)npoints); /* control points, normalised */
  if (!xn)
  {
    pbvr_density_free(t);
    return PBVR_ERR_MEMORY;
  }
  for (int i = 0; i < npoints; ++i)
  {
    xn[i] = (x[i] - range_min) / width;
    if (xn[i] > 0.0 && xn[i] < 1.0)
      t->s[n++] = xn[i];
  }
  /* Uniform knots, except where α is constant between the control points
   * around them (ρ is constant there: the knot would change nothing). So a
   * narrow peak on a zero background costs a handful of knots, not all. */
  for (int k = 0, i = 0; k <= resolution; ++k)
  {
    double s = (double)k / resolution;
    while (i < npoints && xn[i] <= s)
      ++i; /* xn[i-1] <= s < xn[i] */
    int constant = (i == 0 || i == npoints) || alpha[i - 1] == alpha[i];
    if (k == 0 || k == resolution || !constant)
      t->s[n++] = s;
  }
  qsort(t->s, (size_t)n, sizeof(double), compare_double);
  int unique = 0;
  for (int k = 0; k < n; ++k)
    if (unique == 0 || t->s[k] != t->s[unique - 1])
      t->s[unique++] = t->s[k];

  /* ρ at each knot. Where the opacity steps (control points repeated at one
   * x), the knot is doubled: the left copy takes the first point's α, the
   * right copy the last one's. Work from the end so the doubling can shift
   * knots right in place (cap leaves room for one extra knot per point). */
  int m = unique;
  for (int k = 0; k < unique; ++k)
  {
    for (int i = 1; i < npoints; ++i)
      if (xn[i] == t->s[k] && xn[i - 1] == t->s[k])
      {
        ++m;
        break;
      }
  }
  int w = m;
  for (int k = unique - 1; k >= 0; --k)
  {
    double s = t->s[k];
    double a_right = pbvr_opacity_eval(xn, alpha, npoints, s);
    int first = -1;
    for (int i = 0; i < npoints; ++i)
      if (xn[i] == s)
      {
        first = i;
        break;
      }
    --w;
    t->s[w] = s;
    t->rho[w] = density_of_opacity(a_right, u, l);
    if (first >= 0 && first + 1 < npoints && xn[first + 1] == s)
    {
      --w;
      t->s[w] = s;
      t->rho[w] = density_of_opacity(alpha[first], u, l);
    }
  }
  free(xn);
  t->n = m;

  /* eq. 2: m_i = (ρ_i + ρ_{i+1}) (S_{i+1} - S_i) / 2, accumulated. */
  t->cum[0] = 0.0;
  t->rho_max = t->rho[0];
  for (int k = 1; k < m; ++k)
  {
    t->cum[k] = t->cum[k - 1] + 0.5 * (t->rho[k - 1] + t->rho[k]) * (t->s[k] - t->s[k - 1]);
    if (t->rho[k] > t->rho_max)
      t->rho_max = t->rho[k];
  }
  t->M = t->cum[m - 1];
  if (!isfinite(t->M)) /* l² u so small that ρ overflows: no table can be made */
  {
    pbvr_density_free(t);
    return PBVR_ERR_ARGUMENT;
  }

  t->nbuckets = 2 * m;
  t->bucket = malloc(sizeof(int) * (size_t)t->nbuckets);
  if (!t->bucket)
  {
    pbvr_density_free(t);
    return PBVR_ERR_MEMORY;
  }
  for (int j = 0, k = 0; j < t->nbuckets; ++j)
  {
    double at = (double)j / t->nbuckets;
    while (k + 1 < m - 1 && t->s[k + 1] <= at)
      ++k;
    t->bucket[j] = k;
  }
  return PBVR_OK;
}

void pbvr_density_free(pbvr_density_table* t)
{
  free(t->s);
  free(t->rho);
  free(t->cum);
  free(t->bucket);
  t->s = t->rho = t->cum = NULL;
  t->bucket = NULL;
  t->nbuckets = 0;
  t->n = 0;
  t->M = 0.0;
  t->rho_max = 0.0;
}

int pbvr_density_interval(const pbvr_density_table* t, double s)
{
  int lo = 0, hi = t->n - 1;
  if (s <= t->s[0])
    return 0;
  if (s >= t->s[hi])
    return hi - 1;
  if (t->bucket)
  {
    /* The largest k <= n - 2 with s[k] <= s, as the search below finds. */
    double f = s * t->nbuckets;
    int j = f < t->nbuckets ? (int)f : t->nbuckets - 1;
    int k = t->bucket[j];
    while (k > 0 && t->s[k] > s) /* f rounded up across a bucket's edge */
      --k;
    while (k + 1 < hi && t->s[k + 1] <= s)
      ++k;
    return k;
  }
  return pbvr_knot_search(t->s, lo, hi, s); /* s[lo] <= s < s[hi] */
}

double pbvr_density_eval(const pbvr_density_table* t, double s)
{
  if (t->n == 0)
    return 0.0;
  if (s <= 0.0)
    return t->rho[0];
  if (s >= 1.0)
    return t->rho[t->n - 1];
  int k = pbvr_density_interval(t, s);
  double w = t->s[k + 1] - t->s[k];
  if (w <= 0.0)
    return t->rho[k + 1];
  return t->rho[k] + (s - t->s[k]) / w * (t->rho[k + 1] - t->rho[k]);
}

double pbvr_density_integral(const pbvr_density_table* t, double s)
{
  if (t->n == 0)
    return 0.0;
  if (s <= 0.0)
    return t->rho[0] * s;
  if (s >= 1.0)
    return t->M + t->rho[t->n - 1] * (s - 1.0);
  int k = pbvr_density_interval(t, s);
  return t->cum[k] + 0.5 * (s - t->s[k]) * (t->rho[k] + pbvr_density_eval(t, s));
}

double pbvr_density_max(const pbvr_density_table* t, double a, double b)
{
  if (t->n == 0)
    return 0.0;
  double r = pbvr_density_eval(t, a);
  double rb = pbvr_density_eval(t, b);
  if (rb > r)
    r = rb;
  if (b <= 0.0 || a >= 1.0)
    return r;
  for (int k = pbvr_density_interval(t, a) + 1; k < t->n && t->s[k] <= b; ++k)
    if (t->rho[k] > r)
      r = t->rho[k];
  return r;
}

int pbvr_density_support(const pbvr_density_table* t, double* lo, double* hi)
{
  int first = 0, last = t->n - 1;
  while (first < t->n && !(t->rho[first] > 0.0))
    ++first;
  while (last >= 0 && !(t->rho[last] > 0.0))
    --last;
  if (first > last)
    return 0;
  /* ρ is linear between knots: zero at the knots either side of the run. */
  *lo = first > 0 ? t->s[first - 1] : -INFINITY;
  *hi = last < t->n - 1 ? t->s[last + 1] : INFINITY;
  return 1;
}
