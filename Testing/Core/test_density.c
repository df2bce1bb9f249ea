/* The density table (pbvr_density.h): ρ at the knots, the knots themselves,
 * M, the opacity cap, the empty table, clamping, bad arguments and steps. */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_test.h"

#include <float.h>
#include <math.h>
#include <string.h>

static double rho_of(double alpha, double u, double l)
{
  return -log1p(-alpha) / (u * l * l);
}

/* The table's invariants: sorted knots from 0 to 1, cum the running
 * trapezoid sum, M its total, rho_max the largest knot value. */
static void check_invariants(const pbvr_density_table* t)
{
  CHECK(t->n >= 2);
  if (t->n < 2)
    return;
  CHECK_DBL(t->s[0], 0.0);
  CHECK_DBL(t->s[t->n - 1], 1.0);
  double cum = 0.0, mx = t->rho[0];
  CHECK_DBL(t->cum[0], 0.0);
  for (int k = 1; k < t->n; ++k)
  {
    CHECK(t->s[k] >= t->s[k - 1]);
    CHECK(isfinite(t->rho[k]) && t->rho[k] >= 0.0);
    cum += 0.5 * (t->rho[k - 1] + t->rho[k]) * (t->s[k] - t->s[k - 1]);
    CHECK_REL(t->cum[k], cum, 1e-14);
    if (t->rho[k] > mx)
      mx = t->rho[k];
  }
  CHECK_REL(t->M, cum, 1e-14);
  CHECK_DBL(t->rho_max, mx);
}

static int has_knot(const pbvr_density_table* t, double s)
{
  for (int k = 0; k < t->n; ++k)
    if (t->s[k] == s)
      return 1;
  return 0;
}

/* α of the control points at normalised s, interpolated here. */
static double alpha_at(const double* xn, const double* a, int n, double s)
{
  if (s <= xn[0])
    return a[0];
  if (s >= xn[n - 1])
    return a[n - 1];
  int i = 0;
  while (!(s >= xn[i] && s < xn[i + 1]))
    ++i;
  return a[i] + (s - xn[i]) / (xn[i + 1] - xn[i]) * (a[i + 1] - a[i]);
}

/* ∫ -ln(1 - α(s)) ds over a segment where α is linear from a0 to a1 (w = 1 - α,
 * ∫ -ln w = -(w ln w - w)). */
static double exact_segment(double s0, double s1, double a0, double a1)
{
  double w0 = 1.0 - a0, w1 = 1.0 - a1;
  if (w0 == w1)
    return -(s1 - s0) * log(w0);
  double F0 = w0 * log(w0) - w0, F1 = w1 * log(w1) - w1;
  return -(s1 - s0) / (w1 - w0) * (F1 - F0);
}

