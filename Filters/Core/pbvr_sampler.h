/* The cell loop: a tetrahedral mesh and a density table -> particles.
 *
 * One pass over the cells, OpenMP over fixed blocks of cells, then a
 * scatter:
 *  1. count and fill: each cell's expected count per pass n (by the chosen
 *     method), and its integer count in each pass r: floor(n) plus one
 *     with probability equal to the fraction, drawn for (cell, r) alone
 *     (the same rounding for every method), tallied per block and pass; a
 *     cell that makes particles makes them in the same visit (its tet and
 *     its method's work done once), staged per block with their pass
 *     (pbvr_staging.h);
 *  2. an exclusive scan of the tallies, pass by pass, gives each (block,
 *     pass) its slice, and each block's staged particles are scattered
 *     into its slices.
 * The output is in pass order (pass_offsets), ready to draw pass by pass;
 * or, with PBVR_ORDER_CELL, in cell order (one slice per cell, no tally).
 * No locks and nothing to merge. Every random draw of a cell comes from
 * streams keyed by (seed, cell key) (pbvr_rng.h), so the particles, and
 * their order, are byte-identical for any thread count, and a cell's
 * particles are the same whatever the position of the cell in the mesh.
 * Sums (the estimate, the exact reference) are added per block and then
 * block by block in order, so they do not depend on the thread count either.
 *
 * Repeat level R: R independent sets of density ρ, one per ensemble pass,
 * passes first_pass .. first_pass + R - 1 of an endless sequence: pass r's
 * particles are drawn from streams of (seed, cell key, r) alone
 * (pbvr_rng.h), so a run of passes a .. b gives byte for byte the
 * particles of those passes in a run of 0 .. b (what the progressive
 * passes of a picture rest on). The layered methods select without
 * replacement within each pass, as the paper does for one set: from a
 * shifted pre-generated set per (cell, pass) (LAYERED). The paper's mode
 * (LAYERED_PAPER) selects from the same set in every pass and keeps the
 * paper's single draw: one set of density R ρ, floor(R n) plus a Bernoulli
 * draw per cell, whose particles each get a uniformly random pass; its
 * passes are those of one R, so its first_pass is 0.
 *
 * Cell keys, and the index that lets a run skip the cells outside the TF's
 * support without reading their points, and whole chunks of cells outside
 * the view: pbvr_mesh.h.
 */
#ifndef PBVR_SAMPLER_H
#define PBVR_SAMPLER_H

#include "pbvr_density.h"
#include "pbvr_layered.h"
#include "pbvr_mesh.h"
#include "pbvr_method.h"
#include "pbvr_sizing.h"

#include <stddef.h>
#include <stdint.h>

typedef enum pbvr_order
{
  PBVR_ORDER_PASS = 0, /* by pass, then by cell: pass_offsets gives each pass */
  PBVR_ORDER_CELL = 1  /* by cell: each cell's particles together (pass_offsets NULL) */
} pbvr_order;

