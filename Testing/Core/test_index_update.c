/* The index's value ranges recomputed for new scalars on the same points
 * and tets (pbvr_mesh_index_update_ranges, a new time step of a static
 * mesh), on a synthetic mesh of 7,986 tets (n = 11: 124 whole chunks and
 * one of 50 cells):
 *
 * - built on Marschner-Lobb values then updated to the distance field
 *   (float32), and to float64 values that floats do not represent, with
 *   NaNs among them: the point keys, cell ranges, chunk ranges and chunk
 *   boxes are byte-identical to those of a full build on the new values,
 *   for 1, 3 and the default thread count;
 * - the particles and statistics of EXACT and LAYERED with the updated
 *   index are those with a fresh one, bit for bit (a TF that culls most
 *   cells: the ranges are read);
 * - refused: counts that are not the index's, an empty index (both
 *   PBVR_ERR_ARGUMENT, the index unchanged), a point id out of range
 *   (PBVR_ERR_MESH, the index emptied).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static size_t chunks(const pbvr_mesh_index* ix)
{
  return (ix->ncells + PBVR_CHUNK - 1) / PBVR_CHUNK;
}

static int same_index(const pbvr_mesh_index* a, const pbvr_mesh_index* b)
{
  return a->npoints == b->npoints && a->ncells == b->ncells &&
    memcmp(a->point_keys, b->point_keys, sizeof(uint64_t) * a->npoints) == 0 &&
    memcmp(a->cell_range, b->cell_range, sizeof(float) * 2 * a->ncells) == 0 &&
    memcmp(a->chunk_range, b->chunk_range, sizeof(float) * 2 * chunks(a)) == 0 &&
    memcmp(a->chunk_box, b->chunk_box, sizeof(double) * 6 * chunks(a)) == 0;
}

/* The index of `before`, updated to `after`'s values, against a build on `after`. */
static void check_update(const pbvr_mesh* before, const pbvr_mesh* after, const char* what)
{
  const int counts[] = { 1, 3, 0 };
  pbvr_mesh_index full;
  CHECK_INT(pbvr_mesh_index_build(&full, after, 1), PBVR_OK);
  for (int k = 0; k < 3; ++k)
  {
    pbvr_mesh_index ix;
    CHECK_INT(pbvr_mesh_index_build(&ix, before, 2), PBVR_OK);
    CHECK_MSG(!same_index(&ix, &full), "%s: the values must change the ranges", what);
    CHECK_INT(pbvr_mesh_index_update_ranges(&ix, after, counts[k]), PBVR_OK);
    CHECK_MSG(same_index(&ix, &full), "%s, %d threads: updated != built", what, counts[k]);
    pbvr_mesh_index_free(&ix);
  }
  pbvr_mesh_index_free(&full);
}

static void sample(const pbvr_mesh* m, const pbvr_density_table* t, const pbvr_pregen* pre,
  pbvr_method method, pbvr_particles* out, pbvr_stats* st)
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = method;
  p.repeat_level = 4;
  p.seed = 3;
  p.pregen = pre;
  p.threads = 2;
  CHECK_INT(pbvr_sample(m, t, &p, out, st), PBVR_OK);
}

