/* The other samplers: the previous technique's count and uniform placement,
 * Metropolis placement, Monte Carlo's count and rejection placement
 * (pbvr_previous.h, pbvr_montecarlo.h, pbvr_rejection.h).
 *
 * - pbvr_previous_count is V ρ(mean of the four values) exactly;
 * - PREVIOUS places uniformly: barycentric means 1/4 within 5 sigma;
 * - a Metropolis chain's stationary density is ρ interpolated linearly from
 *   the vertices: E[λ_j] = (ρ_j + Σρ) / (5 Σρ), checked within 5 standard
 *   errors (batch means over 100 batches of a 400k-step chain);
 * - pbvr_montecarlo_count is unbiased: the mean over 400 seeds is within 4
 *   standard errors of the exact count;
 * - rejection placement (MONTECARLO's, and LAYERED's thin cells and
 *   shortage) follows ρ(s): KS of the scalar's PIT against U(0, 1) at
 *   significance 0.001, with the reference CDF of pbvr_test_reference.h.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_montecarlo.h"
#include "pbvr_previous.h"
#include "pbvr_rejection.h"
#include "pbvr_sampler.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"
#include "pbvr_reference.h"

#include <math.h>
#include <string.h>

static const double V[4][3] = { { 0.2, 0.1, 0.0 }, { 1.3, 0.2, 0.4 }, { 0.4, 1.1, 0.2 },
  { 0.6, 0.5, 1.2 } };
static const double S[4] = { 0.05, 0.62, 0.31, 0.93 };

static void test_previous_count(void)
{
  const double x[] = { 0.0, 0.3, 0.5, 1.0 };
  const double a[] = { 0.1, 0.7, 0.2, 0.9 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 4, 0.0, 1.0, 1.0, 0.1, 32), PBVR_OK);
  test_rng r = { 8 };
  for (int n = 0; n < 100; ++n)
  {
    double v[4][3], s[4];
    for (int i = 0; i < 4; ++i)
    {
      for (int c = 0; c < 3; ++c)
        v[i][c] = test_range(&r, -1.0, 1.0);
      s[i] = test_range(&r, -0.2, 1.2);
    }
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, s, 0.0, 1.0);
    double mean = 0.25 * (tet.t[0] + tet.t[1] + tet.t[2] + tet.t[3]);
    CHECK_DBL(pbvr_previous_count(&t, &tet), tet.volume * pbvr_density_eval(&t, mean));
  }
  double v[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 1, 1, 0 } };
  pbvr_tet tet;
  pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
  CHECK_INT(tet.status, PBVR_TET_ZERO_VOLUME);
  CHECK_DBL(pbvr_previous_count(&t, &tet), 0.0);
  pbvr_rng rng = pbvr_rng_make(1, 2, 3);
  CHECK_DBL(pbvr_montecarlo_count(&t, &tet, 100, &rng), 0.0);
  pbvr_tet_setup(&tet, V, S, 0.0, 1.0);
  CHECK_DBL(pbvr_montecarlo_count(&t, &tet, 0, &rng), 0.0);
  pbvr_density_free(&t);
}

static void test_montecarlo_unbiased(void)
{
  const double x[] = { 0.0, 0.3, 0.5, 1.0 };
  const double a[] = { 0.1, 0.7, 0.2, 0.9 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 4, 0.0, 1.0, 1.0, 0.1, 32), PBVR_OK);
  pbvr_tet tet;
  pbvr_tet_setup(&tet, V, S, 0.0, 1.0);
  pbvr_exact_piece pieces[64];
  double exact = pbvr_exact_count(&t, &tet, pieces);
  enum { SEEDS = 400, K = 1000 };
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < SEEDS; ++k)
  {
    pbvr_rng rng = pbvr_rng_make(5, (uint64_t)k, PBVR_STREAM_COUNT);
    double n = pbvr_montecarlo_count(&t, &tet, K, &rng);
    sum += n;
    sum2 += n * n;
  }
  double mean = sum / SEEDS, sd = sqrt((sum2 / SEEDS - mean * mean) * SEEDS / (SEEDS - 1));
  double se = sd / sqrt((double)SEEDS);
  printf("Monte Carlo: mean %.6f over %d seeds (SE %.2g), exact %.6f\n", mean, SEEDS, se, exact);
  CHECK_MSG(fabs(mean - exact) <= 4.0 * se, "mean %.6f, exact %.6f, 4 SE %.3g", mean, exact,
    4.0 * se);
  CHECK(sd > 0.0);
  pbvr_density_free(&t);
}

static void test_metropolis(void)
{
  /* A ramp: ρ at the vertices 0 .. large, one vertex at zero density. */
  const double x[] = { 0.05, 1.0 };
  const double a[] = { 0.0, 0.95 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 2, 0.0, 1.0, 1.0, 0.1, 64), PBVR_OK);
  pbvr_tet tet;
  pbvr_tet_setup(&tet, V, S, 0.0, 1.0);
  pbvr_rng rng = pbvr_rng_make(9, 9, PBVR_STREAM_PLACE);
  pbvr_metropolis chain;
  pbvr_metropolis_start(&chain, &t, &tet, &rng);
  double rs = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    CHECK_DBL(chain.rho_vertex[i], pbvr_density_eval(&t, tet.t[i]));
    rs += chain.rho_vertex[i];
  }
  CHECK_DBL(chain.rho_vertex[0], 0.0);
  enum { BATCHES = 100, STEPS = 4000 };
  double bm[BATCHES][4];
  size_t moved = 0;
  for (int b = 0; b < BATCHES; ++b)
  {
    double acc[4] = { 0, 0, 0, 0 };
    for (int k = 0; k < STEPS; ++k)
    {
      double before[3] = { chain.x[0], chain.x[1], chain.x[2] };
      pbvr_metropolis_step(&chain, &tet, &rng);
      moved += memcmp(before, chain.x, sizeof(before)) != 0;
      double bc[3];
      pbvr_tet_barycentric(&tet, chain.x, bc);
      double l4[4] = { 1.0 - bc[0] - bc[1] - bc[2], bc[0], bc[1], bc[2] };
      for (int j = 0; j < 4; ++j)
        acc[j] += l4[j];
    }
    for (int j = 0; j < 4; ++j)
      bm[b][j] = acc[j] / STEPS;
  }
  for (int j = 0; j < 4; ++j)
  {
    double mean = 0.0, var = 0.0;
    for (int b = 0; b < BATCHES; ++b)
      mean += bm[b][j] / BATCHES;
    for (int b = 0; b < BATCHES; ++b)
      var += (bm[b][j] - mean) * (bm[b][j] - mean) / (BATCHES - 1);
    double se = sqrt(var / BATCHES);
    double want = (chain.rho_vertex[j] + rs) / (5.0 * rs);
    printf("Metropolis: E[lambda_%d] = %.5f (SE %.2g), target %.5f, uniform 0.25\n", j, mean, se,
      want);
    CHECK_MSG(fabs(mean - want) <= 5.0 * se, "lambda_%d: %.5f vs %.5f (5 SE %.3g)", j, mean, want,
      5.0 * se);
  }
  /* It is a chain: some proposals are rejected, most are not. */
  CHECK(moved < (size_t)BATCHES * STEPS && moved > (size_t)BATCHES * STEPS / 4);
  pbvr_density_free(&t);
}

