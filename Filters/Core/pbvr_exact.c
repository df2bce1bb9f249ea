#include "pbvr_exact.h"

#include <math.h>

/* M(x), x = s - t0, on the three B-spline intervals, with d1 = t1 - t0,
 * d2 = t2 - t0, D = t3 - t0. The coefficients of a section are only set
 * (and the section only used) where its interval has positive width, so no
 * denominator is zero. */
typedef struct bspline
{
  double d1, d2, D;
  double c0, c1a, c1b, c2;
} bspline;

static void bspline_init(bspline* m, double d1, double d2, double D)
{
  m->d1 = d1;
  m->d2 = d2;
  m->D = D;
  m->c0 = d1 > 0.0 ? 3.0 / (D * d2 * d1) : 0.0;
  m->c1a = d2 > d1 ? 3.0 / (D * d2 * (d2 - d1)) : 0.0;
  m->c1b = d2 > d1 ? 3.0 / (D * (D - d1) * (d2 - d1)) : 0.0;
  m->c2 = D > d2 ? 3.0 / (D * (D - d1) * (D - d2)) : 0.0;
}

static double bspline_eval(const bspline* m, int section, double x)
{
  switch (section)
  {
    case 0:
      return m->c0 * x * x;
    case 1:
      return m->c1a * x * (m->d2 - x) + m->c1b * (m->D - x) * (x - m->d1);
    default:
      return m->c2 * (m->D - x) * (m->D - x);
  }
}

/* ρ at s on the linear piece between knots k-1 and k (constant beyond the
 * table: k == 0 before it, k == n after it). */
static double rho_between(const pbvr_density_table* t, int k, double s)
{
  if (k <= 0)
    return t->rho[0];
  if (k >= t->n)
    return t->rho[t->n - 1];
  double w = t->s[k] - t->s[k - 1];
  return t->rho[k - 1] + (s - t->s[k - 1]) / w * (t->rho[k] - t->rho[k - 1]);
}

size_t pbvr_exact_pieces(const pbvr_density_table* t, const pbvr_tet* tet, pbvr_exact_piece* out)
{
  if (t->n == 0 || (tet->status != PBVR_TET_OK && tet->status != PBVR_TET_FLAT))
    return 0;
  double t0 = tet->t0;
  double d1 = tet->d[1], d2 = tet->d[2], D = tet->d[3];
  if (!(D > 0.0))
  {
    double r = pbvr_density_eval(t, t0);
    out[0].x0 = 0.0;
    out[0].h = 0.0;
    out[0].c[0] = out[0].c[1] = out[0].c[2] = out[0].c[3] = r;
    out[0].cum = r;
    out[0].section = -1;
    return 1;
  }
  bspline m;
  bspline_init(&m, d1, d2, D);
  /* k: the first knot of ρ above the current piece's start. */
  int k = 0;
  if (t0 >= t->s[0])
    k = pbvr_density_interval(t, t0) + 1;
  const double bounds[3] = { d1, d2, D };
  size_t np = 0;
  double cum = 0.0;
  double xa = 0.0;
  int section = 0;
  /* ρ and M at the current piece's start, carried over from the end of the
   * last piece (both are continuous); t0 + xa can land one rounding step
   * past a knot where ρ falls to 0: the linear extrapolation is then slightly
   * negative, and clamped. */
  double ra = rho_between(t, k, t0);
  ra = ra > 0.0 ? ra : 0.0;
  double m0 = 0.0; /* M(0) = 0 */
  while (section < 3)
  {
    double xb = bounds[section];
    int at_knot = 0;
    if (k < t->n)
    {
      double xk = t->s[k] - t0;
      if (xk <= xa)
      {
        ++k; /* a knot at or below the start; where knots repeat (a step), ρ jumps there */
        ra = rho_between(t, k, t0 + xa);
        ra = ra > 0.0 ? ra : 0.0;
        continue;
      }
      if (xk < xb)
      {
        xb = xk;
        at_knot = 1;
      }
    }
    double h = xb - xa;
    if (h > 0.0)
    {
      double rb = at_knot ? t->rho[k] : rho_between(t, k, t0 + xb);
      rb = rb > 0.0 ? rb : 0.0;
      double m2 = bspline_eval(&m, section, xb);
      double m1 = 2.0 * bspline_eval(&m, section, 0.5 * (xa + xb)) - 0.5 * (m0 + m2);
      if (m1 < 0.0) /* rounding only: the exact coefficient is >= 0 */
        m1 = 0.0;
      pbvr_exact_piece* p = &out[np];
      p->x0 = xa;
      p->h = h;
      p->c[0] = ra * m0;
      p->c[1] = (rb * m0 + 2.0 * ra * m1) / 3.0;
      p->c[2] = (2.0 * rb * m1 + ra * m2) / 3.0;
      p->c[3] = rb * m2;
      double mass = 0.25 * h * (p->c[0] + p->c[1] + p->c[2] + p->c[3]);
      if (mass > 0.0) /* pieces without mass are never drawn: leave them out */
      {
        cum += mass;
        p->cum = cum;
        p->section = section;
        ++np;
      }
      ra = rb;
      m0 = m2;
    }
    xa = xb;
    if (at_knot)
      ++k;
    else
    {
      ++section;
      /* M at a section's start from that section's own formula (the same
       * value up to rounding, but the formula the piece uses). */
      if (section < 3)
        m0 = bspline_eval(&m, section, xa);
    }
  }
  return np;
}

