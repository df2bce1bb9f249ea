/* The cell loop's passes (pbvr_sampler.h): count (and fill), scan, scatter.
 *
 * Both passes run over fixed blocks of cells, OpenMP-scheduled, through one
 * loop (for_each_block): per-thread scratch, a dynamic schedule, the stop
 * check, the progress report and the abort. The counting pass classifies
 * each chunk and cell (pbvr_classify.c), leaves out the cells thinning
 * says make nothing (pbvr_thinning.c), takes each kept cell's expected
 * count per pass n from its method (pbvr_cells.c), rounds R n, tallies
 * each particle's pass per block and bucket, and has a cell that makes
 * particles write them to its block's stage at once; the scan turns the
 * tallies into each (block, bucket)'s slice of the output; the scatter
 * moves each block's staged particles into its slices. Sums are kept per
 * block and added block by block, in order.
 */
#include "pbvr_sampler.h"

#include "pbvr_alloc.h"
#include "pbvr_cells.h"
#include "pbvr_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

/* Cells per block: the unit of scheduling, of progress, of the ordered
 * partial sums and of the per-pass histograms that place the output in pass
 * order. PBVR_BLOCK, doubled while blocks x R would pass PBVR_HIST_MAX
 * histogram entries: a function of the mesh and R only, so sums do not
 * depend on the thread count. */
#define PBVR_BLOCK 2048
#define PBVR_HIST_MAX ((size_t)1 << 23)
_Static_assert(PBVR_BLOCK % PBVR_CHUNK == 0, "blocks are whole chunks");

static size_t block_cells(size_t ncells, int R)
{
  size_t block = PBVR_BLOCK;
  while ((ncells + block - 1) / block * (size_t)R > PBVR_HIST_MAX)
    block *= 2;
  return block;
}

void pbvr_particles_free(pbvr_particles* p)
{
  free(p->xyz);
  free(p->scalar);
  free(p->normal);
  free(p->pass);
  free(p->pass_offsets);
  memset(p, 0, sizeof(*p));
}

/* ---- the run's flags and arrays ------------------------------------------ */

static int report(const run_context* ctx, double fraction)
{
  const pbvr_params* p = ctx->params;
  return p->progress ? p->progress(p->progress_user, fraction) : 0;
}

static int stopped(run_context* ctx)
{
  return atomic_load(&ctx->error) != PBVR_OK || atomic_load(&ctx->abort);
}

static void request_abort(run_context* ctx)
{
  atomic_store(&ctx->abort, 1);
}

static void set_error(run_context* ctx, int code)
{
  int expected = PBVR_OK;
  atomic_compare_exchange_strong(&ctx->error, &expected, code);
}

typedef struct block_sums
{
  double estimate;
  size_t particles, flat, zero_volume, invalid, delta, shortage, fallbacks, culled, outside, elsewhere,
    thinned;
} block_sums;

/* What the passes share: per block, per cell, per (block, bucket). */
typedef struct pass_arrays
{
  size_t nblocks;
  block_sums* blocks;
  block_stage* stages; /* per block: its particles, made as it is counted (NULL: counting alone) */
  uint32_t* n_in;      /* per cell, layered: N_in kept for later runs (params.cell_n_in, else NULL) */
  float* n;            /* per cell, independent passes: n kept for later runs (params.cell_n, else NULL) */
  size_t* hist;        /* hist[b buckets + r]: block b's particles in bucket r; then where they start */
  pbvr_particles* out; /* NULL: the counting pass alone */
  atomic_size_t made;  /* particles counted by the blocks done (with params.max_particles) */
  atomic_int over;     /* made passed max_particles: the blocks after count alone */
} pass_arrays;

