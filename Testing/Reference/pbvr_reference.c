#include "pbvr_reference.h"

#include "pbvr_tet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef long double ld;

#define REF_GL 8
static ld pbvr_ref_gl_x[REF_GL], pbvr_ref_gl_w[REF_GL]; /* on [-1, 1] */
static int pbvr_ref_gl_ready = 0;

static void pbvr_ref_gl_init(void)
{
  if (pbvr_ref_gl_ready)
    return;
  const ld pi = 3.141592653589793238462643383279502884L;
  for (int i = 0; i < REF_GL; ++i)
  {
    ld x = cosl(pi * ((ld)i + 0.75L) / ((ld)REF_GL + 0.5L)), dp = 0.0L;
    for (int it = 0; it < 100; ++it)
    {
      ld p0 = 1.0L, p1 = x;
      for (int k = 2; k <= REF_GL; ++k)
      {
        ld p2 = ((2.0L * k - 1.0L) * x * p1 - (k - 1.0L) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = REF_GL * (x * p1 - p0) / (x * x - 1.0L);
      ld dx = p1 / dp;
      x -= dx;
      if (fabsl(dx) < 1e-30L)
        break;
    }
    pbvr_ref_gl_x[i] = x;
    pbvr_ref_gl_w[i] = 2.0L / ((1.0L - x * x) * dp * dp);
  }
  pbvr_ref_gl_ready = 1;
}

/* ρ(s) from the table's knot arrays: linear between knots, constant beyond
 * the ends. At a doubled knot (a step) the right value. */
ld pbvr_ref_rho(const pbvr_density_table* t, ld s)
{
  if (t->n == 0)
    return 0.0L;
  if (s <= (ld)t->s[0])
    return t->rho[0];
  if (s >= (ld)t->s[t->n - 1])
    return t->rho[t->n - 1];
  int k = 0, hi = t->n - 1; /* s[k] <= s < s[hi] */
  while (hi - k > 1)
  {
    int mid = (k + hi) / 2;
    if ((ld)t->s[mid] <= s)
      k = mid;
    else
      hi = mid;
  }
  ld a = t->s[k], b = t->s[k + 1];
  return (ld)t->rho[k] + (s - a) / (b - a) * ((ld)t->rho[k + 1] - (ld)t->rho[k]);
}


void pbvr_ref_tet_init(pbvr_ref_tet* r, const double v[4][3], const double S[4], double range_min,
  double range_max)
{
  ld w = (ld)range_max - (ld)range_min;
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
      r->v[i][c] = v[i][c];
    r->t[i] = ((ld)S[i] - (ld)range_min) / w;
  }
  ld e[3][3], ds[3];
  for (int i = 0; i < 3; ++i)
  {
    for (int c = 0; c < 3; ++c)
      e[i][c] = r->v[i + 1][c] - r->v[0][c];
    ds[i] = ((ld)S[i + 1] - (ld)S[0]) / w;
  }
  /* E g = ds by Gaussian elimination with partial pivoting (not Cramer's
   * rule, the core's method). */
  ld a[3][4];
  for (int i = 0; i < 3; ++i)
  {
    for (int c = 0; c < 3; ++c)
      a[i][c] = e[i][c];
    a[i][3] = ds[i];
  }
  ld det = 1.0L;
  for (int col = 0; col < 3; ++col)
  {
    int piv = col;
    for (int i = col + 1; i < 3; ++i)
      if (fabsl(a[i][col]) > fabsl(a[piv][col]))
        piv = i;
    if (piv != col)
    {
      for (int c = 0; c < 4; ++c)
      {
        ld tmp = a[col][c];
        a[col][c] = a[piv][c];
        a[piv][c] = tmp;
      }
      det = -det;
    }
    det *= a[col][col];
    for (int i = col + 1; i < 3; ++i)
    {
      ld f = a[i][col] / a[col][col];
      for (int c = col; c < 4; ++c)
        a[i][c] -= f * a[col][c];
    }
  }
  for (int i = 2; i >= 0; --i)
  {
    ld x = a[i][3];
    for (int c = i + 1; c < 3; ++c)
      x -= a[i][c] * r->g[c];
    r->g[i] = x / a[i][i];
  }
  r->det = det;
  r->volume = fabsl(det) / 6.0L;
  r->gnorm = sqrtl(r->g[0] * r->g[0] + r->g[1] * r->g[1] + r->g[2] * r->g[2]);
  r->tmin = r->tmax = r->t[0];
  for (int i = 1; i < 4; ++i)
  {
    if (r->t[i] < r->tmin)
      r->tmin = r->t[i];
    if (r->t[i] > r->tmax)
      r->tmax = r->t[i];
  }
}

static void pbvr_ref_cross(const ld a[3], const ld b[3], ld c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static ld pbvr_ref_norm(const ld a[3])
{
  return sqrtl(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* An orthonormal basis (ea, eb) of the planes s = const. */
void pbvr_ref_plane_basis(const pbvr_ref_tet* r, ld ea[3], ld eb[3])
{
  ld n[3] = { r->g[0] / r->gnorm, r->g[1] / r->gnorm, r->g[2] / r->gnorm };
  ld axis[3] = { 0.0L, 0.0L, 0.0L };
  int small = 0;
  for (int c = 1; c < 3; ++c)
    if (fabsl(n[c]) < fabsl(n[small]))
      small = c;
  axis[small] = 1.0L;
  pbvr_ref_cross(n, axis, ea);
  ld na = pbvr_ref_norm(ea);
  for (int c = 0; c < 3; ++c)
    ea[c] /= na;
  pbvr_ref_cross(n, ea, eb);
}

/* The cross-section polygon at level s, its points ordered by angle around
 * their centroid (in the basis ea, eb); returns the number of points. The
 * plane is intersected with the edges whose end values strictly bracket s. */
int pbvr_ref_section(const pbvr_ref_tet* r, ld s, ld pts[4][3])
{
  static const int edges[6][2] = { { 0, 1 }, { 0, 2 }, { 0, 3 }, { 1, 2 }, { 1, 3 }, { 2, 3 } };
  int np = 0;
  for (int k = 0; k < 6; ++k)
  {
    int i = edges[k][0], j = edges[k][1];
    ld ti = r->t[i], tj = r->t[j];
    if ((ti < s && s < tj) || (tj < s && s < ti))
    {
      ld f = (s - ti) / (tj - ti);
      for (int c = 0; c < 3; ++c)
        pts[np][c] = r->v[i][c] + f * (r->v[j][c] - r->v[i][c]);
      ++np;
    }
  }
  if (np < 3)
    return np;
  ld ea[3], eb[3], cen[3] = { 0.0L, 0.0L, 0.0L };
  pbvr_ref_plane_basis(r, ea, eb);
  for (int i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c)
      cen[c] += pts[i][c] / np;
  ld ang[4];
  for (int i = 0; i < np; ++i)
  {
    ld d[3] = { pts[i][0] - cen[0], pts[i][1] - cen[1], pts[i][2] - cen[2] };
    ang[i] = atan2l(d[0] * eb[0] + d[1] * eb[1] + d[2] * eb[2],
      d[0] * ea[0] + d[1] * ea[1] + d[2] * ea[2]);
  }
  for (int i = 1; i < np; ++i) /* insertion sort by angle */
    for (int j = i; j > 0 && ang[j] < ang[j - 1]; --j)
    {
      ld ta = ang[j];
      ang[j] = ang[j - 1];
      ang[j - 1] = ta;
      for (int c = 0; c < 3; ++c)
      {
        ld tp = pts[j][c];
        pts[j][c] = pts[j - 1][c];
        pts[j - 1][c] = tp;
      }
    }
  return np;
}

/* Area of the cross-section at level s: the fan of triangles around the
 * centroid of the ordered polygon. */
ld pbvr_ref_area(const pbvr_ref_tet* r, ld s)
{
  ld pts[4][3];
  int np = pbvr_ref_section(r, s, pts);
  if (np < 3)
    return 0.0L;
  ld cen[3] = { 0.0L, 0.0L, 0.0L };
  for (int i = 0; i < np; ++i)
    for (int c = 0; c < 3; ++c)
      cen[c] += pts[i][c] / np;
  ld area = 0.0L;
  for (int i = 0; i < np; ++i)
  {
    const ld* p = pts[i];
    const ld* q = pts[(i + 1) % np];
    ld a[3] = { p[0] - cen[0], p[1] - cen[1], p[2] - cen[2] };
    ld b[3] = { q[0] - cen[0], q[1] - cen[1], q[2] - cen[2] };
    ld c[3];
    pbvr_ref_cross(a, b, c);
    area += 0.5L * pbvr_ref_norm(c);
  }
  return area;
}

static int pbvr_ref_compare_ld(const void* a, const void* b)
{
  ld x = *(const ld*)a, y = *(const ld*)b;
  return (x > y) - (x < y);
}

/* The breakpoints of the integrand inside [tmin, tmax]: the vertex values
 * and every table knot between them, sorted, without repeats. `out` needs
 * room for t->n + 4; returns their number. */
static int pbvr_ref_breakpoints(const pbvr_density_table* t, const pbvr_ref_tet* r, ld* out)
{
  int n = 0;
  for (int i = 0; i < 4; ++i)
    out[n++] = r->t[i];
  for (int k = 0; k < t->n; ++k)
    if ((ld)t->s[k] > r->tmin && (ld)t->s[k] < r->tmax)
      out[n++] = t->s[k];
  qsort(out, (size_t)n, sizeof(ld), pbvr_ref_compare_ld);
  int u = 0;
  for (int k = 0; k < n; ++k)
    if (u == 0 || out[k] != out[u - 1])
      out[u++] = out[k];
  return u;
}

/* ∫_a^b ρ(s) A(s) ds on one sub-interval (no breakpoint inside). */
static ld pbvr_ref_piece(const pbvr_density_table* t, const pbvr_ref_tet* r, ld a, ld b)
{
  pbvr_ref_gl_init();
  ld h = 0.5L * (b - a), m = 0.5L * (a + b), sum = 0.0L;
  for (int i = 0; i < REF_GL; ++i)
  {
    ld s = m + h * pbvr_ref_gl_x[i];
    sum += pbvr_ref_gl_w[i] * pbvr_ref_rho(t, s) * pbvr_ref_area(r, s);
  }
  return sum * h;
}

/* The expected count ∫_tet ρ(s(x)) dx. A cell with four equal values is
 * V ρ(t0). */
ld pbvr_ref_count(const pbvr_density_table* t, const pbvr_ref_tet* r)
{
  if (t->n == 0)
    return 0.0L;
  if (!(r->tmax > r->tmin))
    return r->volume * pbvr_ref_rho(t, r->tmin);
  ld* bp = malloc(sizeof(ld) * (size_t)(t->n + 4));
  int nb = pbvr_ref_breakpoints(t, r, bp);
  ld sum = 0.0L;
  for (int k = 0; k + 1 < nb; ++k)
    sum += pbvr_ref_piece(t, r, bp[k], bp[k + 1]);
  free(bp);
  return sum / r->gnorm;
}

/* The CDF of the scalar of the target density in one cell. */

void pbvr_ref_cdf_init(pbvr_ref_cdf* c, const pbvr_density_table* t, const pbvr_ref_tet* r)
{
  c->table = t;
  c->tet = r;
  c->bp = malloc(sizeof(ld) * (size_t)(t->n + 4));
  c->cum = malloc(sizeof(ld) * (size_t)(t->n + 4));
  c->nb = pbvr_ref_breakpoints(t, r, c->bp);
  c->cum[0] = 0.0L;
  for (int k = 0; k + 1 < c->nb; ++k)
    c->cum[k + 1] = c->cum[k] + pbvr_ref_piece(t, r, c->bp[k], c->bp[k + 1]);
  c->total = c->cum[c->nb - 1];
}

void pbvr_ref_cdf_free(pbvr_ref_cdf* c)
{
  free(c->bp);
  free(c->cum);
}

ld pbvr_ref_cdf_eval(const pbvr_ref_cdf* c, ld s)
{
  if (s <= c->bp[0])
    return 0.0L;
  if (s >= c->bp[c->nb - 1])
    return 1.0L;
  int lo = 0, hi = c->nb - 1; /* bp[lo] <= s < bp[hi] */
  while (hi - lo > 1)
  {
    int mid = (lo + hi) / 2;
    if (c->bp[mid] <= s)
      lo = mid;
    else
      hi = mid;
  }
  return (c->cum[lo] + pbvr_ref_piece(c->table, c->tet, c->bp[lo], s)) / c->total;
}


long double pbvr_ref_mesh_count(const pbvr_density_table* t, const pbvr_mesh* m, int R)
{
  long double sum = 0.0L;
  long n = (long)m->ncells;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : sum)
  for (long c = 0; c < n; ++c)
  {
    double v[4][3], S[4];
    if (!pbvr_mesh_cell(m, (size_t)c, v, S))
      continue;
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, S, t->range_min, 1.0 / (t->range_max - t->range_min));
    if (tet.status == PBVR_TET_INVALID || tet.status == PBVR_TET_ZERO_VOLUME)
      continue;
    pbvr_ref_tet r;
    pbvr_ref_tet_init(&r, v, S, t->range_min, t->range_max);
    sum += pbvr_ref_count(t, &r);
  }
  return sum * R;
}