static void test_known_values(void)
{
  /* Control points in data units over the range [2, 7]. */
  const double x[] = { 2.0, 3.5, 4.5, 6.0, 7.0 };
  const double a[] = { 0.1, 0.4, 0.9, 0.2, 0.0 };
  const double u = 0.5, l = 0.01;
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 5, 2.0, 7.0, u, l, 32), PBVR_OK);
  check_invariants(&t);
  CHECK_DBL(t.range_min, 2.0);
  CHECK_DBL(t.range_max, 7.0);
  double xn[5];
  for (int i = 0; i < 5; ++i)
    xn[i] = (x[i] - 2.0) / 5.0;
  /* Every control point is a knot, and ρ there is the formula exactly. */
  for (int i = 0; i < 5; ++i)
  {
    CHECK_MSG(has_knot(&t, xn[i]), "control point %d (s = %.17g) is not a knot", i, xn[i]);
    CHECK_DBL(pbvr_density_eval(&t, xn[i]), rho_of(a[i], u, l));
  }
  CHECK_DBL(t.rho[0], rho_of(0.1, u, l));
  CHECK_DBL(t.rho[t.n - 1], 0.0);
  /* Every knot (uniform ones too) has ρ of the interpolated α. */
  for (int k = 0; k < t.n; ++k)
    CHECK_REL(t.rho[k], rho_of(alpha_at(xn, a, 5, t.s[k]), u, l), 1e-13);
  /* The uniform knots k / 32 are there (α varies everywhere in this TF). */
  for (int k = 0; k <= 32; ++k)
    CHECK_MSG(has_knot(&t, (double)k / 32), "uniform knot %d/32 missing", k);
  CHECK_INT(t.n, 33 + 2); /* plus 0.3 and 0.8, off the grid (0.5 is on it) */
  /* Linear between knots. */
  for (int k = 0; k + 1 < t.n; ++k)
  {
    double m = 0.5 * (t.s[k] + t.s[k + 1]);
    CHECK_REL(pbvr_density_eval(&t, m), 0.5 * (t.rho[k] + t.rho[k + 1]), 1e-12);
    CHECK_INT(pbvr_density_interval(&t, m), k);
  }
  CHECK_INT(pbvr_density_interval(&t, -1.0), 0);
  CHECK_INT(pbvr_density_interval(&t, 2.0), t.n - 2);
  /* The opacity itself. */
  CHECK_DBL(pbvr_opacity_eval(x, a, 5, 3.5), 0.4);
  CHECK_REL(pbvr_opacity_eval(x, a, 5, 4.0), 0.65, 1e-15);
  CHECK_DBL(pbvr_opacity_eval(x, a, 5, -10.0), 0.1);
  CHECK_DBL(pbvr_opacity_eval(x, a, 5, 10.0), 0.0);
  /* Max over a range: the knot inside, or the ends. */
  CHECK_DBL(pbvr_density_max(&t, 0.0, 1.0), rho_of(0.9, u, l));
  CHECK_DBL(pbvr_density_max(&t, 0.45, 0.55), rho_of(0.9, u, l));
  CHECK_REL(pbvr_density_max(&t, 0.9, 0.95), pbvr_density_eval(&t, 0.9), 1e-15);
  pbvr_density_free(&t);
  CHECK_INT(t.n, 0);
}

/* M against the integral of -ln(1 - α(s)) / (u l²): the uniform knots follow
 * the curvature, so with 4096 intervals the trapezoid sum is within 1e-6. */
static void test_M_converges(void)
{
  const double x[] = { 0.0, 0.3, 0.5, 0.7, 1.0 };
  const double a[] = { 0.05, 0.5, 0.95, 0.3, 0.1 };
  const double u = 2.0, l = 0.1;
  double exact = 0.0;
  for (int i = 0; i + 1 < 5; ++i)
    exact += exact_segment(x[i], x[i + 1], a[i], a[i + 1]);
  exact /= u * l * l;
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 5, 0.0, 1.0, u, l, 4096), PBVR_OK);
  check_invariants(&t);
  CHECK_REL(t.M, exact, 1e-6);
  pbvr_density_free(&t);
  /* Control points alone (resolution 1) miss the curvature by far more. */
  CHECK_INT(pbvr_density_build(&t, x, a, 5, 0.0, 1.0, u, l, 1), PBVR_OK);
  CHECK_INT(t.n, 5);
  CHECK(fabs(t.M - exact) > 1e-3 * exact);
  pbvr_density_free(&t);
}

/* A spike of half-width 1e-4, far narrower than the spacing 1/64. */
static void test_spike(void)
{
  const double c = 0.4567, w = 1e-4;
  const double x[] = { 0.0, c - w, c, c + w, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0 };
  const double u = 1.0, l = 0.02;
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 5, 0.0, 1.0, u, l, 64), PBVR_OK);
  check_invariants(&t);
  /* Knots: 0, the three control points, 1; no uniform knot where α is the
   * constant zero background. */
  CHECK_INT(t.n, 5);
  CHECK(has_knot(&t, c - w) && has_knot(&t, c) && has_knot(&t, c + w));
  double apex = rho_of(0.8, u, l);
  CHECK_DBL(pbvr_density_eval(&t, c), apex);
  CHECK_DBL(t.rho_max, apex);
  CHECK_REL(pbvr_density_eval(&t, c - 0.5 * w), 0.5 * apex, 1e-9);
  CHECK_DBL(pbvr_density_eval(&t, 0.3), 0.0);
  CHECK_DBL(pbvr_density_eval(&t, c + 2 * w), 0.0);
  /* M is the triangle: apex × w (the two trapezoids). */
  double trap = 0.5 * apex * (c - (c - w)) + 0.5 * apex * ((c + w) - c);
  CHECK_DBL(t.M, trap);
  CHECK_REL(t.M, apex * w, 1e-10);
  CHECK_DBL(pbvr_density_max(&t, 0.4, 0.5), apex);
  CHECK_DBL(pbvr_density_max(&t, 0.0, 0.45), 0.0);
  CHECK_DBL(pbvr_density_max(&t, 0.46, 1.0), 0.0);
  pbvr_density_free(&t);
}

