/* Independent passes (pbvr_sampler.h): a run of passes a .. a + R - 1
 * (first_pass = a) holds, byte for byte, those passes of one run of
 * 0 .. a + R - 1, for every method but the paper's layered mode, with
 * sizing too (each level's passes), on a synthetic mesh of 6000 cells:
 *
 * - the particles of each pass (xyz, scalar, normal; pass numbered from
 *   first_pass) and the pass offsets agree;
 * - the estimate of the run of R passes is R / (a + R) of the long one's;
 * - a run that reads each cell's n (cell_n_known) written by an earlier
 *   run of other passes holds the same particles as a run that integrates
 *   the cells; cell_n is refused with sizing and by LAYERED_PAPER, and
 *   cell_n_known without cell_n;
 * - LAYERED_PAPER refuses first_pass > 0 (its passes share one set);
 * - pass r of one seed differs from pass r of another (the check can fail).
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Pass r of `part` (its level k of K, R passes a level) against pass
 * r + shift of level k of `whole` (Rw passes a level). */
static int same_pass(const pbvr_particles* part, int R, int r, const pbvr_particles* whole, int Rw,
  int shift, int k)
{
  const size_t a0 = part->pass_offsets[(size_t)k * R + r];
  const size_t a1 = part->pass_offsets[(size_t)k * R + r + 1];
  const size_t b0 = whole->pass_offsets[(size_t)k * Rw + r + shift];
  const size_t b1 = whole->pass_offsets[(size_t)k * Rw + r + shift + 1];
  if (a1 - a0 != b1 - b0)
    return 0;
  const size_t n = a1 - a0;
  for (size_t i = 0; i < n; ++i)
    if (part->pass[a0 + i] + shift != whole->pass[b0 + i])
      return 0;
  return memcmp(part->xyz + 3 * a0, whole->xyz + 3 * b0, sizeof(float) * 3 * n) == 0 &&
    memcmp(part->scalar + a0, whole->scalar + b0, sizeof(float) * n) == 0 &&
    memcmp(part->normal + 3 * a0, whole->normal + 3 * b0, sizeof(float) * 3 * n) == 0;
}

static void check_range(const pbvr_mesh* mesh, const pbvr_density_table* table, pbvr_params p,
  int first, int R, int K)
{
  pbvr_particles whole, part;
  pbvr_stats sw, sp;
  p.first_pass = 0;
  p.repeat_level = first + R;
  CHECK_INT(pbvr_sample(mesh, table, &p, &whole, &sw), PBVR_OK);
  p.first_pass = first;
  p.repeat_level = R;
  CHECK_INT(pbvr_sample(mesh, table, &p, &part, &sp), PBVR_OK);
  CHECK(part.count > 1000);
  int same = 1;
  for (int k = 0; k < K; ++k)
    for (int r = 0; r < R; ++r)
      same &= same_pass(&part, R, r, &whole, first + R, first, k);
  CHECK_MSG(same, "%s: passes %d .. %d alone differ from the same passes of 0 .. %d",
    pbvr_method_name(p.method), first, first + R - 1, first + R - 1);
  CHECK_REL(sp.estimate, sw.estimate * R / (first + R), 1e-12);
  pbvr_particles_free(&whole);
  pbvr_particles_free(&part);
}

/* Passes first .. first + R - 1 from the n that a run of passes 0 .. 2
 * wrote, against the same passes integrated. */
static void check_known_n(const pbvr_mesh* mesh, const pbvr_density_table* table, pbvr_params p,
  int first, int R)
{
  float* n = malloc(sizeof(float) * mesh->ncells);
  uint32_t* n_in = malloc(sizeof(uint32_t) * mesh->ncells);
  pbvr_particles kept, integrated, known;
  p.repeat_level = 3;
  p.cell_n = n;
  p.cell_n_in = n_in;
  CHECK_INT(pbvr_sample(mesh, table, &p, &kept, NULL), PBVR_OK);
  p.first_pass = first;
  p.repeat_level = R;
  p.cell_n_known = 1;
  CHECK_INT(pbvr_sample(mesh, table, &p, &known, NULL), PBVR_OK);
  p.cell_n = NULL;
  p.cell_n_in = NULL;
  p.cell_n_known = 0;
  CHECK_INT(pbvr_sample(mesh, table, &p, &integrated, NULL), PBVR_OK);
  int same = known.count == integrated.count && known.count > 1000;
  for (int r = 0; r < R && same; ++r)
    same &= same_pass(&known, R, r, &integrated, R, 0, 0);
  CHECK_MSG(same, "%s: passes %d .. %d from the kept n differ from the integrated ones",
    pbvr_method_name(p.method), first, first + R - 1);
  pbvr_particles_free(&kept);
  pbvr_particles_free(&known);
  pbvr_particles_free(&integrated);
  free(n);
  free(n_in);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
    PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);
  pbvr_pregen pre;
  CHECK_INT(pbvr_pregen_make(&pre, &table, 20000, 3), PBVR_OK);
  for (int m = 0; m < PBVR_METHOD_COUNT; ++m)
  {
    pbvr_params p;
    pbvr_params_default(&p);
    p.method = (pbvr_method)m;
    p.pregen = &pre;
    p.seed = 77;
    p.compute_normals = 1;
    p.samples = 16;
    p.threads = 2;
    if (m == PBVR_LAYERED_PAPER)
    {
      pbvr_particles o;
      p.first_pass = 1;
      CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, NULL), PBVR_ERR_ARGUMENT);
      float n[1];
      p.first_pass = 0;
      p.cell_n = n;
      CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, NULL), PBVR_ERR_ARGUMENT);
      p.method = PBVR_EXACT; /* n said known with nowhere to read it from */
      p.cell_n = NULL;
      p.cell_n_known = 1;
      CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, NULL), PBVR_ERR_ARGUMENT);
      continue;
    }
    check_range(&mesh, &table, p, 0, 3, 1);
    check_range(&mesh, &table, p, 5, 3, 1);
    check_range(&mesh, &table, p, 1, 1, 1);
    check_known_n(&mesh, &table, p, 7, 4);
    /* Sizing: K = 3 levels, each of R passes. */
    pbvr_sizing z = { { 0.5, 0.5, -1.0 }, { 0, 0, 1 }, 0.004, 0.004, 0, 0 };
    pbvr_sizing_fit(&z, table.particle_side, (const double[6]){ 0, 0, 0, 1, 1, 1 });
    CHECK(z.level_max > z.level_min);
    p.sizing = &z;
    check_range(&mesh, &table, p, 4, 2, z.level_max - z.level_min + 1);
    float n1[1];
    pbvr_particles o;
    p.cell_n = n1; /* n is per level with sizing: refused */
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o, NULL), PBVR_ERR_ARGUMENT);
    p.cell_n = NULL;
    p.sizing = NULL;
    /* Another seed: another pass 0. */
    pbvr_particles o1, o2;
    p.repeat_level = 1;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o1, NULL), PBVR_OK);
    p.seed = 78;
    CHECK_INT(pbvr_sample(&mesh, &table, &p, &o2, NULL), PBVR_OK);
    CHECK(o1.count != o2.count || memcmp(o1.xyz, o2.xyz, sizeof(float) * 3 * o1.count) != 0);
    pbvr_particles_free(&o1);
    pbvr_particles_free(&o2);
    printf("%-14s: pass ranges agree\n", pbvr_method_name(p.method));
  }
  pbvr_pregen_free(&pre);
  pbvr_density_free(&table);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