/* Where ρ is linear over the cell's whole range [t0, t3], ∫ ρ M ds is ρ at
 * the mean of M, and M is the density of the scalar at a uniform point of
 * the cell, whose mean is the mean of the four vertex values: n = V ρ(t̄)
 * with no pieces to build. Returns 0 when ρ is not one linear piece there
 * (or the piece has zero width). */
int pbvr_exact_count_on_one_piece(const pbvr_density_table* t, const pbvr_tet* tet, double* n)
{
  if (t->n == 0 || tet->status != PBVR_TET_OK)
    return 0;
  double a = tet->t0, b = tet->t0 + tet->d[3];
  double mean = tet->t0 + 0.25 * (tet->d[1] + tet->d[2] + tet->d[3]);
  double r;
  if (b <= t->s[0])
    r = t->rho[0];
  else if (a >= t->s[t->n - 1])
    r = t->rho[t->n - 1];
  else
  {
    if (a < t->s[0])
      return 0;
    int k = pbvr_density_interval(t, a);
    double w = t->s[k + 1] - t->s[k];
    if (!(b <= t->s[k + 1]) || !(w > 0.0))
      return 0;
    r = t->rho[k] + (mean - t->s[k]) / w * (t->rho[k + 1] - t->rho[k]);
    r = r > 0.0 ? r : 0.0; /* rounding past a knot where ρ falls to 0 */
  }
  *n = tet->volume * r;
  return 1;
}

double pbvr_exact_count(const pbvr_density_table* t, const pbvr_tet* tet, pbvr_exact_piece* scratch)
{
  double n;
  if (pbvr_exact_count_on_one_piece(t, tet, &n))
    return n;
  size_t np = pbvr_exact_pieces(t, tet, scratch);
  return np ? tet->volume * scratch[np - 1].cum : 0.0;
}

/* The k-th smallest (k = 0..3) of four uniforms: a Beta(k+1, 4-k) draw.
 * A min/max sorting network on the 53-bit integers behind the uniforms:
 * integer minima and maxima compile to conditional moves, so there is no
 * data-dependent branch to mispredict. */
static double order_statistic_of_four(pbvr_rng* rng, int k)
{
  int64_t a = (int64_t)(pbvr_rng_next(rng) >> 11), b = (int64_t)(pbvr_rng_next(rng) >> 11);
  int64_t c = (int64_t)(pbvr_rng_next(rng) >> 11), d = (int64_t)(pbvr_rng_next(rng) >> 11);
#define PBVR_MIN(x, y) ((x) < (y) ? (x) : (y))
#define PBVR_MAX(x, y) ((x) < (y) ? (y) : (x))
  int64_t lo1 = PBVR_MIN(a, b), hi1 = PBVR_MAX(a, b), lo2 = PBVR_MIN(c, d), hi2 = PBVR_MAX(c, d);
  int64_t m1 = PBVR_MAX(lo1, lo2), m2 = PBVR_MIN(hi1, hi2);
  int64_t u[4] = { PBVR_MIN(lo1, lo2), PBVR_MIN(m1, m2), PBVR_MAX(m1, m2), PBVR_MAX(hi1, hi2) };
#undef PBVR_MIN
#undef PBVR_MAX
  return (double)u[k] * 0x1.0p-53;
}

/* The point at x on the edge from sorted vertex i to sorted vertex j. */
static void edge_point(const pbvr_tet* tet, int i, int j, double x, double out[3])
{
  const double* a = tet->p[tet->order[i]];
  const double* b = tet->p[tet->order[j]];
  double f = (x - tet->d[i]) / (tet->d[j] - tet->d[i]);
  if (!(f > 0.0))
    f = 0.0;
  else if (f > 1.0)
    f = 1.0;
  for (int c = 0; c < 3; ++c)
    out[c] = a[c] + f * (b[c] - a[c]);
}

/* Twice the area of a triangle in the cross-section plane: the section's
 * normal is the gradient, so the area is a projection onto it (no sqrt). */