typedef struct pbvr_params
{
  pbvr_method method;       /* pbvr_method.h (default PBVR_EXACT) */
  int repeat_level;          /* R >= 1 */
  int first_pass;            /* the first pass (0 default); first_pass + R <= 65536 */
  uint64_t seed;
  double delta;              /* LAYERED: δ, normalised scalar units */
  const pbvr_pregen* pregen; /* LAYERED, LAYERED_PAPER: the pre-generated particles */
  int samples;               /* MONTECARLO: K points per cell */
  int threads;               /* 0: OpenMP's default */
  int compute_normals;
  /* With compute_normals: NULL (the default), each particle's normal is its
   * cell's, -g/|g|; otherwise 3 floats per point of the mesh, its gradient
   * (pbvr_point_gradients, pbvr_gradient.h), and each particle's normal is
   * -normalize(Σ λ_i G_i) over its cell's vertices, λ its barycentric
   * coordinates (the cell's normal where that sum is zero). */
  const float* point_gradients;
  size_t max_particles;      /* 0: no limit; above it the run fails (PBVR_ERR_TOO_MANY), the blocks
                                after the one that passed it counted alone */
  pbvr_order order;          /* the output's order (default PBVR_ORDER_PASS) */
  /* The view: view_plane_count planes (a, b, c, d), 4 doubles each, in the
   * mesh's coordinates, inside where a x + b y + c z + d >= 0. A cell whose
   * four points all lie outside one of them (< 0) makes no particle and is
   * skipped (stats.cells_outside_view); every other cell makes the
   * particles it makes without planes. NULL (the default): every cell. */
  const double* view_planes;
  int view_plane_count;
  /* NULL (the default), or the part of the picture that this run's passes
   * are drawn for (pbvr_view.h): a cell whose particles cannot touch one of
   * its open tiles is skipped, its n left as it is (stats.cells_elsewhere;
   * a chunk of the index by its box). Every other cell makes the particles
   * it makes without it. Ignored by a run that writes cell_n (cell_n
   * without cell_n_known), which must write every cell's. */
  const struct pbvr_screen_region* region;
  /* NULL (the default): every particle of side l. Otherwise sizing per
   * cell (pbvr_sizing.h); in pass order, the output is by level, then pass:
   * K = level_max - level_min + 1 levels of R passes each. */
  const pbvr_sizing* sizing;
  /* NULL (the default), or room for every cell's n (mesh->ncells floats),
   * with independent passes and without sizing: a run writes each cell's n
   * there as its counting pass rounds it (0 for a cell that makes
   * nothing), or, with cell_n_known, reads it instead of loading and
   * integrating each cell. Runs of further passes (first_pass) on the same
   * mesh, table and view planes then count in time proportional to the
   * cells and passes, not to the integrals; the particles are the same
   * (such a run tallies no flat, zero-volume or invalid cells);
   * cell_n_known without cell_n is an argument error. */
  float* cell_n;
  uint32_t* cell_n_in; /* with cell_n, LAYERED: room for each cell's N_in, kept alike */
  int cell_n_known;
  /* Thinning (0, the default: off). With the mesh's index, independent
   * passes and a method whose n is at most V max ρ over the cell's values
   * (EXACT, PREVIOUS, METROPOLIS, MONTECARLO), a cell of bound
   * b = V max ρ 2^j (j the finest level of its chunk's box) below
   * ln(100 / R) / R (where the test pays, pbvr_thinning.c; none for
   * R >= 100) whose
   * rounding draws u_r (the ones the counting pass rounds n with) are all
   * at least b makes no particle in any pass of the run, since n <= b:
   * it is left out from its index entries and key alone, before its tet is
   * set up or its n integrated (stats.cells_thinned). Every other cell is
   * counted as without thinning, so the particles are the same, bit for
   * bit. stats.estimate then holds the exact Σ R n of the cells counted and
   * V ρ̄ 2^j' R for each thinned cell (ρ̄ the mean of ρ over its value
   * range, j' the level at its chunk's centre): close to the exact sum,
   * not equal to it; the cell classes (flat, zero volume, invalid) count
   * the cells counted only. cell_n gets NaN for a thinned cell, and a run
   * with cell_n_known counts such a cell as a new one. */
  int thinning;
  /* Called now and then from one thread with the fraction done; a non-zero
   * return aborts the run (PBVR_ERR_ABORTED, no particles). */
  int (*progress)(void* user, double fraction);
  void* progress_user;
} pbvr_params;

void pbvr_params_default(pbvr_params* params);

typedef struct pbvr_particles
{
  size_t count;
  float* xyz;      /* 3 per particle, object space */
  float* scalar;   /* data units (clamped to float32's range): the sampled value, or the
                      mesh's carried array at the particle (pbvr_mesh.h) */
  float* normal;   /* 3 per particle, -g/|g| (zero in flat cells) or the smooth normal
                      (params.point_gradients); NULL unless asked */
  uint16_t* pass;  /* 0 .. R-1 (pass first_pass + pass) */
  size_t* pass_offsets; /* PBVR_ORDER_PASS: R + 1, pass r is [pass_offsets[r], pass_offsets[r+1]);
                           with sizing K R + 1, pass r of level level_min + k starting at
                           pass_offsets[k R + r] */
} pbvr_particles;

void pbvr_particles_free(pbvr_particles* particles);

typedef struct pbvr_stats
{
  double estimate;    /* Σ R n over cells, before rounding (EXACT: the analytic integral) */
  size_t particles;   /* the integer total (also set when over max_particles) */
  size_t cells_culled; /* cells whose values all lie outside the TF's support: no particle,
                          skipped before their geometry is read */
  size_t cells_outside_view; /* of the cells not culled: outside a view plane, skipped */
  size_t cells_elsewhere;    /* of the cells not culled: outside params.region, skipped */
  size_t cells_flat, cells_zero_volume, cells_invalid; /* pbvr_tet.h, of the cells kept */
  size_t cells_thinned;        /* of the cells kept: left out by thinning (params.thinning) */
  size_t cells_delta;          /* LAYERED: single-point cells, S_max - S_min < δ or flat */
  size_t cells_shortage;       /* LAYERED: cells with a pass short of pre-generated particles */
  size_t rejection_fallbacks;  /* rejection draws that gave up and drew exactly */
  double count_seconds, fill_seconds; /* the counting (and filling) pass; the scan and scatter */
} pbvr_stats;

/* Samples the mesh. On success fills `out` (owned by the caller: free it
 * with pbvr_particles_free) and returns PBVR_OK. On any error `out` is
 * empty; stats are filled as far as the run got. PBVR_ERR_TOO_MANY means
 * either the total is above max_particles (stats->particles is then the
 * count that would have been made) or one cell alone would make 2^32 or
 * more (stats->estimate then holds the expected count of the blocks
 * counted so far). */
int pbvr_sample(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_params* params, pbvr_particles* out, pbvr_stats* stats);

/* The counting pass alone: fills stats (estimate, particles, cell classes). */
int pbvr_count(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_params* params, pbvr_stats* stats);

#endif
