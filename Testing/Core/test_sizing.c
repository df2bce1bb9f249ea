/* Particles sized for a camera (pbvr_params.sizing, pbvr_sizing in
 * pbvr_sampler.h), on a synthetic Marschner-Lobb mesh of 24,576 cells in
 * [-1, 1]^3:
 *
 * - pbvr_sizing_level: a cell's side l 2^(-j/2) lies within 2^(1/4) of the
 *   pixel's size at its centroid, unless clamped; a parallel camera gives
 *   every cell one level;
 * - one level for every cell: the estimate is exactly 2^j times the one
 *   without sizing (ρ_j = 2^j ρ, exactly), and the output has R + 1 offsets;
 *   coarsened by j levels (pbvr_sizing_coarsen) it is the unsized one;
 * - a perspective camera spreads the cells over several levels; each
 *   level's particles, for Exact, Layered and Previous, are byte-identical
 *   to those of a mesh made of that level's cells alone (counted here from
 *   the points) at that level, so a cell's particles depend on its level
 *   only: the same with a wider level range (the levels added are empty),
 *   and with 1 or 2 threads;
 * - a view and sizing together leave out what the view leaves out;
 * - pbvr_sizing_fit's levels of the mesh's box hold every cell's;
 * - bad sizings are refused.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cell c's centroid, as the sampler takes it. */
static void centroid(const pbvr_synthetic* syn, size_t c, double x[3])
{
  double v[4][3];
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 3; ++k)
      v[i][k] = syn->points[3 * syn->tets[4 * c + (size_t)i] + (size_t)k];
  for (int k = 0; k < 3; ++k)
    x[k] = v[0][k] + 0.25 * ((v[1][k] - v[0][k]) + (v[2][k] - v[0][k]) + (v[3][k] - v[0][k]));
}

