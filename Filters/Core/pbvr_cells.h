/* One cell of the cell loop, as the passes of pbvr_sampler.c see it (an
 * internal header of the core).
 *
 * The passes ask three things of a cell, and nothing else:
 *  - its class (pbvr_classify.c): culled (its four values all outside the
 *    TF's support, so ρ = 0 over it and it makes nothing), outside the view
 *    (its four points outside one view plane), or kept; a whole chunk of
 *    cells of the mesh's index is classified from its value range and its
 *    box where these decide it, its cells one by one otherwise, by the same
 *    test;
 *  - the counting pass: its expected count per pass n (the method's
 *    integral of ρ over the cell: EXACT's analytic one, LAYERED's eq. 6,
 *    PREVIOUS's single point, MONTECARLO's estimate);
 *  - the filling, in the same visit: its particles, given their number and their passes
 *    (the method's placement).
 * The last two are one table, pbvr_cell_methods, one row per method of
 * pbvr_method.h (pbvr_cells.c). Every draw of a cell comes from the streams
 * of its key (pbvr_rng.h).
 */
#ifndef PBVR_CELLS_H
#define PBVR_CELLS_H

#include "pbvr_exact.h"
#include "pbvr_rng.h"
#include "pbvr_sampler.h"
#include "pbvr_staging.h"
#include "pbvr_tet.h"

#include <math.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>

/* What every thread of a run reads, and the flags they raise. */
typedef struct run_context
{
  const pbvr_mesh* mesh;
  const pbvr_density_table* table;
  const pbvr_params* params;
  double inv_width;
  /* The TF's support: rho > 0 only for normalised s in (support_lo,
   * support_hi); cells whose four values all lie outside make nothing and
   * are culled from their values alone (cull = 0: an empty table). */
  int cull;
  double support_lo, support_hi;
  /* With an index: a cell or chunk whose float range ends below surely_lo
   * or starts above surely_hi (data units) is culled without the exact test. */
  float surely_lo, surely_hi;
  /* ... and a cell whose float range ends above kept_lo and starts below
   * kept_hi (data units), one float step in, is surely kept by it. */
  double kept_lo, kept_hi;
  int viewed;     /* view planes were given */
  const struct pbvr_screen_region* region; /* params.region where it applies, else NULL */
  int thin;       /* thinning (pbvr_params.thinning) applies to this run */
  const struct thin_table* thin_table; /* with thin: ρ's bounds per bucket (pbvr_thinning.c) */
  double thin_below;  /* with thin: cells of bound below it are tested (pbvr_thin_limit) */
  int independent; /* passes drawn per (cell, pass) (every method but LAYERED_PAPER) */
  size_t block;   /* cells per block */
  size_t buckets; /* output buckets: K R in pass order (K levels), 1 in cell order */
  atomic_int error; /* first error seen by any thread */
  atomic_int abort;
} run_context;

/* The run's arguments checked (pbvr_params.c): PBVR_OK or the error. */
int pbvr_params_check(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p);

/* ---- classification (pbvr_classify.c) ---- */

typedef enum cell_class
{
  CELL_KEPT = 0, /* sampled (a chunk: its cells are classified one by one) */
  CELL_CULLED,   /* outside the TF's support (a chunk: all its cells) */
  CELL_OUTSIDE,  /* outside a view plane (a chunk: its box; each cell is culled or outside) */
  CELL_ELSEWHERE /* a chunk whose box lies outside params.region (its n left as it is) */
} cell_class;

/* Sets ctx's support and culling thresholds from its table and inv_width. */
void pbvr_classify_init(run_context* ctx);
/* Where a chunk's box lies against the view planes. */
typedef enum chunk_view
{
  CHUNK_CROSSES = 0, /* its cells are tested one by one */
  CHUNK_OUTSIDE,     /* outside one plane: every cell is outside */
  CHUNK_INSIDE       /* inside every plane: no cell is outside */
} chunk_view;
/* The class of the chunk of cell c (a multiple of PBVR_CHUNK), and where
 * its box lies against the view planes; needs the mesh's index. */