static int arrays_alloc(pass_arrays* a, const run_context* ctx, pbvr_particles* out)
{
  const size_t ncells = ctx->mesh->ncells;
  const pbvr_params* p = ctx->params;
  memset(a, 0, sizeof(*a));
  atomic_init(&a->made, 0);
  atomic_init(&a->over, 0);
  a->out = out;
  a->nblocks = (ncells + ctx->block - 1) / ctx->block;
  const size_t nblocks = a->nblocks ? a->nblocks : 1;
  a->blocks = calloc(nblocks, sizeof(block_sums));
  if (out)
  {
    a->stages = calloc(nblocks, sizeof(block_stage));
    a->n_in = pbvr_cell_method(p->method)->pregen ? p->cell_n_in : NULL;
    a->n = ctx->independent ? p->cell_n : NULL;
    a->hist = malloc(sizeof(size_t) * nblocks * ctx->buckets);
  }
  if (!a->blocks || (out && (!a->stages || !a->hist)))
    return PBVR_ERR_MEMORY;
  return PBVR_OK;
}

static void arrays_free(pass_arrays* a)
{
  free(a->blocks);
  for (size_t b = 0; a->stages && b < a->nblocks; ++b)
    pbvr_stage_free(&a->stages[b]);
  free(a->stages);
  free(a->hist);
}

static void add_sums(pbvr_stats* st, const block_sums* blocks, size_t nblocks)
{
  for (size_t b = 0; b < nblocks; ++b)
  {
    st->estimate += blocks[b].estimate;
    st->particles += blocks[b].particles;
    st->cells_flat += blocks[b].flat;
    st->cells_zero_volume += blocks[b].zero_volume;
    st->cells_invalid += blocks[b].invalid;
    st->cells_delta += blocks[b].delta;
    st->cells_culled += blocks[b].culled;
    st->cells_outside_view += blocks[b].outside;
    st->cells_elsewhere += blocks[b].elsewhere;
    st->cells_thinned += blocks[b].thinned;
  }
}

/* ---- one loop over the blocks, for both passes ---------------------------- */

typedef int (*block_work)(run_context* ctx, size_t b, scratch* s, pass_arrays* a);

/* Runs `work` on every block, OpenMP threads taking blocks one at a time,
 * each with its own scratch; stops at the first error or abort. Progress
 * goes from `from` to `to` as blocks finish, reported by thread 0, and `to`
 * once more after the loop's barrier by the calling thread, so the callback
 * is called (and can abort) even when other threads took every block. */
static int for_each_block(run_context* ctx, pass_arrays* a, block_work work, double from, double to)
{
  const size_t nblocks = a->nblocks;
  const int threads = ctx->params->threads;
  size_t done = 0;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    scratch s;
    int err = pbvr_scratch_init(&s, ctx);
    if (err != PBVR_OK)
      set_error(ctx, err);
#pragma omp barrier
#pragma omp for schedule(dynamic, 1)
    for (size_t b = 0; b < nblocks; ++b)
    {
      if (stopped(ctx))
        continue;
      int berr = work(ctx, b, &s, a);
      if (berr != PBVR_OK)
        set_error(ctx, berr);
      size_t finished;
#pragma omp atomic capture
      finished = ++done;
      if (omp_get_thread_num() == 0 &&
        report(ctx, from + (to - from) * ((double)finished / (double)nblocks)))
        request_abort(ctx);
    }
    if (omp_get_thread_num() == 0 && !stopped(ctx) && report(ctx, to))
      request_abort(ctx);
    pbvr_scratch_free(&s);
  }
  return atomic_load(&ctx->abort) ? PBVR_ERR_ABORTED : atomic_load(&ctx->error);
}

/* ---- the counting pass --------------------------------------------------- */

/* floor(R n) plus a Bernoulli draw of the fraction. */
static uint64_t round_count(double total, pbvr_rng* rng)
{
  double f = floor(total);
  return (uint64_t)f + (pbvr_rng_uniform(rng) < total - f ? 1u : 0u);
}

/* Independent passes: the cell's count in each pass of the run, rounded
 * from n (the float the filling reads again), tallied in the buckets
 * of its level (h: the block's buckets, or NULL); their sum. */
