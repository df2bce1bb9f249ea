/* Passes drawn for a part of the picture (pbvr_params.region, pbvr_view.h),
 * on a synthetic mesh of 6000 cells over [-1, 1]^3 seen through the
 * identity (clip = model coordinates) on a 64 x 64 picture in tiles of 8:
 *
 * - pbvr_region_points_elsewhere: exact cases (a point in an open tile, a
 *   point whose widened pixel reaches one, one that does not, a point
 *   behind the eye's plane, which is never elsewhere) and a box;
 * - a run of passes 4 .. 7 with the region, reading each cell's n written
 *   by a run of passes 0 .. 3, holds, pass by pass and in order, a part of
 *   the particles of the same run without it, the same bytes, and every
 *   one of them whose pixel widened by half its side and a pixel meets an
 *   open tile: the cells it skips (stats.cells_elsewhere, > 0) could not
 *   reach the open tiles; it holds fewer particles (the check can fail);
 * - with the mesh's index (chunks skipped by their boxes) the same
 *   particles, byte for byte;
 * - a run that writes each cell's n (cell_n without cell_n_known) ignores
 *   the region: the particles of the run without it; a run without cell_n
 *   (integrating every cell) skips the same cells: the region's particles.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_mesh.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { W = 64, H = 64, TILE = 8, TILES = 8 };
static const float SIDE = 2.0f; /* the particles' side in pixels (w_clip = 1) */

/* 1 when the pixel rectangle around particle i (half its side and a pixel)
 * meets an open tile: the reference, apart from pbvr_view.c. */
static int reaches_open(const float* xyz, const unsigned char* open)
{
  const double px = (xyz[0] + 1.0) * 0.5 * W, py = (xyz[1] + 1.0) * 0.5 * H;
  const double reach = 0.5 * SIDE + 1.0;
  for (int ty = 0; ty < TILES; ++ty)
    for (int tx = 0; tx < TILES; ++tx)
      if (open[ty * TILES + tx] && px + reach >= tx * TILE && px - reach < (tx + 1) * TILE &&
        py + reach >= ty * TILE && py - reach < (ty + 1) * TILE)
        return 1;
  return 0;
}

static int same_particle(const pbvr_particles* a, size_t i, const pbvr_particles* b, size_t j)
{
  return memcmp(a->xyz + 3 * i, b->xyz + 3 * j, sizeof(float) * 3) == 0 &&
    a->scalar[i] == b->scalar[j] && a->pass[i] == b->pass[j];
}

/* part's passes against whole's: in order, a part of them holding every
 * particle that reaches an open tile. */
static void check_part(const pbvr_particles* part, const pbvr_particles* whole, int R,
  const unsigned char* open)
{
  int ordered = 1, complete = 1;
  for (int r = 0; r < R; ++r)
  {
    size_t i = part->pass_offsets[r];
    for (size_t j = whole->pass_offsets[r]; j < whole->pass_offsets[r + 1]; ++j)
    {
      if (i < part->pass_offsets[r + 1] && same_particle(part, i, whole, j))
        ++i;
      else if (reaches_open(whole->xyz + 3 * j, open))
        complete = 0;
    }
    ordered &= i == part->pass_offsets[r + 1];
  }
  CHECK_MSG(ordered, "the region's particles are those of the whole run, in order");
  CHECK_MSG(complete, "every particle that reaches an open tile is drawn");
}

