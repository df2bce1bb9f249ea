/* LAYERED's count with the index and the covering box (pbvr_layered.h):
 *
 * - N_in by the index equals the scan's on every cell of a synthetic mesh
 *   (Marschner-Lobb, n = 10: 6000 cells) with a narrow peak, where slabs
 *   hold up to all 100,000 pre-generated particles, and on 20,000 random
 *   tets, slivers among them, fitted into the box;
 * - unbiased: the mean over 24 seeds (N = 2,000, so each run is off by a
 *   few per cent) of the mesh's estimate is within 4 standard errors of the
 *   reference quadrature (Testing/Reference), and each run within 6 N^-1/2
 *   of its relative error scale;
 * - beyond the TF's range: a distance field whose TF range leaves out 30 %
 *   of the data at each end, with ρ's high end not zero. With the covering
 *   box the estimate is within 1 % of the reference at N = 100,000; the
 *   paper's box loses more than 20 % (the control: the case is real).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_layered.h"
#include "pbvr_reference.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"

#include <math.h>
#include <string.h>

static pbvr_mesh mesh_of(const pbvr_synthetic* syn)
{
  pbvr_mesh m = { syn->npoints, syn->ncells, syn->points, PBVR_FLOAT32, syn->scalars,
    PBVR_FLOAT32, syn->tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  return m;
}

static void test_index_equals_scan(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = mesh_of(&syn);
  const double x[] = { 0.0, 0.495, 0.5, 0.505, 1.0 };
  const double a[] = { 0.0, 0.0, 0.5, 0.0, 0.0 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 100000, 9), PBVR_OK);
  size_t cells = 0, big = 0, differ = 0, largest = 0;
  for (size_t c = 0; c < mesh.ncells; ++c)
  {
    pbvr_tet tet;
    test_cell_tet(&mesh, c, &table, &tet);
    if (tet.status != PBVR_TET_OK)
      continue;
    pbvr_layered_cell cell;
    pbvr_layered_fit(&pre, &tet, &cell);
    size_t scan = pbvr_layered_insert(&pre, &cell, NULL);
    size_t index = pbvr_layered_count_inside(&pre, &cell);
    size_t tree = pbvr_layered_index_count(&pre.index, cell.K, cell.k0, cell.S_min, cell.S_max);
    differ += (scan != index) + (scan != tree);
    ++cells;
    big += cell.hi - cell.lo > 20000;
    largest = cell.hi - cell.lo > largest ? cell.hi - cell.lo : largest;
  }
  printf("index against scan: %zu cells, %zu with slabs above 20,000 (largest %zu), %zu differ\n",
    cells, big, largest, differ);
  CHECK_INT(differ, 0);
  CHECK(big > 100);

  /* Random tets: vertices in the unit cube, values in [0, 1], a tenth of
   * them slivers (the fourth vertex near the plane of the other three). */
  test_rng state = { 12345 };
  size_t tested = 0;
  differ = 0;
  for (int k = 0; k < 20000; ++k)
  {
    double v[4][3], S[4];
    for (int i = 0; i < 4; ++i)
    {
      for (int j = 0; j < 3; ++j)
        v[i][j] = test_uniform(&state);
      S[i] = test_uniform(&state);
    }
    if (k % 10 == 0)
      for (int j = 0; j < 3; ++j)
        v[3][j] = (v[0][j] + v[1][j] + v[2][j]) / 3.0 + 1e-7 * test_uniform(&state);
    pbvr_tet tet;
    pbvr_tet_setup(&tet, v, S, 0.0, 1.0);
    if (tet.status != PBVR_TET_OK)
      continue;
    pbvr_layered_cell cell;
    pbvr_layered_fit(&pre, &tet, &cell);
    size_t tree = pbvr_layered_index_count(&pre.index, cell.K, cell.k0, cell.S_min, cell.S_max);
    differ += pbvr_layered_insert(&pre, &cell, NULL) != tree;
    ++tested;
  }
  printf("random tets: %zu tested, %zu differ\n", tested, differ);
  CHECK_INT(differ, 0);
  CHECK(tested > 15000);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
}