static uint64_t count_passes(const run_context* ctx, uint64_t key, float n, int level, size_t* h)
{
  const pbvr_params* p = ctx->params;
  const pbvr_rng round = pbvr_rng_make(p->seed, key, PBVR_STREAM_ROUND);
  const int by_pass = h && ctx->buckets > 1;
  size_t* hl = h ? h + (by_pass ? (size_t)level * (size_t)p->repeat_level : 0) : NULL;
  uint64_t k = 0;
  for (int r = 0; r < p->repeat_level; ++r)
  {
    const uint32_t kr = pbvr_pass_count(&round, n, p->first_pass + r);
    k += kr;
    if (hl)
      hl[by_pass ? r : 0] += kr;
  }
  return k;
}

/* LAYERED_PAPER: the passes of a cell's k particles, drawn as the filling
 * pass draws them, tallied in the buckets of its level (h: the block's
 * buckets, or NULL). */
static void tally_passes(const run_context* ctx, uint64_t key, uint64_t k, int level, size_t* h)
{
  if (!h || k == 0)
    return;
  if (ctx->buckets == 1)
  {
    h[0] += k;
    return;
  }
  const int R = ctx->params->repeat_level;
  pbvr_rng place = pbvr_rng_make(ctx->params->seed, key, PBVR_STREAM_PLACE);
  size_t* hl = h + (size_t)level * (size_t)R;
  for (uint64_t j = 0; j < k; ++j)
    ++hl[pbvr_draw_pass(&place, R)];
}

/* Cells c .. c + n - 1 make nothing: their n_in and n (where kept) are 0. */
static void no_particles(const pass_arrays* a, size_t c, size_t n)
{
  if (a->n_in)
    memset(a->n_in + c, 0, sizeof(uint32_t) * n);
  if (a->n)
    memset(a->n + c, 0, sizeof(float) * n);
}

/* Where a block's cells put their particles as they are counted (NULL:
 * the counting pass alone): its stage, through a writer. */
typedef struct block_output
{
  writer w;
  cell_tallies tally;
} block_output;

/* Cell c's k particles, into its block's stage: the tet the counting just
 * set up, n as it rounded it. */
static int fill_cell(const run_context* ctx, size_t c, const pbvr_tet* tet, uint64_t key,
  uint64_t k, double n, size_t N_in, int level, block_output* o, scratch* s)
{
  if (k > PBVR_STAGE_MAX_PER_CELL)
    return pbvr_stage_defer(o->w.stage, c, (size_t)k, n, N_in);
  int err = pbvr_stage_reserve(o->w.stage, (size_t)k, ctx->params->compute_normals);
  if (err != PBVR_OK)
    return err;
  o->w.base = (size_t)level * (size_t)ctx->params->repeat_level;
  o->w.ids = ctx->mesh->tets + 4 * c;
  return pbvr_cell_fill(ctx, tet, key, (size_t)k, n, N_in, &o->w, s, &o->tally);
}

/* A cell whose n an earlier run wrote (params.cell_n_known): its count in
 * each pass of this run, from n and its key alone; its tet set up only
 * when it makes particles. */
static int count_known_cell(const run_context* ctx, size_t c, block_sums* sum, size_t* h,
  const pass_arrays* a, block_output* o, scratch* s)
{
  const float n = a->n[c];
  if (!(n > 0.0f))
    return PBVR_OK;
  if (ctx->region && pbvr_cell_elsewhere(ctx, c))
  {
    sum->elsewhere += 1;
    return PBVR_OK;
  }
  uint64_t key;
  if (!pbvr_cell_key_of(ctx, c, &key))
    return PBVR_ERR_MESH;
  sum->estimate += (double)n * ctx->params->repeat_level;
  const uint64_t k = count_passes(ctx, key, n, 0, h);
  sum->particles += k;
  if (k == 0 || !o)
    return PBVR_OK;
  pbvr_tet tet;
  pbvr_cell_load_keyed(ctx, c, &tet, &key, 1);
  s->npieces = 0;
  return fill_cell(ctx, c, &tet, key, k, n, a->n_in ? a->n_in[c] : 0, 0, o, s);
}