static void test_cap(void)
{
  const double u = 0.25, l = 0.5;
  const double cap = 20.0 * log(2.0) / (u * l * l);
  {
    const double x[] = { 0.0, 1.0 };
    const double a[] = { 1.0, 1.0 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, u, l, 16), PBVR_OK);
    check_invariants(&t);
    CHECK_INT(t.n, 2); /* constant α: no uniform knots */
    CHECK(isfinite(t.rho[0]));
    CHECK_REL(t.rho[0], cap, 1e-15);
    CHECK_REL(t.rho[1], cap, 1e-15);
    CHECK_REL(t.M, cap, 1e-15);
    CHECK_REL(pbvr_density_eval(&t, 0.5), cap, 1e-15);
    pbvr_density_free(&t);
  }
  {
    const double x[] = { 0.0, 0.5, 1.0 };
    const double a[] = { 0.0, 1.0, 0.0 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, u, l, 8), PBVR_OK);
    check_invariants(&t);
    CHECK_REL(pbvr_density_eval(&t, 0.5), cap, 1e-15);
    CHECK_REL(t.rho_max, cap, 1e-15);
    CHECK(isfinite(t.M));
    /* Just below the cap α is used as is. */
    CHECK_REL(pbvr_density_eval(&t, 0.375), rho_of(0.75, u, l), 1e-13);
    pbvr_density_free(&t);
  }
  CHECK_REL(PBVR_ALPHA_CAP, 1.0 - 1.0 / 1048576.0, 0.0);
}

static void test_empty(void)
{
  const double x[] = { 0.0, 0.5, 1.0 };
  const double a[] = { 0.0, 0.0, 0.0 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, 1.0, 1.0, 64), PBVR_OK);
  CHECK_INT(t.n, 0);
  CHECK_DBL(t.M, 0.0);
  CHECK_DBL(t.rho_max, 0.0);
  CHECK_DBL(pbvr_density_eval(&t, 0.5), 0.0);
  CHECK_DBL(pbvr_density_eval(&t, -3.0), 0.0);
  CHECK_DBL(pbvr_density_eval(&t, 3.0), 0.0);
  CHECK_DBL(pbvr_density_max(&t, 0.0, 1.0), 0.0);
  CHECK_DBL(t.range_min, 0.0);
  CHECK_DBL(t.range_max, 1.0);
  pbvr_density_free(&t);
  pbvr_density_free(&t); /* twice is harmless */
}

static void test_clamp(void)
{
  const double u = 1.0, l = 0.1;
  {
    const double x[] = { 0.0, 1.0 };
    const double a[] = { 0.1, 0.3 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, u, l, 16), PBVR_OK);
    CHECK_DBL(pbvr_density_eval(&t, -0.5), rho_of(0.1, u, l));
    CHECK_DBL(pbvr_density_eval(&t, -1e300), rho_of(0.1, u, l));
    CHECK_DBL(pbvr_density_eval(&t, 1.5), rho_of(0.3, u, l));
    CHECK_DBL(pbvr_density_eval(&t, 1e300), rho_of(0.3, u, l));
    CHECK_DBL(pbvr_density_max(&t, -5.0, -1.0), rho_of(0.1, u, l));
    CHECK_DBL(pbvr_density_max(&t, 2.0, 5.0), rho_of(0.3, u, l));
    CHECK_DBL(pbvr_density_max(&t, -5.0, 5.0), rho_of(0.3, u, l));
    pbvr_density_free(&t);
  }
  {
    /* Control points beyond the range: the table starts and ends at α of
     * the range's ends, and is constant (at those values) outside. */
    const double x[] = { -1.0, 2.0 };
    const double a[] = { 0.0, 0.9 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, u, l, 16), PBVR_OK);
    check_invariants(&t);
    CHECK_REL(t.rho[0], rho_of(0.3, u, l), 1e-14);
    CHECK_REL(t.rho[t.n - 1], rho_of(0.6, u, l), 1e-14);
    CHECK_DBL(pbvr_density_eval(&t, -0.5), t.rho[0]);
    CHECK_DBL(pbvr_density_eval(&t, 1.5), t.rho[t.n - 1]);
    CHECK_INT(t.n, 17);
    pbvr_density_free(&t);
  }
}

