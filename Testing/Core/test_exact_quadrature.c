/* EXACT's expected count (pbvr_exact_count) against an independent
 * quadrature (pbvr_test_reference.h: geometric cross-section areas, the
 * table's knots interpolated here, Gauss-Legendre in long double on pieces
 * split at the vertex values and every knot, exact for the cubic integrand).
 *
 * Tolerance: 1e-9 relative everywhere (the core's Bernstein sums are exact
 * up to rounding; the measured worst case is printed). Nearly coincident
 * vertex values (1e-12 of the range apart) are compared with the quadrature
 * at 1e-9 and, for smooth TFs, with the exactly coincident limit at 1e-9
 * (moving one value by 1e-12 changes the integral by O(1e-12) relative).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_tet.h"
#include "pbvr_test.h"
#include "pbvr_reference.h"

#include <math.h>
#include <string.h>

static double worst_rel = 0.0;
static int cases = 0, zero_cases = 0;

static double det3(const double a[3], const double b[3], const double c[3])
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
}

static void random_tet(test_rng* r, double v[4][3])
{
  for (;;)
  {
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        v[i][c] = test_range(r, 0.0, 1.0);
    double e[3][3];
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c)
        e[i][c] = v[i + 1][c] - v[0][c];
    if (fabs(det3(e[0], e[1], e[2])) > 0.01)
      return;
  }
}

/* A random TF over data values [lo, hi]: 2 to 8 control points spread a
 * little beyond the range, α in [0, 1] with zeros and ones among them. */
typedef struct tf
{
  int n;
  double x[12], a[12];
  double range_min, range_max;
  int resolution;
} tf;

static const int resolutions[] = { 1, 4, 16, 64, 256 };

static void random_tf(test_rng* r, tf* f, double lo, double hi)
{
  f->n = 2 + (int)(test_uniform(r) * 7);
  double span = hi - lo;
  for (int i = 0; i < f->n; ++i)
    f->x[i] = test_range(r, lo - 0.1 * span, hi + 0.1 * span);
  qsort(f->x, (size_t)f->n, sizeof(double), test_compare_double);
  for (int i = 0; i < f->n; ++i)
  {
    double p = test_uniform(r);
    f->a[i] = p < 0.15 ? 0.0 : p < 0.22 ? 1.0 : test_uniform(r);
  }
  if (test_uniform(r) < 0.2 && f->n >= 3) /* a step */
  {
    int i = 1 + (int)(test_uniform(r) * (f->n - 2));
    f->x[i] = f->x[i - 1];
  }
  f->range_min = lo;
  f->range_max = hi;
  f->resolution = resolutions[(int)(test_uniform(r) * 5)];
}

/* A triangular spike of total width w (narrower than the table spacing)
 * centred at c, on a zero background or on a faint ramp. */
static void spike_tf(test_rng* r, tf* f, double c, double w)
{
  int ramp = test_uniform(r) < 0.5;
  f->n = 5;
  f->x[0] = 0.0;
  f->x[1] = c - 0.5 * w;
  f->x[2] = c;
  f->x[3] = c + 0.5 * w;
  f->x[4] = 1.0;
  double bg = ramp ? 0.02 : 0.0;
  f->a[0] = 0.0;
  f->a[1] = bg;
  f->a[2] = test_range(r, 0.3, 0.99);
  f->a[3] = bg;
  f->a[4] = ramp ? 0.05 : 0.0;
  f->range_min = 0.0;
  f->range_max = 1.0;
  f->resolution = 64;
}

static int build(pbvr_density_table* t, const tf* f)
{
  return pbvr_density_build(t, f->x, f->a, f->n, f->range_min, f->range_max, 1.0, 0.1,
    f->resolution);
}

/* The core's count and the reference for one cell; checks the pieces too.
 * Returns the core's count. */