/* A kept cell (its key, or 0 for one to compute): its class of tet, n from its method (ρ_j = 2^j ρ with
 * sizing, exactly), its count in each pass rounded (LAYERED_PAPER: R n
 * rounded, its particles' passes drawn), tallied by pass. */
static int count_cell(const run_context* ctx, size_t c, uint64_t key, scratch* s, block_sums* sum,
  size_t* h, const pass_arrays* a, block_output* o)
{
  const pbvr_params* p = ctx->params;
  pbvr_tet tet;
  if (!pbvr_cell_load_keyed(ctx, c, &tet, &key, key != 0))
    return PBVR_ERR_MESH;
  s->npieces = 0;
  sum->flat += tet.status == PBVR_TET_FLAT;
  sum->zero_volume += tet.status == PBVR_TET_ZERO_VOLUME;
  sum->invalid += tet.status == PBVR_TET_INVALID;
  pbvr_rng rng = pbvr_rng_make(p->seed, key, PBVR_STREAM_COUNT);
  const cell_count cc = pbvr_cell_expected(ctx, &tet, &rng, s);
  const int level = pbvr_cell_level(ctx, &tet);
  const double n = p->sizing ? ldexp(cc.n, level + p->sizing->level_min) : cc.n;
  if (a->n_in)
    a->n_in[c] = (uint32_t)cc.N_in;
  const double total = n * p->repeat_level;
  sum->delta += (size_t)cc.delta;
  sum->estimate += total;
  if (!(total < 4294967295.0 - p->repeat_level))
    return PBVR_ERR_TOO_MANY;
  uint64_t k;
  const float nf = (float)n; /* independent passes: the value the count and the fill round */
  if (ctx->independent)
  {
    k = count_passes(ctx, key, nf, level, h);
    if (a->n)
      a->n[c] = nf;
  }
  else
  {
    k = round_count(total, &rng);
    tally_passes(ctx, key, k, level, h);
  }
  sum->particles += k;
  if (k == 0 || !o)
    return PBVR_OK;
  return fill_cell(ctx, c, &tet, key, k, ctx->independent ? nf : 0.0, cc.N_in, level, o, s);
}

/* The n cells of the chunk starting at c0: whole where the index decides
 * it, else cell by cell. */
static int count_chunk(const run_context* ctx, size_t c0, size_t n, scratch* s, block_sums* sum,
  size_t* h, const pass_arrays* a, block_output* o)
{
  chunk_view view = CHUNK_CROSSES;
  const cell_class chunk = ctx->mesh->index ? pbvr_classify_chunk(ctx, c0, &view) : CELL_KEPT;
  if (chunk == CELL_CULLED)
  {
    sum->culled += n;
    no_particles(a, c0, n);
    return PBVR_OK;
  }
  if (chunk == CELL_ELSEWHERE)
  {
    sum->elsewhere += n;
    return PBVR_OK;
  }
  const chunk_scale scale = ctx->thin ? pbvr_thin_chunk(ctx, c0) : (chunk_scale){ 1.0, 1.0 };
  for (size_t c = c0; c < c0 + n; ++c)
  {
    const cell_class cell = pbvr_classify_cell(ctx, c, view);
    if (cell == CELL_KEPT)
    {
      double thinned_estimate;
      uint64_t key = 0;
      if (ctx->params->cell_n_known && !isnan(a->n[c]))
      {
        int err = count_known_cell(ctx, c, sum, h, a, o, s);
        if (err != PBVR_OK)
          return err;
      }
      else if (ctx->thin && pbvr_thin_cell(ctx, c, &scale, &thinned_estimate, &key))
      {
        sum->thinned += 1;
        sum->estimate += thinned_estimate;
        no_particles(a, c, 1);
        if (a->n)
          a->n[c] = NAN; /* not known: a later run counts it anew */
      }
      else if (ctx->region && pbvr_cell_elsewhere(ctx, c))
        sum->elsewhere += 1;
      else
      {
        int err = count_cell(ctx, c, key, s, sum, h, a, o);
        if (err != PBVR_OK)
          return err;
      }
      continue;
    }
    sum->culled += cell == CELL_CULLED;
    sum->outside += cell == CELL_OUTSIDE;
    no_particles(a, c, 1);
  }
  return PBVR_OK;
}

