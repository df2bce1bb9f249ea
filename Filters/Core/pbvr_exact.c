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
  while (section < 3)
  {
    double xb = bounds[section];
    int at_knot = 0;
    if (k < t->n)
    {
      double xk = t->s[k] - t0;
      if (xk <= xa)
      {
        ++k;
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
      double ra = rho_between(t, k, t0 + xa);
      double rb = rho_between(t, k, t0 + xb);
      double m0 = bspline_eval(&m, section, xa);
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
    }
    xa = xb;
    if (at_knot)
      ++k;
    else
      ++section;
  }
  return np;
}

double pbvr_exact_count(const pbvr_density_table* t, const pbvr_tet* tet, pbvr_exact_piece* scratch)
{
  size_t np = pbvr_exact_pieces(t, tet, scratch);
  return np ? tet->volume * scratch[np - 1].cum : 0.0;
}

/* The k-th smallest (k = 0..3) of four uniforms: a Beta(k+1, 4-k) draw.
 * A min/max sorting network: no data-dependent branches. */
static double order_statistic_of_four(pbvr_rng* rng, int k)
{
  double a = pbvr_rng_uniform(rng), b = pbvr_rng_uniform(rng);
  double c = pbvr_rng_uniform(rng), d = pbvr_rng_uniform(rng);
  double lo1 = fmin(a, b), hi1 = fmax(a, b), lo2 = fmin(c, d), hi2 = fmax(c, d);
  double u0 = fmin(lo1, lo2), u3 = fmax(hi1, hi2);
  double m1 = fmax(lo1, lo2), m2 = fmin(hi1, hi2);
  double u[4] = { u0, fmin(m1, m2), fmax(m1, m2), u3 };
  return u[k];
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

static double triangle_area2(const double a[3], const double b[3], const double c[3])
{
  double u[3], v[3];
  for (int k = 0; k < 3; ++k)
  {
    u[k] = b[k] - a[k];
    v[k] = c[k] - a[k];
  }
  double n0 = u[1] * v[2] - u[2] * v[1];
  double n1 = u[2] * v[0] - u[0] * v[2];
  double n2 = u[0] * v[1] - u[1] * v[0];
  return sqrt(n0 * n0 + n1 * n1 + n2 * n2);
}

void pbvr_exact_draw(const pbvr_tet* tet, const pbvr_exact_piece* pieces, size_t np,
  pbvr_rng* rng, double x[3], double* s)
{
  const pbvr_exact_piece* p = pieces;
  if (np > 1)
  {
    double target = pbvr_rng_uniform(rng) * pieces[np - 1].cum;
    size_t lo = 0, hi = np - 1; /* first piece with cum > target */
    while (lo < hi)
    {
      size_t mid = (lo + hi) / 2;
      if (pieces[mid].cum > target)
        hi = mid;
      else
        lo = mid + 1;
    }
    p = &pieces[lo];
  }
  if (p->section < 0) /* flat cell */
  {
    pbvr_tet_uniform_point(tet, rng, x);
    *s = tet->t0;
    return;
  }
  double csum = p->c[0] + p->c[1] + p->c[2] + p->c[3];
  double r = pbvr_rng_uniform(rng) * csum;
  int i = 0;
  while (i < 3 && r >= p->c[i])
  {
    r -= p->c[i];
    ++i;
  }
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
      double abc = triangle_area2(a, b, c);
      double acd = triangle_area2(a, c, d);
      if (pbvr_rng_uniform(rng) * (abc + acd) < abc)
        pbvr_uniform_in_triangle(a, b, c, rng, x);
      else
        pbvr_uniform_in_triangle(a, c, d, rng, x);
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
