/* Determinism of the cell loop (pbvr_sampler.h), for every method, on a
 * synthetic mesh of 6000 cells (three blocks of 2048):
 *
 * - threads = 1 and threads = 2 give byte-identical particles (xyz,
 *   scalar, pass, normal) and identical stats (estimate ==, counts);
 * - a permutation of the cells, with keys from the points (cell_keys NULL)
 *   or with the caller's keys permuted alongside, gives each cell the same
 *   particles (its slice, compared byte for byte);
 * - another seed gives other particles (the comparison can fail);
 * - keys from points do not depend on the order of the points in the cell.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_test_mesh.h"

#include <math.h>
#include <string.h>

static int same_particles(const pbvr_particles* a, const pbvr_particles* b)
{
  if (a->count != b->count)
    return 0;
  size_t n = a->count;
  return memcmp(a->xyz, b->xyz, sizeof(float) * 3 * n) == 0 &&
    memcmp(a->scalar, b->scalar, sizeof(float) * n) == 0 &&
    memcmp(a->pass, b->pass, sizeof(uint16_t) * n) == 0 &&
    (a->normal == NULL) == (b->normal == NULL) &&
    (a->normal == NULL || memcmp(a->normal, b->normal, sizeof(float) * 3 * n) == 0);
}

/* Cell c's slice of a and cell d's slice of b hold the same bytes. */
static int same_slice(const pbvr_particles* a, size_t ia, const pbvr_particles* b, size_t ib,
  size_t n)
{
  return memcmp(a->xyz + 3 * ia, b->xyz + 3 * ib, sizeof(float) * 3 * n) == 0 &&
    memcmp(a->scalar + ia, b->scalar + ib, sizeof(float) * n) == 0 &&
    memcmp(a->pass + ia, b->pass + ib, sizeof(uint16_t) * n) == 0 &&
    memcmp(a->normal + 3 * ia, b->normal + 3 * ib, sizeof(float) * 3 * n) == 0;
}

/* The pass-ordered output `a` is the cell-ordered output `c` sorted by pass,
 * stably (within a pass: cell order, then draw order), and its pass offsets
 * bound each pass's slice. */
static int pass_order_of(const pbvr_particles* a, const pbvr_particles* c, int R)
{
  if (a->count != c->count || !a->pass_offsets || a->pass_offsets[0] != 0 ||
    a->pass_offsets[R] != a->count)
    return 0;
  size_t* next = malloc(sizeof(size_t) * (size_t)R);
  int same = 1;
  for (int r = 0; r < R; ++r)
    next[r] = a->pass_offsets[r];
  for (size_t i = 0; i < c->count && same; ++i)
  {
    size_t j = next[c->pass[i]]++;
    same = j < a->pass_offsets[c->pass[i] + 1] && same_slice(a, j, c, i, 1);
  }
  free(next);
  return same;
}

/* pbvr_cell_key_from_points: the same for the four points in any order,
 * alike for -0 and +0, different for different cells. */
static void test_keys(void)
{
  test_rng r = { 4 };
  uint64_t prev = 0;
  for (int n = 0; n < 100; ++n)
  {
    double v[4][3];
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        v[i][c] = test_range(&r, -1.0, 1.0);
    uint64_t key = pbvr_cell_key_from_points(v);
    CHECK(key != prev);
    prev = key;
    int perm[24][4];
    CHECK_INT(test_permutations4(perm), 24);
    for (int k = 0; k < 24; ++k)
    {
      double w[4][3];
      for (int i = 0; i < 4; ++i)
        memcpy(w[i], v[perm[k][i]], sizeof(w[i]));
      CHECK(pbvr_cell_key_from_points(w) == key);
    }
    v[2][1] = nextafter(v[2][1], 2.0); /* one ulp elsewhere: another cell */
    CHECK(pbvr_cell_key_from_points(v) != key);
  }
  double z[4][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 } };
  double m[4][3] = { { -0.0, 0, -0.0 }, { 1, -0.0, 0 }, { 0, 1, 0 }, { -0.0, 0, 1 } };
  CHECK(pbvr_cell_key_from_points(z) == pbvr_cell_key_from_points(m));
}