/* Block b of the counting pass: its sums, counts and pass tallies. */
static int count_block(run_context* ctx, size_t b, scratch* s, pass_arrays* a)
{
  const size_t B = ctx->block, ncells = ctx->mesh->ncells;
  const size_t end = (b + 1) * B < ncells ? (b + 1) * B : ncells;
  block_sums sum = { 0 };
  size_t* h = a->hist ? a->hist + b * ctx->buckets : NULL;
  if (h)
    memset(h, 0, sizeof(size_t) * ctx->buckets);
  const pbvr_params* p = ctx->params;
  const int fill = a->stages && !atomic_load(&a->over);
  block_output o = { pbvr_writer_make(ctx, fill ? &a->stages[b] : NULL, NULL, NULL), { 0, 0 } };
  if (fill)
    a->stages[b].hint = s->staged + s->staged / 4;
  int err = PBVR_OK;
  for (size_t c0 = b * B; c0 < end && err == PBVR_OK; c0 += PBVR_CHUNK)
    err = count_chunk(
      ctx, c0, end - c0 < PBVR_CHUNK ? end - c0 : PBVR_CHUNK, s, &sum, h, a, fill ? &o : NULL);
  if (fill)
  {
    s->staged = a->stages[b].p.count;
    pbvr_stage_fit(&a->stages[b], p->compute_normals);
  }
  sum.shortage = o.tally.shortage;
  sum.fallbacks = o.tally.fallbacks;
  a->blocks[b] = sum; /* as far as it got */
  if (fill && p->max_particles > 0 &&
    atomic_fetch_add(&a->made, sum.particles) + sum.particles > p->max_particles)
    atomic_store(&a->over, 1); /* the run fails: the blocks after only count */
  return err;
}

/* ---- the scan ------------------------------------------------------------ */

/* The output's arrays, and each (block, bucket)'s start: the output is in
 * pass order (level by level with sizing), and within a pass in block
 * order: each block's particles of bucket r start after all earlier
 * buckets' and after the earlier blocks' of bucket r (an exclusive scan,
 * bucket by bucket). */
static int scan(const run_context* ctx, size_t n, pass_arrays* a)
{
  const pbvr_params* p = ctx->params;
  pbvr_particles* out = a->out;
  const int by_pass = p->order == PBVR_ORDER_PASS;
  const size_t alloc = n ? n : 1;
  out->xyz = pbvr_alloc_large(sizeof(float) * 3 * alloc);
  out->scalar = pbvr_alloc_large(sizeof(float) * alloc);
  out->pass = pbvr_alloc_large(sizeof(uint16_t) * alloc);
  out->normal = p->compute_normals ? pbvr_alloc_large(sizeof(float) * 3 * alloc) : NULL;
  out->pass_offsets = by_pass ? malloc(sizeof(size_t) * (ctx->buckets + 1)) : NULL;
  if (!out->xyz || !out->scalar || !out->pass || (by_pass && !out->pass_offsets) ||
    (p->compute_normals && !out->normal))
  {
    pbvr_particles_free(out);
    return PBVR_ERR_MEMORY;
  }
  out->count = n;
  size_t start = 0;
  for (size_t r = 0; r < ctx->buckets; ++r)
  {
    if (by_pass)
      out->pass_offsets[r] = start;
    for (size_t b = 0; b < a->nblocks; ++b)
    {
      size_t k = a->hist[b * ctx->buckets + r];
      a->hist[b * ctx->buckets + r] = start;
      start += k;
    }
  }
  if (by_pass)
    out->pass_offsets[ctx->buckets] = start;
  return PBVR_OK;
}

/* ---- the scatter ---------------------------------------------------------- */

/* Block b's staged particles into its slices of the output, its deferred
 * cells filled there in their places; its stage freed. */