static void test_bad_arguments(void)
{
  const double x[] = { 0.0, 0.5, 1.0 };
  const double a[] = { 0.2, 0.5, 0.1 };
  const double nan = NAN;
  pbvr_density_table t;
#define BAD(call)                                                                                  \
  do                                                                                               \
  {                                                                                                \
    CHECK_INT(call, PBVR_ERR_ARGUMENT);                                                            \
    CHECK_INT(t.n, 0);                                                                             \
    CHECK(t.s == NULL && t.rho == NULL && t.cum == NULL);                                          \
    pbvr_density_free(&t);                                                                         \
  } while (0)
  BAD(pbvr_density_build(&t, x, a, 3, 1.0, 1.0, 1.0, 1.0, 16)); /* range_max == range_min */
  BAD(pbvr_density_build(&t, x, a, 3, 1.0, 0.0, 1.0, 1.0, 16)); /* range_max < range_min */
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, nan, 1.0, 1.0, 16));
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, 0.0, 1.0, 16)); /* u = 0 */
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, -1.0, 1.0, 16));
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, nan, 1.0, 16));
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, 1.0, 0.0, 16)); /* l = 0 */
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, 1.0, -2.0, 16));
  BAD(pbvr_density_build(&t, x, a, 0, 0.0, 1.0, 1.0, 1.0, 16)); /* no points */
  BAD(pbvr_density_build(&t, x, a, 3, 0.0, 1.0, 1.0, 1.0, 0));  /* resolution 0 */
  {
    const double xn[] = { 0.0, nan, 1.0 };
    BAD(pbvr_density_build(&t, xn, a, 3, 0.0, 1.0, 1.0, 1.0, 16)); /* NaN x */
    const double xu[] = { 0.0, 0.7, 0.6 };
    BAD(pbvr_density_build(&t, xu, a, 3, 0.0, 1.0, 1.0, 1.0, 16)); /* unsorted */
    const double a1[] = { 0.2, 1.0000001, 0.1 };
    BAD(pbvr_density_build(&t, x, a1, 3, 0.0, 1.0, 1.0, 1.0, 16)); /* α > 1 */
    const double a2[] = { 0.2, -0.1, 0.1 };
    BAD(pbvr_density_build(&t, x, a2, 3, 0.0, 1.0, 1.0, 1.0, 16)); /* α < 0 */
    const double a3[] = { 0.2, nan, 0.1 };
    BAD(pbvr_density_build(&t, x, a3, 3, 0.0, 1.0, 1.0, 1.0, 16)); /* NaN α */
  }
#undef BAD
}

