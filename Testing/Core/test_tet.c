/* Tetrahedron geometry (pbvr_tet.h): volume in both orientations, the
 * gradient of a linear field (the edge system solved by rows), the sorted
 * order, the degenerate classes, far-from-origin coordinates and the
 * uniformity of pbvr_tet_uniform_point. */
#include "pbvr_rng.h"
#include "pbvr_tet.h"
#include "pbvr_test.h"

#include <math.h>
#include <string.h>

static double det3(const double a[3], const double b[3], const double c[3])
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
    a[2] * (b[0] * c[1] - b[1] * c[0]);
}

static double norm3(const double a[3])
{
  return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

static void test_volume(void)
{
  /* det of the edges (2,0,0), (0,3,0), (0,0,4) is 24: V = 4. */
  double v[4][3] = { { 1, 1, 1 }, { 3, 1, 1 }, { 1, 4, 1 }, { 1, 1, 5 } };
  double S[4] = { 0.0, 1.0, 2.0, 3.0 };
  pbvr_tet t;
  pbvr_tet_setup(&t, v, S, 0.0, 1.0);
  CHECK_INT(t.status, PBVR_TET_OK);
  CHECK_DBL(t.det, 24.0);
  CHECK_DBL(t.volume, 4.0);
  /* Swap vertices 1 and 2 (and their values): the other orientation. */
  double w[4][3] = { { 1, 1, 1 }, { 1, 4, 1 }, { 3, 1, 1 }, { 1, 1, 5 } };
  double T[4] = { 0.0, 2.0, 1.0, 3.0 };
  pbvr_tet_setup(&t, w, T, 0.0, 1.0);
  CHECK_INT(t.status, PBVR_TET_OK);
  CHECK_DBL(t.det, -24.0);
  CHECK_DBL(t.volume, 4.0);
  /* The same linear field: gradient (1/2, 2/3, 3/4) either way. */
  CHECK_REL(t.g[0], 0.5, 1e-15);
  CHECK_REL(t.g[1], 2.0 / 3.0, 1e-15);
  CHECK_REL(t.g[2], 0.75, 1e-15);
  /* A sheared tet with integer coordinates: exact |det| / 6. */
  double u[4][3] = { { 0, 0, 0 }, { 1, 2, 3 }, { -2, 1, 1 }, { 3, -1, 2 } };
  double dv = det3(u[1], u[2], u[3]); /* 1(2+1) - 2(-4-3) + 3(2-3) = 14 */
  CHECK_DBL(dv, 14.0);
  pbvr_tet_setup(&t, u, S, 0.0, 1.0);
  CHECK_DBL(fabs(t.det), 14.0);
  CHECK_DBL(t.volume, 14.0 / 6.0);
  double tmp[3];
  memcpy(tmp, u[2], sizeof(tmp));
  memcpy(u[2], u[3], sizeof(tmp));
  memcpy(u[3], tmp, sizeof(tmp));
  pbvr_tet_setup(&t, u, S, 0.0, 1.0);
  CHECK_DBL(t.det, -14.0);
  CHECK_DBL(t.volume, 14.0 / 6.0);
}

/* A random tet with the edge matrix not close to singular: |det| at least
 * 0.05 |e1||e2||e3| (its condition number stays below a few hundred). */
static void random_tet(test_rng* r, double v[4][3], double scale)
{
  for (;;)
  {
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        v[i][c] = scale * test_range(r, -1.0, 1.0);
    double e[3][3];
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c)
        e[i][c] = v[i + 1][c] - v[0][c];
    if (fabs(det3(e[0], e[1], e[2])) >= 0.05 * norm3(e[0]) * norm3(e[1]) * norm3(e[2]))
      return;
  }
}

static void check_sorted(const pbvr_tet* t, const double S[4], double range_min, double inv_width)
{
  int seen[4] = { 0, 0, 0, 0 };
  for (int k = 0; k < 4; ++k)
  {
    CHECK(t->order[k] >= 0 && t->order[k] < 4);
    if (t->order[k] >= 0 && t->order[k] < 4)
      seen[t->order[k]]++;
  }
  CHECK(seen[0] == 1 && seen[1] == 1 && seen[2] == 1 && seen[3] == 1);
  for (int k = 0; k < 4; ++k)
    CHECK_DBL(t->t[k], (S[k] - range_min) * inv_width);
  for (int k = 1; k < 4; ++k)
    CHECK(S[t->order[k]] >= S[t->order[k - 1]]);
  CHECK_DBL(t->t0, t->t[t->order[0]]);
  CHECK_DBL(t->d[0], 0.0);
  for (int k = 1; k < 4; ++k)
  {
    CHECK_DBL(t->d[k], (S[t->order[k]] - S[t->order[0]]) * inv_width);
    CHECK(t->d[k] >= t->d[k - 1]);
  }
}