int main(void)
{
  test_keys();
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  const size_t nc = syn.ncells;
  CHECK(nc > 2 * 2048);
  pbvr_mesh mesh = { syn.npoints, nc, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);

  /* A permutation of the cells (Fisher-Yates, the tests' own generator),
   * the permuted connectivity and caller's keys (global ids). */
  size_t* perm = malloc(sizeof(size_t) * nc); /* new cell j is old cell perm[j] */
  for (size_t c = 0; c < nc; ++c)
    perm[c] = c;
  test_rng r = { 31337 };
  for (size_t c = nc - 1; c > 0; --c)
  {
    size_t j = (size_t)(test_uniform(&r) * (double)(c + 1));
    size_t t = perm[c];
    perm[c] = perm[j];
    perm[j] = t;
  }
  int64_t* tets2 = malloc(sizeof(int64_t) * 4 * nc);
  uint64_t* keys = malloc(sizeof(uint64_t) * nc);
  uint64_t* keys2 = malloc(sizeof(uint64_t) * nc);
  for (size_t c = 0; c < nc; ++c)
  {
    memcpy(tets2 + 4 * c, syn.tets + 4 * perm[c], sizeof(int64_t) * 4);
    keys[c] = 1000003u * (uint64_t)c + 17u;
  }
  for (size_t c = 0; c < nc; ++c)
    keys2[c] = keys[perm[c]];
  pbvr_mesh permuted = mesh;
  permuted.tets = tets2;

  size_t* counts = malloc(sizeof(size_t) * nc);
  size_t* offsets = malloc(sizeof(size_t) * (nc + 1));
  size_t* counts2 = malloc(sizeof(size_t) * nc);
  size_t* offsets2 = malloc(sizeof(size_t) * (nc + 1));

  for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = (pbvr_method)m;
    p.pregen = &pre;
    p.repeat_level = 3;
    p.seed = 4242;
    p.compute_normals = 1;
    p.samples = 16;
    pbvr_particles o1, o2, o3;
    pbvr_stats s1, s2, s3;
    p.threads = 1;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o1, &s1), PBVR_OK);
    p.threads = 2;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o2, &s2), PBVR_OK);
    printf("%-10s: %zu particles, estimate %.3f\n", pbvr_method_name(p.method), o1.count,
      s1.estimate);
    CHECK(o1.count > 10000);
    CHECK_MSG(same_particles(&o1, &o2), "%s: threads 1 and 2 differ", pbvr_method_name(p.method));
    CHECK_DBL(s1.estimate, s2.estimate);
    CHECK_INT(s1.particles, s2.particles);
    CHECK_INT(s1.cells_flat, s2.cells_flat);
    CHECK_INT(s1.cells_delta, s2.cells_delta);
    CHECK_INT(s1.cells_shortage, s2.cells_shortage);
    CHECK_INT(s1.rejection_fallbacks, s2.rejection_fallbacks);
    /* The default thread count too. */
    p.threads = 0;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o3, &s3), PBVR_OK);
    CHECK_MSG(same_particles(&o1, &o3), "%s: threads 1 and default differ",
      pbvr_method_name(p.method));
    CHECK_DBL(s1.estimate, s3.estimate);
    pbvr_particles_free(&o3);
    /* Another seed: other particles. */
    p.seed = 4243;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o3, &s3), PBVR_OK);
    CHECK(!same_particles(&o1, &o3));
    pbvr_particles_free(&o3);
    p.seed = 4242;

    /* Pass order (the default) is cell order sorted by pass. */
    p.order = PBVR_ORDER_CELL;
    p.threads = 2;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o3, &s3), PBVR_OK);
    CHECK(o3.pass_offsets == NULL);
    CHECK_MSG(pass_order_of(&o1, &o3, p.repeat_level), "%s: pass order is not cell order sorted by pass",
      pbvr_method_name(p.method));
    pbvr_particles_free(&o1);
    o1 = o3; /* the permutations below compare cells' slices */

    /* Cell order: keys from the points. */
    p.threads = 1;
    CHECK_INT(test_cell_counts(&mesh, &table, &p, counts, NULL), PBVR_OK);
    test_offsets(counts, nc, offsets);
    CHECK_INT(offsets[nc], o1.count);
    for (size_t c = 0; c < nc; ++c)
      counts2[c] = counts[perm[c]];
    test_offsets(counts2, nc, offsets2);
    p.threads = 2;
    CHECK_INT(pbvr_sample(&permuted, &table, &p, &o3, &s3), PBVR_OK);
    CHECK_INT(o3.count, o1.count);
    CHECK_REL(s3.estimate, s1.estimate, 1e-12); /* summed in another order */
    size_t differ = 0;
    for (size_t c = 0; c < nc && o3.count == o1.count; ++c)
      differ += !same_slice(&o3, offsets2[c], &o1, offsets[perm[c]], counts2[c]);
    CHECK_MSG(differ == 0, "%s: %zu cells differ after permuting (keys from points)",
      pbvr_method_name(p.method), differ);
    pbvr_particles_free(&o3);

    /* Cell order: the caller's keys, permuted with the cells. */
    pbvr_mesh keyed = mesh, keyed2 = permuted;
    keyed.cell_keys = keys;
    keyed2.cell_keys = keys2;
    pbvr_particles k1, k2;
    pbvr_stats ks1, ks2;
    CHECK_INT(pbvr_sample(&keyed, &table, &p, &k1, &ks1), PBVR_OK);
    CHECK_INT(pbvr_sample(&keyed2, &table, &p, &k2, &ks2), PBVR_OK);
    CHECK(!same_particles(&k1, &o1)); /* the keys matter */
    p.threads = 1;
    CHECK_INT(test_cell_counts(&keyed, &table, &p, counts, NULL), PBVR_OK);
    test_offsets(counts, nc, offsets);
    CHECK_INT(offsets[nc], k1.count);
    for (size_t c = 0; c < nc; ++c)
      counts2[c] = counts[perm[c]];
    test_offsets(counts2, nc, offsets2);
    CHECK_INT(k2.count, k1.count);
    differ = 0;
    for (size_t c = 0; c < nc && k2.count == k1.count; ++c)
      differ += !same_slice(&k2, offsets2[c], &k1, offsets[perm[c]], counts2[c]);
    CHECK_MSG(differ == 0, "%s: %zu cells differ after permuting (caller's keys)",
      pbvr_method_name(p.method), differ);
    pbvr_particles_free(&k1);
    pbvr_particles_free(&k2);

    pbvr_particles_free(&o1);
    pbvr_particles_free(&o2);
  }
  free(perm);
  free(tets2);
  free(keys);
  free(keys2);
  free(counts);
  free(offsets);
  free(counts2);
  free(offsets2);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