static double compare(const pbvr_density_table* t, const double v[4][3], const double S[4],
  double tol, const char* what, int index)
{
  pbvr_tet tet;
  pbvr_tet_setup(&tet, v, S, t->range_min, 1.0 / (t->range_max - t->range_min));
  CHECK(tet.status == PBVR_TET_OK || tet.status == PBVR_TET_FLAT);
  pbvr_exact_piece* pieces = malloc(sizeof(pbvr_exact_piece) * pbvr_exact_max_pieces(t));
  double n = pbvr_exact_count(t, &tet, pieces);
  pbvr_ref_tet r;
  pbvr_ref_tet_init(&r, v, S, t->range_min, t->range_max);
  double ref = (double)pbvr_ref_count(t, &r);
  ++cases;
  if (ref == 0.0)
    ++zero_cases;
  CHECK_MSG(isfinite(n), "%s %d: count %g", what, index, n);
  CHECK_MSG(fabs(n - ref) <= tol * fabs(ref), "%s %d: exact %.17g, quadrature %.17g, rel %.3g",
    what, index, n, ref, ref != 0.0 ? (n - ref) / ref : n);
  if (ref != 0.0 && fabs(n - ref) / ref > worst_rel)
    worst_rel = fabs(n - ref) / ref;

  /* The pieces: ordered, non-negative Bernstein coefficients, and their
   * running masses are the reference CDF at their ends. */
  size_t np = pbvr_exact_pieces(t, &tet, pieces);
  CHECK(np <= pbvr_exact_max_pieces(t));
  if (np > 0 && tet.status == PBVR_TET_OK && ref > 0.0)
  {
    pbvr_ref_cdf cdf;
    pbvr_ref_cdf_init(&cdf, t, &r);
    double prev_end = 0.0, prev_cum = 0.0;
    for (size_t k = 0; k < np; ++k)
    {
      const pbvr_exact_piece* p = &pieces[k];
      CHECK(p->h > 0.0 && p->x0 >= prev_end - 1e-15 && p->x0 + p->h <= tet.d[3] * (1 + 1e-15));
      /* Non-negative up to rounding: ρ at a piece's end is evaluated at
       * t0 + x, which can land an ulp past a knot where ρ falls to 0, and
       * the extrapolation gives -(slope × ulp): -1e-14 of the piece's
       * largest coefficient on ordinary tables, -2e-12 on a spike of width
       * 1e-4. Such a coefficient is never drawn (pbvr_exact_draw). */
      double cmax = fmax(fmax(p->c[0], p->c[1]), fmax(p->c[2], p->c[3]));
      for (int j = 0; j < 4; ++j)
        CHECK_MSG(p->c[j] >= -1e-10 * cmax, "%s %d piece %zu: c[%d] = %.3g of max %.3g", what,
          index, k, j, p->c[j], cmax);
      CHECK_MSG(p->cum >= prev_cum && p->cum > 0.0, "%s %d piece %zu/%zu: cum %.17g after %.17g, h %.3g x0 %.17g c %.3g %.3g %.3g %.3g", what, index, k, np, p->cum, prev_cum, p->h, p->x0, p->c[0], p->c[1], p->c[2], p->c[3]);
      CHECK(p->section >= 0 && p->section <= 2);
      double F = (double)pbvr_ref_cdf_eval(&cdf, (long double)tet.t0 + (long double)p->x0 + (long double)p->h);
      CHECK_MSG(fabs(p->cum / pieces[np - 1].cum - F) <= 1e-9,
        "%s %d piece %zu: core CDF %.15g, reference %.15g", what, index, k,
        p->cum / pieces[np - 1].cum, F);
      prev_end = p->x0 + p->h;
      prev_cum = p->cum;
    }
    pbvr_ref_cdf_free(&cdf);
  }
  free(pieces);
  return n;
}