static int scatter_block(run_context* ctx, size_t b, scratch* s, pass_arrays* a)
{
  cell_tallies tally = { 0, 0 };
  const int err =
    pbvr_stage_place(ctx, &a->stages[b], a->out, a->hist + b * ctx->buckets, s, &tally);
  a->blocks[b].shortage += tally.shortage;
  a->blocks[b].fallbacks += tally.fallbacks;
  return err;
}

/* ---- a run ---------------------------------------------------------------- */

static void context_init(run_context* ctx, const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_params* p)
{
  ctx->mesh = mesh;
  ctx->table = table;
  ctx->params = p;
  ctx->inv_width = 0.0;
  atomic_init(&ctx->error, PBVR_OK);
  atomic_init(&ctx->abort, 0);
  if (table->range_max > table->range_min) /* also for an empty table: cells are classified */
    ctx->inv_width = 1.0 / (table->range_max - table->range_min);
  pbvr_classify_init(ctx);
  ctx->viewed = p->view_planes && p->view_plane_count > 0;
  ctx->region = p->cell_n_known || !p->cell_n ? p->region : NULL; /* no n left unwritten */
  ctx->independent = !pbvr_cell_method(p->method)->shared;
  ctx->thin_table = NULL;
  ctx->thin_below = pbvr_thin_limit(p->repeat_level);
  ctx->thin = p->thinning && mesh->index && ctx->independent && ctx->thin_below > 0.0 &&
    pbvr_cell_method(p->method)->bounded && table->n > 0;
  const size_t K = p->sizing ? (size_t)(p->sizing->level_max - p->sizing->level_min + 1) : 1;
  ctx->buckets = p->order == PBVR_ORDER_PASS ? K * (size_t)p->repeat_level : 1;
  ctx->block = block_cells(mesh->ncells, (int)ctx->buckets);
}

static int run(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p,
  pbvr_particles* out, pbvr_stats* st)
{
  memset(st, 0, sizeof(*st));
  if (out)
    memset(out, 0, sizeof(*out));
  int err = pbvr_params_check(mesh, table, p);
  if (err != PBVR_OK)
    return err;
  run_context ctx;
  context_init(&ctx, mesh, table, p);
  thin_table* thin = ctx.thin ? pbvr_thin_table(table) : NULL;
  ctx.thin_table = thin;
  pass_arrays a;
  err = arrays_alloc(&a, &ctx, out);
  if (ctx.thin && !thin)
    err = PBVR_ERR_MEMORY;
  if (err == PBVR_OK)
  {
    double t0 = omp_get_wtime();
    err = for_each_block(&ctx, &a, count_block, 0.0, out ? 0.9 : 1.0);
    add_sums(st, a.blocks, a.nblocks);
    st->count_seconds = omp_get_wtime() - t0;
    if (err == PBVR_OK && out && p->max_particles > 0 && st->particles > p->max_particles)
      err = PBVR_ERR_TOO_MANY;
  }
  if (err == PBVR_OK && out)
    err = scan(&ctx, st->particles, &a);
  if (err == PBVR_OK && out)
  {
    double t1 = omp_get_wtime();
    err = for_each_block(&ctx, &a, scatter_block, 0.9, 1.0);
    for (size_t b = 0; b < a.nblocks; ++b)
    {
      st->cells_shortage += a.blocks[b].shortage;
      st->rejection_fallbacks += a.blocks[b].fallbacks;
    }
    st->fill_seconds = omp_get_wtime() - t1;
    if (err != PBVR_OK)
      pbvr_particles_free(out);
  }
  arrays_free(&a);
  free(thin);
  return err;
}

int pbvr_sample(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p,
  pbvr_particles* out, pbvr_stats* st)
{
  pbvr_stats local;
  return run(mesh, table, p, out, st ? st : &local);
}

int pbvr_count(
  const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p, pbvr_stats* st)
{
  pbvr_stats local;
  return run(mesh, table, p, NULL, st ? st : &local);
}
