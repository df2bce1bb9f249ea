/* Cells outside the transfer function's support are culled (pbvr_sampler.h,
 * pbvr_density_support), on a synthetic Marschner-Lobb mesh of 24,576 cells:
 *
 * - a spike non-zero on (0.49, 0.51): stats.cells_culled equals the number
 *   of cells whose four values all lie at or beyond those points, counted
 *   here from the raw values, and is most of the mesh;
 * - for every method, the particles are byte-identical to those of a mesh
 *   made of the other cells alone (keys from points), so culling drops
 *   nothing and changes nothing;
 * - with the mesh's index (per-point keys, per-cell and per-chunk float
 *   ranges) the particles and statistics are the same, bit for bit; the
 *   index holds the keys and the ranges of the raw values;
 * - a TF non-zero at 0 (support (-inf, 0.3)) culls only cells at or above
 *   0.3; a TF non-zero everywhere culls nothing.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Cells of the mesh whose values all lie at or below lo or at or above hi. */
static size_t outside(const pbvr_synthetic* syn, double lo, double hi, int64_t* kept, size_t* nkept)
{
  size_t n = 0;
  *nkept = 0;
  for (size_t c = 0; c < syn->ncells; ++c)
  {
    double mn = INFINITY, mx = -INFINITY;
    for (int i = 0; i < 4; ++i)
    {
      double s = syn->scalars[syn->tets[4 * c + (size_t)i]];
      mn = s < mn ? s : mn;
      mx = s > mx ? s : mx;
    }
    if (mx <= lo || mn >= hi)
      ++n;
    else if (kept)
      memcpy(kept + 4 * (*nkept)++, syn->tets + 4 * c, 4 * sizeof(int64_t));
  }
  return n;
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 16, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL };

  /* The spike. */
  const double x[] = { 0.0, 0.49, 0.5, 0.51, 1.0 };
  const double a[] = { 0.0, 0.0, 0.9, 0.0, 0.0 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 5, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  double lo, hi;
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK_DBL(lo, 0.49);
  CHECK_DBL(hi, 0.51);
  int64_t* kept = malloc(sizeof(int64_t) * 4 * syn.ncells);
  size_t nkept;
  size_t want = outside(&syn, 0.49, 0.51, kept, &nkept);
  printf("spike on (0.49, 0.51): %zu of %zu cells outside, %zu touched\n", want, syn.ncells, nkept);
  CHECK(want > syn.ncells / 2 && nkept > 0);
  /* The same mesh with its index (pbvr_mesh.h). */
  pbvr_mesh_index index;
  CHECK_INT(pbvr_mesh_index_build(&index, &mesh, 0), PBVR_OK);
  pbvr_mesh indexed = mesh;
  indexed.index = &index;
  for (size_t c = 0; c < syn.ncells; c += 97)
  {
    double v[4][3], S[4];
    pbvr_mesh_cell(&mesh, c, v, S);
    uint64_t h[4];
    float lo4 = INFINITY, hi4 = -INFINITY;
    for (int i = 0; i < 4; ++i)
    {
      h[i] = index.point_keys[syn.tets[4 * c + (size_t)i]];
      lo4 = (float)S[i] < lo4 ? (float)S[i] : lo4;
      hi4 = (float)S[i] > hi4 ? (float)S[i] : hi4;
    }
    CHECK(pbvr_cell_key(h) == pbvr_cell_key_from_points(v));
    CHECK(index.cell_range[2 * c] == lo4 && index.cell_range[2 * c + 1] == hi4);
    CHECK(index.chunk_range[2 * (c / PBVR_CHUNK)] <= lo4 && index.chunk_range[2 * (c / PBVR_CHUNK) + 1] >= hi4);
  }
  pbvr_mesh touched = mesh;
  touched.ncells = nkept;
  touched.tets = kept;
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);
  for (int m = PBVR_EXACT; m <= PBVR_MONTECARLO; ++m)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = (pbvr_method)m;
    p.repeat_level = 8;
    p.pregen = &pre;
    p.samples = 16;
    pbvr_particles all, part, fast;
    pbvr_stats sa, sp, sf;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &all, &sa), PBVR_OK);
    CHECK_INT(pbvr_sample(&touched, &table, &p, &part, &sp), PBVR_OK);
    CHECK_INT(pbvr_sample(&indexed, &table, &p, &fast, &sf), PBVR_OK);
    CHECK_MSG(fast.count == all.count && sf.cells_culled == sa.cells_culled &&
        sf.cells_flat == sa.cells_flat && sf.estimate == sa.estimate &&
        memcmp(all.xyz, fast.xyz, sizeof(float) * 3 * all.count) == 0 &&
        memcmp(all.pass, fast.pass, sizeof(uint16_t) * all.count) == 0,
      "%s: the index changes the particles or the statistics", pbvr_method_name(p.method));
    pbvr_particles_free(&fast);
    printf("%-10s %zu particles, %zu cells culled (counting %.4f s; touched cells alone %.4f s)\n",
      pbvr_method_name(p.method), all.count, sa.cells_culled, sa.count_seconds, sp.count_seconds);
    CHECK_INT(sa.cells_culled, want);
    CHECK_INT(sp.cells_culled, 0);
    CHECK(all.count > 0);
    CHECK_MSG(all.count == part.count &&
        memcmp(all.xyz, part.xyz, sizeof(float) * 3 * all.count) == 0 &&
        memcmp(all.scalar, part.scalar, sizeof(float) * all.count) == 0 &&
        memcmp(all.pass, part.pass, sizeof(uint16_t) * all.count) == 0,
      "%s: the whole mesh and its touched cells give different particles",
      pbvr_method_name(p.method));
    pbvr_particles_free(&all);
    pbvr_particles_free(&part);
  }
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);

  /* Non-zero at 0: support (-inf, 0.3). */
  const double x2[] = { 0.0, 0.3, 1.0 };
  const double a2[] = { 0.5, 0.0, 0.0 };
  CHECK_INT(pbvr_density_build(&table, x2, a2, 3, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK(lo == -INFINITY);
  CHECK_DBL(hi, 0.3);
  pbvr_params p;
  pbvr_params_default(&p);
  pbvr_stats st;
  CHECK_INT(pbvr_count(&mesh, &table, &p, &st), PBVR_OK);
  CHECK_INT(st.cells_culled, outside(&syn, -INFINITY, 0.3, NULL, &nkept));
  pbvr_stats si;
  CHECK_INT(pbvr_count(&indexed, &table, &p, &si), PBVR_OK);
  CHECK(si.cells_culled == st.cells_culled && si.particles == st.particles);
  /* An index of another mesh is refused. */
  pbvr_mesh wrong = indexed;
  wrong.ncells = syn.ncells - 1;
  CHECK_INT(pbvr_count(&wrong, &table, &p, &si), PBVR_ERR_ARGUMENT);
  pbvr_density_free(&table);

  /* Non-zero everywhere. */
  const double x3[] = { 0.0, 1.0 };
  const double a3[] = { 0.1, 0.3 };
  CHECK_INT(pbvr_density_build(&table, x3, a3, 2, 0.0, 1.0, 0.05, 0.01, 64), PBVR_OK);
  CHECK_INT(pbvr_density_support(&table, &lo, &hi), 1);
  CHECK(lo == -INFINITY && hi == INFINITY);
  CHECK_INT(pbvr_count(&mesh, &table, &p, &st), PBVR_OK);
  CHECK_INT(st.cells_culled, 0);
  pbvr_density_free(&table);

  free(kept);
  pbvr_mesh_index_free(&index);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