/* EXACT and LAYERED on `after` with its index updated and with a fresh one. */
static void check_particles(const pbvr_mesh* before, const pbvr_mesh* after)
{
  const double s[] = { 0.0, 0.55, 0.6, 0.65, 2.0 };
  const double a[] = { 0.0, 0.0, 0.5, 0.0, 0.0 };
  pbvr_density_table t;
  CHECK_INT(pbvr_density_build(&t, s, a, 5, 0.0, 2.0, 1.0, 0.02, 256), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make_covering(&pre, &t, 0.0, 2.0, 20000, 5), PBVR_OK);
  pbvr_mesh_index updated, fresh;
  CHECK_INT(pbvr_mesh_index_build(&updated, before, 1), PBVR_OK);
  CHECK_INT(pbvr_mesh_index_update_ranges(&updated, after, 1), PBVR_OK);
  CHECK_INT(pbvr_mesh_index_build(&fresh, after, 1), PBVR_OK);
  pbvr_mesh mu = *after, mf = *after;
  mu.index = &updated;
  mf.index = &fresh;
  const pbvr_method methods[] = { PBVR_EXACT, PBVR_LAYERED };
  for (int k = 0; k < 2; ++k)
  {
    pbvr_particles pu, pf;
    pbvr_stats su, sf;
    sample(&mu, &t, &pre, methods[k], &pu, &su);
    sample(&mf, &t, &pre, methods[k], &pf, &sf);
    CHECK(pf.count > 100);
    CHECK(sf.cells_culled > after->ncells / 2);
    CHECK_MSG(pu.count == pf.count && memcmp(pu.xyz, pf.xyz, sizeof(float) * 3 * pf.count) == 0 &&
        memcmp(pu.scalar, pf.scalar, sizeof(float) * pf.count) == 0 &&
        su.cells_culled == sf.cells_culled && su.estimate == sf.estimate,
      "%s: the particles with the updated index differ", pbvr_method_name(methods[k]));
    printf("%s: %zu particles (expected %.1f), %zu cells culled, alike with either index\n",
      pbvr_method_name(methods[k]), pf.count, sf.estimate, (size_t)sf.cells_culled);
    pbvr_particles_free(&pu);
    pbvr_particles_free(&pf);
  }
  pbvr_mesh_index_free(&updated);
  pbvr_mesh_index_free(&fresh);
  pbvr_pregen_free(&pre);
  pbvr_density_free(&t);
}

static void check_refusals(const pbvr_mesh* m, int64_t* tets)
{
  pbvr_mesh_index ix, copy;
  CHECK_INT(pbvr_mesh_index_build(&ix, m, 1), PBVR_OK);
  CHECK_INT(pbvr_mesh_index_build(&copy, m, 1), PBVR_OK);
  pbvr_mesh fewer = *m;
  fewer.ncells -= 1;
  CHECK_INT(pbvr_mesh_index_update_ranges(&ix, &fewer, 1), PBVR_ERR_ARGUMENT);
  fewer = *m;
  fewer.npoints -= 1;
  CHECK_INT(pbvr_mesh_index_update_ranges(&ix, &fewer, 1), PBVR_ERR_ARGUMENT);
  CHECK(same_index(&ix, &copy));
  const int64_t kept = tets[4 * 100 + 2];
  tets[4 * 100 + 2] = (int64_t)m->npoints;
  CHECK_INT(pbvr_mesh_index_update_ranges(&ix, m, 2), PBVR_ERR_MESH);
  CHECK(ix.cell_range == NULL && ix.point_keys == NULL);
  tets[4 * 100 + 2] = kept;
  CHECK_INT(pbvr_mesh_index_update_ranges(&ix, m, 1), PBVR_ERR_ARGUMENT); /* emptied */
  pbvr_mesh_index_free(&copy);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 11, PBVR_FIELD_MARSCHNER_LOBB), 0);
  CHECK(syn.ncells % PBVR_CHUNK != 0);
  const pbvr_mesh before = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
    PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  float* distance = malloc(sizeof(float) * syn.npoints);
  double* wide = malloc(sizeof(double) * syn.npoints);
  for (size_t i = 0; i < syn.npoints; ++i)
  {
    const float* x = syn.points + 3 * i;
    distance[i] = (float)pbvr_synthetic_field(PBVR_FIELD_DISTANCE, x[0], x[1], x[2]);
    wide[i] = i % 97 == 5 ? NAN : 0.1 * (double)(i % 23) + 1e-9 * (double)i;
  }
  pbvr_mesh after = before;
  after.scalars = distance;
  check_update(&before, &after, "distance, float32");
  check_particles(&before, &after);
  pbvr_mesh after64 = before;
  after64.scalars = wide;
  after64.scalars_type = PBVR_FLOAT64;
  check_update(&before, &after64, "float64 with NaNs");
  check_update(&after64, &after, "from float64 to float32");
  check_refusals(&after, syn.tets);
  free(distance);
  free(wide);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