static void test_random(void)
{
  test_rng r = { 2024 };
  /* General TFs over the data's range. */
  for (int i = 0; i < 200; ++i)
  {
    double v[4][3], S[4];
    random_tet(&r, v);
    for (int k = 0; k < 4; ++k)
      S[k] = test_range(&r, 0.0, 1.0);
    tf f;
    random_tf(&r, &f, 0.0, 1.0);
    pbvr_density_table t;
    CHECK_INT(build(&t, &f), PBVR_OK);
    compare(&t, v, S, 1e-9, "general", i);
    pbvr_density_free(&t);
  }
  /* Spikes of width 1e-4 with resolution 64 (spacing 1/64), placed
   * between the cell's extreme values. */
  for (int i = 0; i < 200; ++i)
  {
    double v[4][3], S[4];
    random_tet(&r, v);
    double lo = 1.0, hi = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      S[k] = test_range(&r, 0.0, 1.0);
      lo = fmin(lo, S[k]);
      hi = fmax(hi, S[k]);
    }
    tf f;
    spike_tf(&r, &f, test_range(&r, lo, hi), 1e-4);
    pbvr_density_table t;
    CHECK_INT(build(&t, &f), PBVR_OK);
    double n = compare(&t, v, S, 1e-9, "spike", i);
    CHECK(n > 0.0);
    pbvr_density_free(&t);
  }
  /* A TF range narrower than the data: clamped (constant) ρ outside. */
  for (int i = 0; i < 200; ++i)
  {
    double v[4][3], S[4];
    random_tet(&r, v);
    for (int k = 0; k < 4; ++k)
      S[k] = test_range(&r, -1.0, 2.0);
    double lo = test_range(&r, 0.0, 0.5);
    tf f;
    random_tf(&r, &f, lo, lo + test_range(&r, 0.05, 0.5));
    pbvr_density_table t;
    CHECK_INT(build(&t, &f), PBVR_OK);
    compare(&t, v, S, 1e-9, "narrow range", i);
    pbvr_density_free(&t);
  }
  /* Cells entirely below or above the TF range: V times the end value. */
  for (int i = 0; i < 20; ++i)
  {
    double v[4][3], S[4];
    random_tet(&r, v);
    int above = i % 2;
    for (int k = 0; k < 4; ++k)
      S[k] = above ? test_range(&r, 1.2, 3.0) : test_range(&r, -3.0, -0.1);
    tf f;
    random_tf(&r, &f, 0.0, 1.0);
    f.a[0] = 0.3;
    f.a[f.n - 1] = 0.6;
    pbvr_density_table t;
    CHECK_INT(build(&t, &f), PBVR_OK);
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
    pbvr_exact_piece pieces[300];
    double n = pbvr_exact_count(&t, &tet, pieces);
    CHECK_REL(n, tet.volume * (above ? t.rho[t.n - 1] : t.rho[0]), 1e-13);
    compare(&t, v, S, 1e-9, "outside", i);
    pbvr_density_free(&t);
  }
}

/* Vertex values tied in the patterns of the sorted order, exactly and
 * nearly (1e-12 of the range apart). pattern[k] says which sorted values
 * are tied: 1 ties value k+1 to value k. */
static void test_coincident(void)
{
  static const int patterns[][3] = {
    { 1, 0, 0 }, /* t0 == t1 */
    { 0, 1, 0 }, /* t1 == t2 */
    { 0, 0, 1 }, /* t2 == t3 */
    { 1, 1, 0 }, /* t0 == t1 == t2 */
    { 0, 1, 1 }, /* t1 == t2 == t3 */
    { 1, 0, 1 }, /* t0 == t1, t2 == t3 */
  };
  const char* names[] = { "t0=t1", "t1=t2", "t2=t3", "t0=t1=t2", "t1=t2=t3", "t0=t1,t2=t3" };
  test_rng r = { 99 };
  double worst_limit = 0.0;
  for (int p = 0; p < 6; ++p)
    for (int i = 0; i < 30; ++i)
    {
      double v[4][3], base[4];
      random_tet(&r, v);
      for (int k = 0; k < 4; ++k)
        base[k] = test_range(&r, 0.05, 0.95);
      qsort(base, 4, sizeof(double), test_compare_double);
      for (int k = 0; k < 3; ++k)
        if (patterns[p][k])
          base[k + 1] = base[k];
      tf f;
      int spike = i % 3 == 2;
      if (spike)
        spike_tf(&r, &f, test_range(&r, base[0], base[3]), 1e-4);
      else
        random_tf(&r, &f, 0.0, 1.0);
      pbvr_density_table t;
      CHECK_INT(build(&t, &f), PBVR_OK);
      /* A random assignment of the sorted values to the vertices. */
      int perm[4] = { 0, 1, 2, 3 };
      for (int k = 3; k > 0; --k)
      {
        int j = (int)(test_uniform(&r) * (k + 1));
        int tmp = perm[k];
        perm[k] = perm[j];
        perm[j] = tmp;
      }
      double S[4], near[4];
      for (int k = 0; k < 4; ++k)
        S[perm[k]] = base[k];
      /* Nearly tied: each tied value 1e-12 above the one below it. */
      double shifted[4];
      memcpy(shifted, base, sizeof(shifted));
      for (int k = 0; k < 3; ++k)
        if (patterns[p][k])
          shifted[k + 1] = shifted[k] + 1e-12;
      for (int k = 0; k < 4; ++k)
        near[perm[k]] = shifted[k];
      double n_exact = compare(&t, v, S, 1e-9, names[p], i);
      double n_near = compare(&t, v, near, 1e-9, names[p], 100 + i);
      if (!spike)
      {
        double rel = n_exact != 0.0 ? fabs(n_near - n_exact) / n_exact : fabs(n_near);
        if (rel > worst_limit)
          worst_limit = rel;
        CHECK_MSG(rel <= 1e-9, "%s %d: nearly tied %.17g vs tied %.17g", names[p], i, n_near,
          n_exact);
      }
      pbvr_density_free(&t);
    }
  printf("nearly tied vs tied: worst relative difference %.3g\n", worst_limit);
}