static void check_points(pbvr_screen_region* region)
{
  /* Tile (5, 2) open: pixels x in [40, 48), y in [16, 24). */
  const double inside[1][3] = { { 44.0 / 32 - 1, 20.0 / 32 - 1, 0 } };
  const double near[1][3] = { { 38.5 / 32 - 1, 20.0 / 32 - 1, 0 } }; /* 1.5 pixels left of it */
  const double far[1][3] = { { 36.0 / 32 - 1, 20.0 / 32 - 1, 0 } };  /* 4 pixels left */
  CHECK_INT(pbvr_region_points_elsewhere(region, inside, 1), 0);
  CHECK_INT(pbvr_region_points_elsewhere(region, near, 1), 0);
  CHECK_INT(pbvr_region_points_elsewhere(region, far, 1), 1);
  const double box_far[6] = { -1.0, -1.0, -1.0, 30.0 / 32 - 1, 30.0 / 32 - 1, 1.0 };
  const double box_over[6] = { -1.0, -1.0, -1.0, 1.0, 1.0, 1.0 };
  CHECK_INT(pbvr_region_box_elsewhere(region, box_far), 1);
  CHECK_INT(pbvr_region_box_elsewhere(region, box_over), 0);
  region->mcdc[15] = 0.0; /* w = 0: at the eye's plane */
  CHECK_INT(pbvr_region_points_elsewhere(region, far, 1), 0);
  region->mcdc[15] = 1.0;
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 10, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh mesh = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars,
    PBVR_FLOAT32, syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  pbvr_mesh_index index;
  CHECK_INT(pbvr_mesh_index_build(&index, &mesh, 0), PBVR_OK);
  pbvr_mesh indexed = mesh;
  indexed.index = &index;
  const double x[] = { 0.0, 0.27, 0.3, 0.33, 0.6, 1.0 };
  const double a[] = { 0.0, 0.0, 0.8, 0.0, 0.0, 0.3 };
  pbvr_density_table table;
  CHECK_INT(pbvr_density_build(&table, x, a, 6, 0.0, 1.0, 1.0, 0.01, 64), PBVR_OK);

  unsigned char open[TILES * TILES] = { 0 };
  open[2 * TILES + 5] = 1;
  pbvr_screen_region region;
  memset(&region, 0, sizeof region);
  for (int k = 0; k < 4; ++k)
    region.mcdc[5 * k] = 1.0;
  region.width = W;
  region.height = H;
  region.tile = TILE;
  region.open_tiles = open;
  region.side_at_unit_w = SIDE;
  check_points(&region);
  /* A part of the picture: a block of tiles and a lone one. */
  for (int ty = 3; ty < 5; ++ty)
    for (int tx = 1; tx < 4; ++tx)
      open[ty * TILES + tx] = 1;

  pbvr_params p;
  pbvr_params_default(&p);
  p.seed = 5;
  p.threads = 2;
  float* n = malloc(sizeof(float) * mesh.ncells);
  p.cell_n = n;
  p.repeat_level = 4;
  pbvr_particles first, whole, part, again, ignored;
  pbvr_stats s;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &first, &s), PBVR_OK); /* writes each cell's n */
  p.first_pass = 4;
  p.cell_n_known = 1;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &whole, &s), PBVR_OK);
  CHECK_INT((int)s.cells_elsewhere, 0);
  p.region = &region;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &part, &s), PBVR_OK);
  CHECK(s.cells_elsewhere > 0);
  CHECK(part.count > 0 && part.count < whole.count / 2);
  check_part(&part, &whole, 4, open);
  CHECK_INT(pbvr_sample(&indexed, &table, &p, &again, &s), PBVR_OK);
  CHECK(s.cells_elsewhere > 0);
  CHECK_INT((int)again.count, (int)part.count);
  CHECK(memcmp(again.xyz, part.xyz, sizeof(float) * 3 * part.count) == 0);
  CHECK(memcmp(again.pass_offsets, part.pass_offsets, sizeof(size_t) * 5) == 0);
  p.cell_n_known = 0;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &ignored, &s), PBVR_OK);
  CHECK_INT((int)s.cells_elsewhere, 0);
  CHECK_INT((int)ignored.count, (int)whole.count);
  CHECK(memcmp(ignored.xyz, whole.xyz, sizeof(float) * 3 * whole.count) == 0);
  pbvr_particles_free(&again);
  p.cell_n = NULL;
  CHECK_INT(pbvr_sample(&mesh, &table, &p, &again, &s), PBVR_OK);
  CHECK(s.cells_elsewhere > 0);
  CHECK_INT((int)again.count, (int)part.count);
  CHECK(memcmp(again.xyz, part.xyz, sizeof(float) * 3 * part.count) == 0);

  pbvr_particles_free(&first);
  pbvr_particles_free(&whole);
  pbvr_particles_free(&part);
  pbvr_particles_free(&again);
  pbvr_particles_free(&ignored);
  free(n);
  pbvr_density_free(&table);
  pbvr_mesh_index_free(&index);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