cell_class pbvr_classify_chunk(const run_context* ctx, size_t c, chunk_view* view);
/* The class of cell c, in a chunk of that view. A point id out of range
 * gives CELL_KEPT (pbvr_cell_load reports it). */
cell_class pbvr_classify_cell(const run_context* ctx, size_t c, chunk_view view);
/* 1 when cell c's particles cannot touch an open tile of ctx->region. */
int pbvr_cell_elsewhere(const run_context* ctx, size_t c);

/* ---- thinning (pbvr_thinning.c) ---- */

/* What a chunk's cells are bounded with: 2^j at the finest level of the
 * chunk's box (the bound) and at its centre (the thinned cells' estimate). */
typedef struct chunk_scale
{
  double bound, centre;
} chunk_scale;

/* ρ per bucket of s, for the bounds: PBVR_THIN_BUCKETS over [0, 1]. */
#define PBVR_THIN_BUCKETS 1024
#define PBVR_THIN_LEVELS 11 /* 2^11 > PBVR_THIN_BUCKETS + 2 */
typedef struct thin_table
{
  /* max[L][i]: max ρ over entries i .. i + 2^L - 1 of [0]: s < 0, [1 + j]:
   * bucket j, [PBVR_THIN_BUCKETS + 1]: s >= 1 (a sparse table) */
  double max[PBVR_THIN_LEVELS][PBVR_THIN_BUCKETS + 2];
  double cum[PBVR_THIN_BUCKETS + 1]; /* ∫_0 ρ at each bucket's edge */
} thin_table;

/* The bound below which the test pays for R passes (0: none does). */
double pbvr_thin_limit(int R);
/* The table's buckets; NULL when out of memory (free it with free). */
thin_table* pbvr_thin_table(const pbvr_density_table* table);
chunk_scale pbvr_thin_chunk(const run_context* ctx, size_t c0);
/* 1 when kept cell c makes no particle in any pass of the run, from its
 * index entries and key alone (pbvr_params.thinning); then *estimate is
 * its V ρ̄ 2^j' R. 0 when it must be counted in full; *key is then its
 * key when non-zero (0: not computed). */
int pbvr_thin_cell(
  const run_context* ctx, size_t c, const chunk_scale* scale, double* estimate, uint64_t* key);

/* ---- one cell's work (pbvr_cells.c) ---- */

/* Per-thread scratch. */
typedef struct scratch
{
  pbvr_exact_piece* pieces;
  pbvr_exact_alias* alias;
  uint32_t* alias_work;
  uint32_t* inside;     /* layered: indices of the pre-generated particles in the cell */
  uint32_t* chosen_set; /* LAYERED: N slots, the particles a shifted pass chose */
  uint16_t* passes;
  size_t passes_cap;
  size_t* pass_count; /* R counters, for cells with many particles */
  size_t npieces;     /* EXACT: the pieces the counting of the cell built (0: none) */
  size_t staged;      /* particles the thread's last block staged */
} scratch;

int pbvr_scratch_init(scratch* s, const run_context* ctx);
void pbvr_scratch_free(scratch* s);

/* Loads cell c: its tet and its key; returns 0 when a point id is out of range. */
int pbvr_cell_load(const run_context* ctx, size_t c, pbvr_tet* tet, uint64_t* key);
/* The same, with *key already cell c's key where known is non-zero. */
int pbvr_cell_load_keyed(const run_context* ctx, size_t c, pbvr_tet* tet, uint64_t* key, int known);
/* Cell c's key alone (its points read only without the mesh's index);
 * 0 when its point ids are out of range. */
int pbvr_cell_key_of(const run_context* ctx, size_t c, uint64_t* key);
/* With sizing: the cell's level, from level_min (0 without sizing). */
int pbvr_cell_level(const run_context* ctx, const pbvr_tet* tet);

/* LAYERED_PAPER: a particle's pass, the first draws of the cell's placement
 * stream, one per particle, made again by the counting pass to place the
 * output by pass. */
static inline uint16_t pbvr_draw_pass(pbvr_rng* place, int R)
{
  return (uint16_t)pbvr_rng_below(place, (uint32_t)R);
}