/* Two control points at one x: a jump in α, so in ρ. */
static void test_step(void)
{
  const double u = 1.0, l = 0.1;
  {
    const double x[] = { 0.0, 0.4, 0.4, 1.0 };
    const double a[] = { 0.2, 0.2, 0.6, 0.6 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 4, 0.0, 1.0, u, l, 16), PBVR_OK);
    check_invariants(&t);
    double lo = rho_of(0.2, u, l), hi = rho_of(0.6, u, l);
    int doubled = 0;
    for (int k = 0; k + 1 < t.n; ++k)
      if (t.s[k] == 0.4 && t.s[k + 1] == 0.4)
      {
        ++doubled;
        CHECK_DBL(t.rho[k], lo);
        CHECK_DBL(t.rho[k + 1], hi);
      }
    CHECK_INT(doubled, 1);
    CHECK_INT(t.n, 4); /* 0, 0.4 twice, 1: α is constant on both sides */
    CHECK_DBL(pbvr_density_eval(&t, 0.4), hi); /* at the step: the right value */
    CHECK_DBL(pbvr_density_eval(&t, nextafter(0.4, 0.0)), lo);
    CHECK_DBL(pbvr_density_eval(&t, 0.4 - 1e-9), lo);
    CHECK_DBL(pbvr_density_eval(&t, 0.4 + 1e-9), hi);
    CHECK_REL(t.M, 0.4 * lo + 0.6 * hi, 1e-14);
    CHECK_DBL(pbvr_density_max(&t, 0.1, 0.39), lo);
    CHECK_DBL(pbvr_density_max(&t, 0.3, 0.5), hi);
    pbvr_density_free(&t);
  }
  {
    /* A step between sloped segments, off the uniform grid. */
    const double x[] = { 0.0, 0.37, 0.37, 1.0 };
    const double a[] = { 0.0, 0.5, 0.9, 0.1 };
    pbvr_density_table t;
    CHECK_INT(pbvr_density_build(&t, x, a, 4, 0.0, 1.0, u, l, 8), PBVR_OK);
    check_invariants(&t);
    CHECK_REL(pbvr_density_eval(&t, 0.37 - 1e-12), rho_of(0.5, u, l), 1e-9);
    CHECK_DBL(pbvr_density_eval(&t, 0.37), rho_of(0.9, u, l));
    CHECK_REL(pbvr_density_eval(&t, 0.37 + 1e-12), rho_of(0.9, u, l), 1e-9);
    CHECK_INT(t.n, 9 + 2);
    pbvr_density_free(&t);
  }
}

/* pbvr_density_interval's buckets give what its binary search gives, on a
 * table with uniform knots, control points between them and a step (two
 * knots at one s), at random values, at every knot and one ulp either side. */
static void test_interval_buckets(void)
{
  const double x[] = { 0.0, 0.1234, 0.3, 0.3, 0.5, 0.50001, 0.9, 1.0 };
  const double a[] = { 0.1, 0.2, 0.2, 0.7, 0.4, 0.0, 0.6, 0.6 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 8, 0.0, 1.0, 0.1, 0.01, 37), PBVR_OK);
  CHECK(t.bucket != NULL && t.nbuckets > 0);
  pbvr_density_table plain = t;
  plain.bucket = NULL; /* the binary search */
  size_t differ = 0, tried = 0;
  uint64_t state = 12345;
  for (int i = 0; i < 200000; ++i)
  {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    double u = (double)(state >> 11) * 0x1.0p-53 * 1.2 - 0.1;
    differ += pbvr_density_interval(&t, u) != pbvr_density_interval(&plain, u);
    ++tried;
  }
  for (int k = 0; k < t.n; ++k)
    for (int d = -1; d <= 1; ++d)
    {
      double u = d < 0 ? nextafter(t.s[k], -1.0) : (d > 0 ? nextafter(t.s[k], 2.0) : t.s[k]);
      differ += pbvr_density_interval(&t, u) != pbvr_density_interval(&plain, u);
      ++tried;
    }
  printf("interval buckets: %zu of %zu lookups differ from the binary search\n", differ, tried);
  CHECK_INT(differ, 0);
  pbvr_density_free(&t);
}

/* A particle size and unit distance so small that ρ overflows: refused
 * (the fuzzer found the NaN it gave the pre-generation). */
static void test_overflow(void)
{
  const double x[] = { 0.0, 1.0 };
  const double a[] = { 0.5, 0.5 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, 1e-200, 1e-200, 8), PBVR_ERR_ARGUMENT);
  CHECK(t.n == 0 && t.s == NULL);
  CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, 1e-20, 1e-20, 8), PBVR_OK); /* ρ ~ 7e59: fine */
  pbvr_density_free(&t);
}

int main(void)
{
  test_interval_buckets();
  test_overflow();
  test_known_values();
  test_M_converges();
  test_spike();
  test_cap();
  test_empty();
  test_clamp();
  test_bad_arguments();
  test_step();
  PBVR_TEST_END();
}
