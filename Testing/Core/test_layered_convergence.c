/* Layered sampling's count on one tetrahedron against the exact integral,
 * as in the paper's figure 2: the RMS relative error over independent
 * pre-generations falls as N^-1/2 (fitted slope in [-0.6, -0.4]), and at
 * every N it is at least 5 times smaller than Monte Carlo integration's with
 * K = N points (the paper reports 17 times). The mean over seeds is also
 * unbiased: within 4 standard errors of the exact count.
 *
 * The TF is a triangular opacity peak of total width 1% of the range (α up
 * to 0.9 at s = 0.5) on a zero background. The cell is the regular
 * tetrahedron on alternate corners of the unit cube, with s = z: its values
 * (0, 0, 1, 1) span the whole TF range. The ratio to Monte Carlo depends on
 * the cell: it is about 10 here, about 6 for a generic cell whose
 * cross-sections fill less of its box in the L frame.
 *
 * Seeds: layered 40, 40, 30, 10 for N = 1e3 .. 1e6 (pbvr_pregen_make takes
 * about 0.3 s at N = 1e6 on the 2-core test machine, mostly qsort), Monte
 * Carlo 40, 40, 40, 20. Each RMS is then known to 11 to 22%; over 8 sets of
 * seeds the fitted slope ranged from -0.48 to -0.56 and the smallest ratio
 * was 7.5.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_layered.h"
#include "pbvr_montecarlo.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"
#include "pbvr_test.h"
#include "pbvr_reference.h"

#include <math.h>
#include <time.h>

/* The peak: total width and height. */
#define WIDTH 0.01
#define AMAX 0.9

int main(void)
{
  /* The regular tetrahedron on alternate cube corners; s = z. */
  const double v[4][3] = { { 0, 0, 0 }, { 1, 1, 0 }, { 1, 0, 1 }, { 0, 1, 1 } };
  const double S[4] = { 0.0, 0.0, 1.0, 1.0 };
  const double x[] = { 0.0, 0.5 - 0.5 * WIDTH, 0.5, 0.5 + 0.5 * WIDTH, 1.0 };
  const double a[] = { 0.0, 0.0, AMAX, 0.0, 0.0 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 1.0, 0.05, 256), PBVR_OK);
  pbvr_tet tet;
  pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
  CHECK_INT(tet.status, PBVR_TET_OK);
  CHECK_DBL(tet.t0, 0.0);
  CHECK_DBL(tet.d[3], 1.0);
  pbvr_exact_piece pieces[300];
  const double exact = pbvr_exact_count(&table, &tet, pieces);
  /* The reference of test_exact_quadrature agrees (belt and braces). */
  pbvr_ref_tet rt;
  pbvr_ref_tet_init(&rt, v, S, 0.0, 1.0);
  CHECK_REL(exact, (double)pbvr_ref_count(&table, &rt), 1e-9);
  CHECK(exact > 0.0);
  printf("exact count %.10g\n", exact);

  const size_t Ns[4] = { 1000, 10000, 100000, 1000000 };
  const int seeds[4] = { 40, 40, 30, 10 };
  const int mc_seeds[4] = { 40, 40, 40, 20 };
  double logN[4], logE[4];
  clock_t start = clock();
  for (int i = 0; i < 4; ++i)
  {
    size_t N = Ns[i];
    double sum_l = 0.0, sum_m = 0.0, mean_l = 0.0, counts[40];
    for (int k = 0; k < mc_seeds[i]; ++k)
    {
      pbvr_rng rng = pbvr_rng_make(2000u + (uint64_t)k, 17, 5);
      double m = pbvr_montecarlo_count(&table, &tet, (int)N, &rng);
      sum_m += (m - exact) * (m - exact);
    }
    for (int k = 0; k < seeds[i]; ++k)
    {
      pbvr_pregen pre;
      CHECK_INT(pbvr_pregen_make(&pre, &table, N, 1000u + (uint64_t)k), PBVR_OK);
      CHECK_INT(pre.N, N);
      pbvr_layered_cell cell;
      pbvr_layered_fit(&pre, &tet, &cell);
      size_t N_in = pbvr_layered_insert(&pre, &cell, NULL);
      double n = pbvr_layered_count(&pre, &cell, N_in);
      sum_l += (n - exact) * (n - exact);
      mean_l += n;
      counts[k] = n;
      pbvr_pregen_free(&pre);
    }
    double El = sqrt(sum_l / seeds[i]) / exact, Em = sqrt(sum_m / mc_seeds[i]) / exact;
    mean_l /= seeds[i];
    double var = 0.0;
    for (int k = 0; k < seeds[i]; ++k)
      var += (counts[k] - mean_l) * (counts[k] - mean_l) / (seeds[i] - 1);
    double se = sqrt(var / seeds[i]);
    CHECK_MSG(fabs(mean_l - exact) <= 4.0 * se, "N = %zu: layered mean %.8g, exact %.8g, 4 SE %.3g",
      N, mean_l, exact, 4.0 * se);
    printf("N = %7zu: layered RMS error %.3e (mean %.6g), Monte Carlo %.3e, ratio %.1f\n", N, El,
      mean_l, Em, Em / El);
    CHECK_MSG(Em >= 5.0 * El, "N = %zu: Monte Carlo error %.3e is not 5 times layered's %.3e", N,
      Em, El);
    logN[i] = log((double)N);
    logE[i] = log(El);
  }
  /* Least squares: log E = log c + p log N. */
  double mx = 0.0, my = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    mx += logN[i] / 4;
    my += logE[i] / 4;
  }
  double sxy = 0.0, sxx = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    sxy += (logN[i] - mx) * (logE[i] - my);
    sxx += (logN[i] - mx) * (logN[i] - mx);
  }
  double p = sxy / sxx, c = exp(my - p * mx);
  printf("fit: E = %.3g N^%.3f (%.2f s)\n", c, p, (double)(clock() - start) / CLOCKS_PER_SEC);
  CHECK_MSG(p >= -0.6 && p <= -0.4, "slope %.3f outside [-0.6, -0.4]", p);
  pbvr_density_free(&table);
  PBVR_TEST_END();
}