/* s = a + b·x: the gradient comes back to 1e-12 relative. This fails with
 * the transposed edge matrix (KVS's bug) by O(1). */
static void test_gradient(void)
{
  test_rng r = { 12345 };
  double worst = 0.0;
  for (int n = 0; n < 1000; ++n)
  {
    double v[4][3], b[3], S[4];
    random_tet(&r, v, test_range(&r, 0.01, 10.0));
    for (int c = 0; c < 3; ++c)
      b[c] = test_range(&r, -5.0, 5.0);
    double a = test_range(&r, -1.0, 1.0);
    for (int i = 0; i < 4; ++i)
      S[i] = a + b[0] * v[i][0] + b[1] * v[i][1] + b[2] * v[i][2];
    /* A scalar range [lo, lo + width]: the gradient is b / width. */
    double lo = -3.0, width = 7.5, inv = 1.0 / width;
    pbvr_tet t;
    pbvr_tet_setup(&t, v, S, lo, inv);
    CHECK_INT(t.status, PBVR_TET_OK);
    double err[3], bn[3];
    for (int c = 0; c < 3; ++c)
    {
      bn[c] = b[c] * inv;
      err[c] = t.g[c] - bn[c];
      CHECK_DBL(t.p[0][c], 0.0);
      CHECK_DBL(t.v0[c], v[0][c]);
      for (int i = 1; i < 4; ++i)
        CHECK_DBL(t.p[i][c], v[i][c] - v[0][c]);
    }
    double rel = norm3(err) / norm3(bn);
    if (rel > worst)
      worst = rel;
    CHECK_MSG(rel <= 1e-12, "tet %d: gradient relative error %.3g", n, rel);
    CHECK_REL(t.gnorm, norm3(bn), 1e-12);
    double e[3][3];
    for (int i = 0; i < 3; ++i)
      for (int c = 0; c < 3; ++c)
        e[i][c] = v[i + 1][c] - v[0][c];
    CHECK_REL(t.volume, fabs(det3(e[0], e[1], e[2])) / 6.0, 1e-13);
    check_sorted(&t, S, lo, inv);
    /* The scalar at each vertex, and barycentric coordinates of vertices. */
    for (int i = 0; i < 4; ++i)
    {
      CHECK_NEAR(pbvr_tet_scalar(&t, t.p[i]), t.t[i], 1e-12 * (1.0 + fabs(t.t[i])));
      double bc[3];
      pbvr_tet_barycentric(&t, t.p[i], bc);
      for (int k = 0; k < 3; ++k)
        CHECK_NEAR(bc[k], (i == k + 1) ? 1.0 : 0.0, 1e-12);
    }
  }
  printf("gradient: worst relative error over 1000 tets %.3g\n", worst);
}

/* The same tets 1e6 away from the origin: the local frame keeps the edges
 * exact, the gradient stays within 1e-9. The field is evaluated here from
 * exact local coordinates, so the input carries no rounding of its own. */
static void test_far_from_origin(void)
{
  test_rng r = { 777 };
  double worst = 0.0;
  for (int n = 0; n < 1000; ++n)
  {
    double loc[4][3], v[4][3], b[3], S[4];
    random_tet(&r, loc, 1.0);
    const double offset[3] = { 1e6, -2e6, 1.5e6 };
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        v[i][c] = offset[c] + loc[i][c];
    for (int c = 0; c < 3; ++c)
      b[c] = test_range(&r, -5.0, 5.0);
    for (int i = 0; i < 4; ++i)
    {
      double d[3]; /* exact: v - offset, by Sterbenz */
      for (int c = 0; c < 3; ++c)
        d[c] = v[i][c] - offset[c];
      S[i] = 0.5 + b[0] * d[0] + b[1] * d[1] + b[2] * d[2];
    }
    pbvr_tet t;
    pbvr_tet_setup(&t, v, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_OK);
    double err[3] = { t.g[0] - b[0], t.g[1] - b[1], t.g[2] - b[2] };
    double rel = norm3(err) / norm3(b);
    if (rel > worst)
      worst = rel;
    CHECK_MSG(rel <= 1e-9, "tet %d at 1e6: gradient relative error %.3g", n, rel);
  }
  printf("gradient at 1e6: worst relative error %.3g\n", worst);
}