/* Particles [a, b) of p and [c, d) of q are the same, byte for byte. */
static int same_range(const pbvr_particles* p, size_t a, size_t b, const pbvr_particles* q, size_t c,
  size_t d)
{
  return b - a == d - c &&
    memcmp(p->xyz + 3 * a, q->xyz + 3 * c, sizeof(float) * 3 * (b - a)) == 0 &&
    memcmp(p->scalar + a, q->scalar + c, sizeof(float) * (b - a)) == 0 &&
    memcmp(p->pass + a, q->pass + c, sizeof(uint16_t) * (b - a)) == 0;
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 16, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  const double l = 0.04;
  const double x[] = { 0.0, 1.0 };
  const double a[] = { 0.02, 0.1 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 2, 0.0, 1.0, 0.5, l, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);
  const int R = 4;

  /* The level of a cell: nearest side in ratio. */
  pbvr_sizing z = { { 0, 0, -5 }, { 0, 0, 1 }, 0.002, 1e-6, -20, 20 };
  for (size_t c = 0; c < syn.ncells; c += 7)
  {
    double m[3];
    centroid(&syn, c, m);
    int j = pbvr_sizing_level(&z, l, m);
    double pixel = z.per_depth * (m[2] + 5.0);
    double sigma = l * pow(2.0, -0.5 * j) / pixel;
    CHECK_MSG(sigma >= pow(2.0, -0.25) * (1 - 1e-12) && sigma <= pow(2.0, 0.25) * (1 + 1e-12),
      "cell %zu: side %.4f pixels", c, sigma);
  }
  z.level_max = 2;
  const double far[3] = { 0, 0, 1e7 };
  CHECK_INT(pbvr_sizing_level(&z, l, far), -20);
  const double near[3] = { 0, 0, -5 };
  CHECK_INT(pbvr_sizing_level(&z, l, near), 2);

  const pbvr_method methods[3] = { PBVR_EXACT, PBVR_LAYERED, PBVR_PREVIOUS };
  for (int k = 0; k < 3; ++k)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = methods[k];
    p.repeat_level = R;
    p.pregen = &pre;
    const char* name = pbvr_method_name(p.method);

    /* A parallel camera: one level. */
    pbvr_stats plain, one;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &plain), PBVR_OK);
    pbvr_sizing par = { { 0, 0, 0 }, { 0, 0, 1 }, 0.0, l / 2.0, -8, 8 };
    const double anywhere[3] = { 0.3, -0.7, 0.1 };
    CHECK_INT(pbvr_sizing_level(&par, l, anywhere), 2);
    par.level_min = par.level_max = 2;
    p.sizing = &par;
    pbvr_particles single;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &single, &one), PBVR_OK);
    printf("%-10s parallel, level 2: %zu particles (%.1f without sizing: x %.3f)\n", name,
      single.count, plain.estimate, one.estimate / plain.estimate);
    CHECK_MSG(one.estimate == ldexp(plain.estimate, 2), "%s: the estimate is not 4 times", name);
    CHECK(single.pass_offsets[R] == single.count);
    pbvr_particles_free(&single);
    /* Coarsened by 2 levels: level 0, the estimate without sizing. */
    pbvr_sizing coarse = par;
    pbvr_sizing_coarsen(&coarse, 2);
    CHECK_INT(coarse.level_min, 0);
    CHECK_INT(pbvr_sizing_level(&coarse, l, anywhere), 0);
    p.sizing = &coarse;
    pbvr_stats sc;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sc), PBVR_OK);
    CHECK_MSG(sc.estimate == plain.estimate, "%s: coarsened to level 0, not the unsized estimate", name);
    p.sizing = &par;

    /* A perspective camera close to the mesh: several levels. */
    pbvr_sizing per = { { 0.2, 0.1, -3 }, { 0, 0, 1 }, 0.01, 1e-6, -8, 8 };
    int lo = 99, hi = -99;
    int* level = malloc(sizeof(int) * syn.ncells);
    for (size_t c = 0; c < syn.ncells; ++c)
    {
      double m[3];
      centroid(&syn, c, m);
      level[c] = pbvr_sizing_level(&per, l, m);
      lo = level[c] < lo ? level[c] : lo;
      hi = level[c] > hi ? level[c] : hi;
    }
    CHECK(hi - lo >= 2);
    pbvr_sizing fit = per;
    const double box[6] = { -1, -1, -1, 1, 1, 1 };
    pbvr_sizing_fit(&fit, l, box);
    CHECK(fit.level_min <= lo && fit.level_min >= lo - 1 && fit.level_max >= hi &&
      fit.level_max <= hi + 1);
    per.level_min = lo;
    per.level_max = hi;
    p.sizing = &per;
    pbvr_particles all, wide, two;
    pbvr_stats sa;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &all, &sa), PBVR_OK);
    const int K = hi - lo + 1;
    CHECK(all.pass_offsets[K * R] == all.count);
    pbvr_sizing wider = per;
    wider.level_min = lo - 2;
    wider.level_max = hi + 3;
    p.sizing = &wider;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &wide, NULL), PBVR_OK);
    p.threads = 2;
    p.sizing = &per;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &two, NULL), PBVR_OK);
    p.threads = 0;
    CHECK_MSG(same_range(&all, 0, all.count, &two, 0, two.count), "%s: threads change it", name);
    CHECK(wide.count == all.count && wide.pass_offsets[2 * R] == 0 &&
      wide.pass_offsets[(K + 2) * R] == wide.count);
    int64_t* kept = malloc(sizeof(int64_t) * 4 * syn.ncells);
    for (int j = lo; j <= hi; ++j)
    {
      size_t n = 0;
      for (size_t c = 0; c < syn.ncells; ++c)
        if (level[c] == j)
          memcpy(kept + 4 * n++, syn.tets + 4 * c, 4 * sizeof(int64_t));
      pbvr_mesh part = mesh;
      part.ncells = n;
      part.tets = kept;
      pbvr_particles alone;
      CHECK_INT(pbvr_sample(&part, &table, &p, &alone, NULL), PBVR_OK);
      const size_t a0 = all.pass_offsets[(j - lo) * R], a1 = all.pass_offsets[(j - lo + 1) * R];
      const size_t w0 = wide.pass_offsets[(j - lo + 2) * R], w1 = wide.pass_offsets[(j - lo + 3) * R];
      printf("%-10s level %d: %zu cells, %zu particles\n", name, j, n, a1 - a0);
      CHECK_MSG(alone.count == alone.pass_offsets[(j - lo + 1) * R] - alone.pass_offsets[(j - lo) * R],
        "%s level %d: cells of one level land in another", name, j);
      CHECK_MSG(same_range(&all, a0, a1, &alone, alone.pass_offsets[(j - lo) * R],
                  alone.pass_offsets[(j - lo + 1) * R]),
        "%s level %d: not the particles of its cells alone", name, j);
      CHECK_MSG(same_range(&all, a0, a1, &wide, w0, w1), "%s level %d: the range changes it", name, j);
      pbvr_particles_free(&alone);
    }
    free(kept);

    /* With a view: cells below z = 0 left out, the rest as they were. */
    const double half[4] = { 0, 0, 1, 0 };
    p.view_planes = half;
    p.view_plane_count = 1;
    pbvr_stats sv;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sv), PBVR_OK);
    CHECK(sv.cells_outside_view > syn.ncells / 3 && sv.particles < sa.particles);
    p.view_planes = NULL;
    p.view_plane_count = 0;

    /* Refused. */
    pbvr_sizing bad = per;
    bad.level_max = bad.level_min - 1;
    p.sizing = &bad;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sv), PBVR_ERR_ARGUMENT);
    bad = per;
    bad.level_max = bad.level_min + 64;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sv), PBVR_ERR_ARGUMENT);
    bad = per;
    bad.pixel = 0.0;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sv), PBVR_ERR_ARGUMENT);
    bad = per;
    bad.per_depth = NAN;
    CHECK_INT(pbvr_count(&mesh, &table, &p, &sv), PBVR_ERR_ARGUMENT);
    pbvr_particles_free(&all);
    pbvr_particles_free(&wide);
    pbvr_particles_free(&two);
    free(level);
  }
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