/* Independent passes: the count of pass r (absolute) of a cell of expected
 * count n per pass, floor(n) plus one with probability frac(n), from the
 * r-th draw of the cell's rounding stream (`round`). */
static inline uint32_t pbvr_pass_count(const pbvr_rng* round, double n, int r)
{
  const double f = floor(n);
  return (uint32_t)f + (pbvr_rng_uniform_at(round, (uint64_t)r) < n - f ? 1u : 0u);
}

/* The counting pass's view of a cell: n, and what LAYERED found. */
typedef struct cell_count
{
  double n;    /* the expected count per pass */
  int delta;   /* layered: a single-point cell (S_max - S_min < δ or flat) */
  size_t N_in; /* layered: the pre-generated particles inside Tet'' */
} cell_count;

/* Where a cell's particles go: appended to its block's stage, each with
 * its output bucket (pbvr_staging.h), or, without a stage, straight into
 * the output at next[bucket]++. */
typedef struct writer
{
  block_stage* stage;
  pbvr_particles* out; /* without a stage */
  size_t* next;        /* without a stage: per bucket, where the next goes */
  int by_pass; /* the output is in pass order: the bucket is base + p - first (else 0) */
  size_t base; /* the cell's level's first bucket */
  int first;   /* the run's first pass: pass p goes to bucket base + p - first */
  const pbvr_tet* tet;
  double range_min, width;
  float normal[3]; /* the cell's, -g/|g| */
  const int64_t* ids; /* the cell's four point ids (set by the caller) */
  int smooth;         /* normals from the points' gradients G (pbvr_gradient.h) */
  double G[4][3];
  int carried;        /* the mesh carries a second array: C, its values at the four points */
  double C[4];
} writer;

/* A writer to the stage, or without one to out at next. */
writer pbvr_writer_make(const run_context* ctx, block_stage* stage, pbvr_particles* out, size_t* next);

typedef struct cell_tallies
{
  size_t shortage, fallbacks;
} cell_tallies;

/* The stage's particles into out at next[bucket]++ (next: the block's
 * starts per bucket, from the scan), its deferred cells filled there in
 * their places (pbvr_staging.c); the stage freed. */
int pbvr_stage_place(const run_context* ctx, block_stage* stage, pbvr_particles* out,
  size_t* next, scratch* s, cell_tallies* tally);

/* One cell being filled: its `count` particles, passes[j] the (absolute,
 * ascending) pass of the j-th, drawn from rng: the cell's placement stream
 * after the passes (LAYERED_PAPER), or each pass's own (pbvr_cell_pass_run). */
typedef struct cell_fill
{
  const run_context* ctx;
  const pbvr_tet* tet;
  uint64_t key;
  size_t count, N_in;
  const uint16_t* passes;
  pbvr_rng* rng;
  writer* w;
  scratch* s;
  cell_tallies* tally;
} cell_fill;

/* A method's cell work. */
typedef struct cell_method
{
  /* n for a cell with a volume (not PBVR_TET_INVALID nor ZERO_VOLUME); may draw from rng */
  cell_count (*count)(const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s);
  void (*fill)(cell_fill* f);
  int pregen;       /* needs the pre-generated particles, selects per pass (passes sorted) */
  int shifted;      /* selects from a shifted box per (cell, pass) */
  int shared;       /* one set for all passes (LAYERED_PAPER): one draw for R, no first_pass */
  int bounded;      /* n <= V max ρ over the cell's values (thinning may use it) */
} cell_method;

/* The row of a method of pbvr_method.h (one that validate accepted). */
const cell_method* pbvr_cell_method(pbvr_method method);

/* The counting pass's n of a cell (0 for no volume or an empty table). */
cell_count pbvr_cell_expected(const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s);

/* The cell's `count` particles, through w (its stage with room for them),
 * right after pbvr_cell_expected counted the same tet with the same
 * scratch, or with s->npieces 0; n: its expected count per pass, as the
 * counting rounded it (independent passes). Returns PBVR_OK or
 * PBVR_ERR_MEMORY. */
int pbvr_cell_fill(const run_context* ctx, const pbvr_tet* tet, uint64_t key, size_t count,
  double n, size_t N_in, writer* w, scratch* s, cell_tallies* tally);

#endif