/* PREVIOUS (uniform) and MONTECARLO (rejection) through pbvr_sample on one
 * cell with many particles. */
static void test_placement(void)
{
  const double x[] = { 0.0, 0.4, 0.45, 0.5, 1.0 };
  const double a[] = { 0.05, 0.1, 0.9, 0.1, 0.4 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, x, a, 5, 0.0, 1.0, 1.0, 0.004, 64), PBVR_OK);
  double pts[12], sc[4];
  for (int i = 0; i < 4; ++i)
  {
    memcpy(pts + 3 * i, V[i], sizeof(double) * 3);
    sc[i] = S[i];
  }
  const int64_t ids[4] = { 0, 1, 2, 3 };
  pbvr_mesh mesh = { 4, 1, pts, PBVR_FLOAT64, sc, PBVR_FLOAT64, ids, NULL, NULL, NULL, PBVR_FLOAT32 };
  test_bary bary;
  test_bary_init(&bary, V);
  pbvr_ref_tet r;
  pbvr_ref_tet_init(&r, V, S, 0.0, 1.0);
  pbvr_ref_cdf cdf;
  pbvr_ref_cdf_init(&cdf, &t, &r);
  const pbvr_method methods[2] = { PBVR_PREVIOUS, PBVR_MONTECARLO };
  for (int mi = 0; mi < 2; ++mi)
  {
    const pbvr_method m = methods[mi];
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = m;
    p.repeat_level = 8;
    p.seed = 13;
    p.samples = 256;
    pbvr_particles out;
    pbvr_stats st;
    CHECK_INT(pbvr_sample(&mesh, &t, &p, &out, &st), PBVR_OK);
    size_t N = out.count;
    CHECK(N > 20000);
    double sum[4] = { 0, 0, 0, 0 };
    double* u = malloc(sizeof(double) * N);
    size_t outside = 0;
    for (size_t i = 0; i < N; ++i)
    {
      double xo[3] = { out.xyz[3 * i], out.xyz[3 * i + 1], out.xyz[3 * i + 2] }, lam[4];
      test_bary_eval(&bary, xo, lam);
      outside += fmin(fmin(lam[0], lam[1]), fmin(lam[2], lam[3])) < -1e-6;
      for (int j = 0; j < 4; ++j)
        sum[j] += lam[j];
      u[i] = (double)pbvr_ref_cdf_eval(&cdf, (long double)out.scalar[i]);
    }
    CHECK_INT(outside, 0);
    const double crit = PBVR_KS_CRIT_0001 / sqrt((double)N);
    double D = test_ks(u, N, NULL);
    if (m == PBVR_PREVIOUS)
    {
      const double sigma = sqrt(3.0 / 80.0 / (double)N);
      for (int j = 0; j < 4; ++j)
        CHECK_MSG(fabs(sum[j] / (double)N - 0.25) <= 5.0 * sigma, "previous: lambda_%d mean %.5f",
          j, sum[j] / (double)N);
      /* Uniform placement is not the target density: the PIT is far from
       * uniform (the test can tell). */
      CHECK_MSG(D > 10.0 * crit, "previous: KS D = %.4f, expected far above %.4f", D, crit);
    }
    else
    {
      printf("Monte Carlo placement: %zu particles, KS D = %.5f, critical %.5f, fallbacks %zu\n",
        N, D, crit, st.rejection_fallbacks);
      CHECK_MSG(D < crit, "Monte Carlo placement: KS D = %.5f >= %.5f", D, crit);
    }
    free(u);
    pbvr_particles_free(&out);
  }
  pbvr_ref_cdf_free(&cdf);
  pbvr_density_free(&t);
}

int main(void)
{
  test_previous_count();
  test_montecarlo_unbiased();
  test_metropolis();
  test_placement();
  PBVR_TEST_END();
}