static double section_area2(const double g[3], const double a[3], const double b[3], const double c[3])
{
  double u[3], v[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
  }
  return fabs(g[0] * (u[1] * v[2] - u[2] * v[1]) + g[1] * (u[2] * v[0] - u[0] * v[2]) +
    g[2] * (u[0] * v[1] - u[1] * v[0]));
}

void pbvr_exact_alias_build(
  const pbvr_exact_piece* pieces, size_t np, pbvr_exact_alias* table, uint32_t* work)
{
  uint32_t* small = work;
  uint32_t* large = work + np;
  size_t ns = 0, nl = 0;
  double scale = (double)np / pieces[np - 1].cum;
  for (size_t i = 0; i < np; ++i)
  {
    double mass = pieces[i].cum - (i ? pieces[i - 1].cum : 0.0);
    table[i].prob = mass * scale;
    table[i].alias = (uint32_t)i;
    if (table[i].prob < 1.0)
      small[ns++] = (uint32_t)i;
    else
      large[nl++] = (uint32_t)i;
  }
  while (ns > 0 && nl > 0)
  {
    uint32_t s = small[--ns], l = large[nl - 1];
    table[s].alias = l;
    table[l].prob -= 1.0 - table[s].prob;
    if (table[l].prob < 1.0)
    {
      --nl;
      small[ns++] = l;
    }
  }
  /* What is left is 1 up to rounding. */
  while (nl > 0)
    table[large[--nl]].prob = 1.0;
  while (ns > 0)
    table[small[--ns]].prob = 1.0;
}

void pbvr_exact_draw(const pbvr_tet* tet, const pbvr_exact_piece* pieces, size_t np,
  const pbvr_exact_alias* alias, pbvr_rng* rng, double x[3], double* s)
{
  /* The piece: from the alias table, or the first with cum > target. A
   * linear scan mispredicts once (at its end); a binary search at every
   * level, so it is only worth it for many pieces. */
  const pbvr_exact_piece* p = pieces;
  if (np > 1 && alias)
  {
    double u = pbvr_rng_uniform(rng) * (double)np;
    size_t i = (size_t)u;
    i = i < np ? i : np - 1;
    size_t j = alias[i].alias;
    p = pieces + ((u - (double)i) < alias[i].prob ? i : j);
  }
  else if (np > 1)
  {
    double target = pbvr_rng_uniform(rng) * pieces[np - 1].cum;
    const pbvr_exact_piece* last = pieces + np - 1;
    if (np > 48)
    {
      size_t lo = 0, hi = np - 1;
      while (lo < hi)
      {
        size_t mid = (lo + hi) / 2;
        if (pieces[mid].cum > target)
          hi = mid;
        else
          lo = mid + 1;
      }
      p = pieces + lo;
    }
    else
      while (p < last && p->cum <= target)
        ++p;
  }
  if (p->section < 0) /* flat cell */
  {
    pbvr_tet_uniform_point(tet, rng, x);
    *s = tet->t0;
    return;
  }
  double csum = p->c[0] + p->c[1] + p->c[2] + p->c[3];
  double r = pbvr_rng_uniform(rng) * csum;
  double c01 = p->c[0] + p->c[1];
  int i = (r >= p->c[0]) + (r >= c01) + (r >= c01 + p->c[2]); /* the Bernstein term */
  double xs = p->x0 + order_statistic_of_four(rng, i) * p->h;
  *s = tet->t0 + xs;

  double a[3], b[3], c[3], d[3];
  switch (p->section)
  {
    case 0:
      edge_point(tet, 0, 1, xs, a);
      edge_point(tet, 0, 2, xs, b);
      edge_point(tet, 0, 3, xs, c);
      pbvr_uniform_in_triangle(a, b, c, rng, x);
      break;
    case 1:
    {
      edge_point(tet, 0, 2, xs, a);
      edge_point(tet, 0, 3, xs, b);
      edge_point(tet, 1, 3, xs, c);
      edge_point(tet, 1, 2, xs, d);
      double abc = section_area2(tet->g, a, b, c);
      double acd = section_area2(tet->g, a, c, d);
      int first = pbvr_rng_uniform(rng) * (abc + acd) < abc;
      const double* second = first ? b : c; /* pointer selects: no branch */
      const double* third = first ? c : d;
      pbvr_uniform_in_triangle(a, second, third, rng, x);
      break;
    }
    default:
      edge_point(tet, 0, 3, xs, a);
      edge_point(tet, 1, 3, xs, b);
      edge_point(tet, 2, 3, xs, c);
      pbvr_uniform_in_triangle(a, b, c, rng, x);
      break;
  }
}