static double estimate(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_pregen* pre, pbvr_method method)
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = method; /* PBVR_LAYERED or PBVR_LAYERED_PAPER */
  p.pregen = pre;
  p.threads = 2;
  pbvr_stats st;
  CHECK_INT(pbvr_count(mesh, table, &p, &st), PBVR_OK);
  return st.estimate;
}

static void test_unbiased(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = mesh_of(&syn);
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);
  const double ref = (double)pbvr_ref_mesh_count(&table, &mesh, 1);
  enum { SEEDS = 24 };
  const size_t N = 2000;
  double sum = 0.0, sum2 = 0.0, worst = 0.0;
  for (int k = 0; k < SEEDS; ++k)
  {
    pbvr_pregen pre;
    CHECK_INT(pbvr_pregen_make_covering(&pre, &table, 0.0, 1.0, N, 100 + (uint64_t)k), PBVR_OK);
    double e = estimate(&mesh, &table, &pre, PBVR_LAYERED) / ref - 1.0;
    sum += e;
    sum2 += e * e;
    worst = fmax(worst, fabs(e));
    pbvr_pregen_free(&pre);
  }
  double mean = sum / SEEDS, sd = sqrt((sum2 - SEEDS * mean * mean) / (SEEDS - 1));
  double se = sd / sqrt((double)SEEDS);
  printf("unbiased: N = %zu, %d seeds: mean relative error %+.5f, standard error %.5f, sd %.4f, "
         "largest %.4f (N^-1/2 = %.4f)\n", N, SEEDS, mean, se, sd, worst, 1.0 / sqrt((double)N));
  CHECK_MSG(fabs(mean) <= 4.0 * se, "mean %+.5f beyond 4 standard errors %.5f", mean, se);
  CHECK(worst <= 6.0 / sqrt((double)N));
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
}

static void test_beyond_range(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 12, PBVR_FIELD_DISTANCE), 0);
  pbvr_mesh mesh = mesh_of(&syn);
  float lo = syn.scalars[0], hi = syn.scalars[0];
  for (size_t i = 0; i < syn.npoints; ++i)
  {
    lo = syn.scalars[i] < lo ? syn.scalars[i] : lo;
    hi = syn.scalars[i] > hi ? syn.scalars[i] : hi;
  }
  /* the TF over the middle 40 % of the data, its last opacity 0.3 */
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  const double r0 = lo + 0.3 * (hi - lo), r1 = hi - 0.3 * (hi - lo);
  double xs[6];
  for (int i = 0; i < 6; ++i)
    xs[i] = r0 + x[i] * (r1 - r0);
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, xs, a, 6, r0, r1, 1.0, 0.004, 64), PBVR_OK);
  const double ref = (double)pbvr_ref_mesh_count(&table, &mesh, 1);
  pbvr_pregen covering, paper;
  CHECK_INT(pbvr_pregen_make_covering(&covering, &table, lo, hi, 100000, 4), PBVR_OK);
  CHECK_INT(pbvr_pregen_make(&paper, &table, 100000, 4), PBVR_OK);
  CHECK(covering.s_box[covering.n - 1] > 1.5); /* the box reaches the data's end */
  CHECK_NEAR(covering.s_box[0], 0.0, 0.0);    /* ρ's low end is 0: not widened */
  double e_cover = estimate(&mesh, &table, &covering, PBVR_LAYERED) / ref - 1.0;
  double e_paper = estimate(&mesh, &table, &paper, PBVR_LAYERED_PAPER) / ref - 1.0;
  printf("beyond the TF's range: covering box %+.4f, the paper's box %+.4f of the reference %.1f\n",
    e_cover, e_paper, ref);
  CHECK(fabs(e_cover) < 0.01);
  CHECK(e_paper < -0.2);
  pbvr_pregen_free(&covering);
  pbvr_pregen_free(&paper);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
}

int main(void)
{
  test_index_equals_scan();
  test_unbiased();
  test_beyond_range();
  PBVR_TEST_END();
}