static void test_degenerate(void)
{
  pbvr_tet t;
  {
    /* Coplanar: the fourth point in the plane z = 0. */
    double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0.3, 0.4, 0 } };
    double S[4] = { 0.0, 0.2, 0.4, 0.9 };
    pbvr_tet_setup(&t, v, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_ZERO_VOLUME);
    CHECK_DBL(t.volume, 0.0);
    CHECK_DBL(t.gnorm, 0.0);
    /* Coplanar up to rounding (the plane through three non-axis points). */
    double w[4][3] = { { 0.1, 0.2, 0.3 }, { 1.1, 0.7, 0.4 }, { 0.3, 1.9, 0.8 }, { 0, 0, 0 } };
    for (int c = 0; c < 3; ++c)
      w[3][c] = 0.6 * w[1][c] + 0.7 * w[2][c] - 0.3 * w[0][c];
    pbvr_tet_setup(&t, w, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_ZERO_VOLUME);
    /* Two coincident points. */
    double c2[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 0, 0 }, { 0, 0, 1 } };
    pbvr_tet_setup(&t, c2, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_ZERO_VOLUME);
  }
  {
    /* A thin but valid cell (height 1e-6) is not zero volume. */
    double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0.3, 0.3, 1e-6 } };
    double S[4] = { 0.0, 0.2, 0.4, 0.9 };
    pbvr_tet_setup(&t, v, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_OK);
    CHECK_REL(t.volume, 1e-6 / 6.0, 1e-9);
  }
  {
    double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    double S[4] = { 0.25, 0.25, 0.25, 0.25 };
    pbvr_tet_setup(&t, v, S, 0.0, 2.0);
    CHECK_INT(t.status, PBVR_TET_FLAT);
    CHECK_DBL(t.gnorm, 0.0);
    CHECK_DBL(t.g[0], 0.0);
    CHECK_DBL(t.g[1], 0.0);
    CHECK_DBL(t.g[2], 0.0);
    CHECK_DBL(t.volume, 1.0 / 6.0);
    CHECK_DBL(t.t0, 0.5);
    CHECK_DBL(t.d[3], 0.0);
    /* NaN and infinity, in a coordinate or a scalar. */
    const double bad[2] = { NAN, INFINITY };
    for (int k = 0; k < 2; ++k)
      for (int i = 0; i < 4; ++i)
      {
        double w[4][3];
        memcpy(w, v, sizeof(w));
        double T[4] = { 0.1, 0.2, 0.3, 0.4 };
        w[i][i % 3] = bad[k];
        pbvr_tet_setup(&t, w, T, 0.0, 1.0);
        CHECK_INT(t.status, PBVR_TET_INVALID);
        CHECK_DBL(t.volume, 0.0);
        CHECK_DBL(t.gnorm, 0.0);
        T[i] = bad[k];
        pbvr_tet_setup(&t, v, T, 0.0, 1.0);
        CHECK_INT(t.status, PBVR_TET_INVALID);
        CHECK_DBL(t.volume, 0.0);
        CHECK_DBL(t.gnorm, 0.0);
      }
  }
  {
    /* Ties in the sort keep a valid permutation. */
    double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    double S[4] = { 0.7, 0.2, 0.7, 0.2 };
    pbvr_tet_setup(&t, v, S, 0.0, 1.0);
    CHECK_INT(t.status, PBVR_TET_OK);
    check_sorted(&t, S, 0.0, 1.0);
    CHECK_DBL(t.d[1], 0.0);
    CHECK_DBL(t.d[2], 0.7 - 0.2);
    CHECK_DBL(t.d[3], 0.7 - 0.2);
  }
  {
    /* All 24 permutations of four distinct values sort. */
    double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
    const double vals[4] = { 0.1, 0.35, 0.6, 0.95 };
    int perm[24][4];
    CHECK_INT(test_permutations4(perm), 24);
    for (int k = 0; k < 24; ++k)
    {
      const int* p = perm[k];
      double S[4] = { vals[p[0]], vals[p[1]], vals[p[2]], vals[p[3]] };
      pbvr_tet_setup(&t, v, S, 0.0, 1.0);
      check_sorted(&t, S, 0.0, 1.0);
      CHECK_DBL(t.t0, 0.1);
      CHECK_DBL(t.d[3], 0.95 - 0.1);
    }
  }
}