/* Four equal values: V ρ(s0), exactly the core's own product, and the
 * reference to 1e-14. */
static void test_flat(void)
{
  test_rng r = { 5 };
  for (int i = 0; i < 50; ++i)
  {
    double v[4][3];
    random_tet(&r, v);
    double s0 = test_range(&r, -0.2, 1.2);
    double S[4] = { s0, s0, s0, s0 };
    tf f;
    random_tf(&r, &f, 0.0, 1.0);
    pbvr_density_table t;
    CHECK_INT(build(&t, &f), PBVR_OK);
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
    CHECK_INT(tet.status, PBVR_TET_FLAT);
    pbvr_exact_piece pieces[300];
    double n = pbvr_exact_count(&t, &tet, pieces);
    CHECK_DBL(n, tet.volume * pbvr_density_eval(&t, s0));
    pbvr_ref_tet rt;
    pbvr_ref_tet_init(&rt, v, S, 0.0, 1.0);
    CHECK_NEAR(n, (double)(rt.volume * pbvr_ref_rho(&t, (long double)s0)), 1e-14 * (double)(rt.volume * t.rho_max));
    pbvr_density_free(&t);
  }
}

/* Degenerate cells and the empty table have no pieces and count 0. */
static void test_no_pieces(void)
{
  tf f = { 3, { 0.0, 0.5, 1.0 }, { 0.2, 0.9, 0.1 }, 0.0, 1.0, 16 };
  pbvr_density_table t;
  CHECK_INT(build(&t, &f), PBVR_OK);
  pbvr_exact_piece pieces[64];
  double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 } };
  double S[4] = { 0.1, 0.4, 0.6, 0.9 };
  pbvr_tet tet;
  pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
  CHECK_INT(tet.status, PBVR_TET_ZERO_VOLUME);
  CHECK_INT(pbvr_exact_pieces(&t, &tet, pieces), 0);
  CHECK_DBL(pbvr_exact_count(&t, &tet, pieces), 0.0);
  double w[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  double T[4] = { 0.1, NAN, 0.6, 0.9 };
  pbvr_tet_setup(&tet, w, T, 0.0, 1.0);
  CHECK_INT(tet.status, PBVR_TET_INVALID);
  CHECK_INT(pbvr_exact_pieces(&t, &tet, pieces), 0);
  CHECK_DBL(pbvr_exact_count(&t, &tet, pieces), 0.0);
  pbvr_density_free(&t);
  tf z = { 2, { 0.0, 1.0 }, { 0.0, 0.0 }, 0.0, 1.0, 16 };
  CHECK_INT(build(&t, &z), PBVR_OK);
  pbvr_tet_setup(&tet, w, S, 0.0, 1.0);
  CHECK_INT(pbvr_exact_pieces(&t, &tet, pieces), 0);
  CHECK_DBL(pbvr_exact_count(&t, &tet, pieces), 0.0);
  pbvr_density_free(&t);
}

int main(void)
{
  test_random();
  test_coincident();
  test_flat();
  test_no_pieces();
  printf("%d cells compared (%d with zero mass), worst relative error %.3g\n", cases,
    zero_cases, worst_rel);
  PBVR_TEST_END();
}