/* Beta(1, 3), the marginal of each barycentric coordinate of a uniform
 * point, and Beta(2, 2), that of the sum of two. */
static double beta13_cdf(double x)
{
  if (x <= 0.0)
    return 0.0;
  if (x >= 1.0)
    return 1.0;
  return 1.0 - (1.0 - x) * (1.0 - x) * (1.0 - x);
}

static double beta22_cdf(double x)
{
  if (x <= 0.0)
    return 0.0;
  if (x >= 1.0)
    return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

static void test_uniform_point(void)
{
  double v[4][3] = { { 0.3, -0.2, 1.0 }, { 2.0, 0.1, 1.2 }, { 0.5, 1.7, 0.9 }, { 0.8, 0.4, 3.1 } };
  double S[4] = { 0.0, 1.0, 2.0, 3.0 };
  pbvr_tet t;
  pbvr_tet_setup(&t, v, S, 0.0, 1.0);
  CHECK_INT(t.status, PBVR_TET_OK);
  enum { NP = 200000 };
  double* lam[5];
  for (int k = 0; k < 5; ++k)
    lam[k] = malloc(sizeof(double) * NP);
  double sum[4] = { 0, 0, 0, 0 };
  double sum2[4] = { 0, 0, 0, 0 };
  pbvr_rng rng = pbvr_rng_make(42, 7, 1);
  size_t outside = 0;
  for (int n = 0; n < NP; ++n)
  {
    double x[3], b[3];
    pbvr_tet_uniform_point(&t, &rng, x);
    pbvr_tet_barycentric(&t, x, b);
    double l4[4] = { 1.0 - b[0] - b[1] - b[2], b[0], b[1], b[2] };
    for (int k = 0; k < 4; ++k)
    {
      if (!(l4[k] >= -1e-12 && l4[k] <= 1.0 + 1e-12))
        ++outside;
      sum[k] += l4[k];
      sum2[k] += l4[k] * l4[k];
      lam[k][n] = l4[k];
    }
    lam[4][n] = l4[1] + l4[3];
  }
  CHECK_INT(outside, 0);
  /* Dirichlet(1,1,1,1): mean 1/4, variance 3/80, E[λ²] = 1/10. */
  const double sigma_mean = sqrt(3.0 / 80.0 / NP);
  for (int k = 0; k < 4; ++k)
  {
    double mean = sum[k] / NP;
    CHECK_MSG(fabs(mean - 0.25) <= 5.0 * sigma_mean, "λ%d mean %.6f, 5σ = %.2g", k, mean,
      5.0 * sigma_mean);
    /* sd of λ² is sqrt(E λ⁴ - 1/100) = sqrt(24/840 - 1/100) */
    double sigma2 = sqrt((24.0 / 840.0 - 0.01) / NP);
    CHECK_MSG(fabs(sum2[k] / NP - 0.1) <= 5.0 * sigma2, "λ%d second moment %.6f", k,
      sum2[k] / NP);
  }
  /* KS of the marginals: Beta(1,3) each, Beta(2,2) for a pair's sum. */
  const double crit = PBVR_KS_CRIT_0001 / sqrt((double)NP);
  for (int k = 0; k < 4; ++k)
  {
    double D = test_ks(lam[k], NP, beta13_cdf);
    CHECK_MSG(D < crit, "λ%d: KS D = %.5f, critical %.5f", k, D, crit);
  }
  double D = test_ks(lam[4], NP, beta22_cdf);
  CHECK_MSG(D < crit, "λ1 + λ3: KS D = %.5f, critical %.5f", D, crit);
  for (int k = 0; k < 5; ++k)
    free(lam[k]);
}

int main(void)
{
  test_volume();
  test_gradient();
  test_far_from_origin();
  test_degenerate();
  test_uniform_point();
  PBVR_TEST_END();
}
