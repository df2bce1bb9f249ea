/* One cell's work, method by method (pbvr_cells.h): the expected count per
 * pass n that the counting pass rounds, and the placement of the cell's
 * particles that the counting pass then writes (in the same visit).
 *
 *  - EXACT: n the analytic integral of ρ over the cell; each particle an
 *    exact draw (pbvr_exact.h), through an alias table for many;
 *  - PREVIOUS (the paper's T2): n = V ρ(mean value); uniform points;
 *  - METROPOLIS: T2's n; a Metropolis chain's points (pbvr_previous.h);
 *  - MONTECARLO: n the mean of K points' ρ times V; rejection placement;
 *  - LAYERED and LAYERED_PAPER: n by eq. 6, N_tet = M N_in / (N |a1 a2 a3|);
 *    each pass selects N_tet of the pre-generated particles inside Tet''
 *    without replacement (from one set in the paper's mode, from the pass's
 *    shifted box in the independent one), the shortage by rejection; a
 *    single-point cell (S_max - S_min < δ or flat) takes T2's n and
 *    rejection placement (pbvr_layered.h).
 * Each particle carries its value: the sampled one, or the mesh's carried
 * array interpolated at its position (pbvr_mesh.h), written by emit.
 * The cell's particles come pass by pass, ascending. With independent
 * passes (every method but LAYERED_PAPER) each pass's count is the
 * counting pass's rounding for (cell, pass) and each pass is placed from
 * its own stream, anything drawn once per cell for the passes' sake (the
 * exact pieces, the layered fit) being the same for every pass: a pass's
 * particles depend on (seed, key, pass) alone. LAYERED_PAPER draws every
 * particle's pass first from the cell's placement stream, as the counting
 * pass drew it, and groups them by pass.
 */
#include "pbvr_cells.h"

#include "pbvr_error.h"
#include "pbvr_gradient.h"
#include "pbvr_layered.h"
#include "pbvr_montecarlo.h"
#include "pbvr_previous.h"
#include "pbvr_rejection.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

int pbvr_scratch_init(scratch* s, const run_context* ctx)
{
  memset(s, 0, sizeof(*s));
  const pbvr_params* p = ctx->params;
  const cell_method* method = pbvr_cell_method(p->method);
  size_t max_pieces = pbvr_exact_max_pieces(ctx->table);
  s->pieces = malloc(sizeof(pbvr_exact_piece) * max_pieces);
  s->alias = malloc(sizeof(pbvr_exact_alias) * max_pieces);
  s->alias_work = malloc(sizeof(uint32_t) * 2 * max_pieces);
  s->pass_count = malloc(sizeof(size_t) * (size_t)p->repeat_level);
  const int layered = method->pregen && p->pregen->N > 0;
  const int shifted = layered && method->shifted;
  if (layered)
    s->inside = malloc(sizeof(uint32_t) * p->pregen->N);
  if (shifted)
    s->chosen_set = malloc(sizeof(uint32_t) * p->pregen->N);
  int ok = s->pieces && s->alias && s->alias_work && s->pass_count && (s->inside || !layered) &&
    (s->chosen_set || !shifted);
  return ok ? PBVR_OK : PBVR_ERR_MEMORY;
}

void pbvr_scratch_free(scratch* s)
{
  free(s->pieces);
  free(s->alias);
  free(s->alias_work);
  free(s->inside);
  free(s->chosen_set);
  free(s->passes);
  free(s->pass_count);
}

/* The key from the mesh's keys, or from the cell's points v (the hashes
 * the index holds for them, computed again: cheaper than reading them). */
static uint64_t key_of(const pbvr_mesh* m, size_t c, const double v[4][3])
{
  return m->cell_keys ? m->cell_keys[c] : pbvr_cell_key_from_points(v);
}

int pbvr_cell_load(const run_context* ctx, size_t c, pbvr_tet* tet, uint64_t* key)
{
  return pbvr_cell_load_keyed(ctx, c, tet, key, 0);
}

int pbvr_cell_load_keyed(const run_context* ctx, size_t c, pbvr_tet* tet, uint64_t* key, int known)
{
  double v[4][3], S[4];
  if (!known)
    *key = 0;
  if (!pbvr_mesh_cell(ctx->mesh, c, v, S))
    return 0;
  pbvr_tet_setup(tet, v, S, ctx->table->range_min, ctx->inv_width);
  if (!known)
    *key = key_of(ctx->mesh, c, (const double(*)[3])v);
  return 1;
}

int pbvr_cell_key_of(const run_context* ctx, size_t c, uint64_t* key)
{
  const pbvr_mesh* m = ctx->mesh;
  double v[4][3], S[4];
  *key = 0;
  if (m->cell_keys)
    *key = m->cell_keys[c];
  else if (m->index) /* the points' hashes: no coordinates read */
    *key = pbvr_mesh_index_cell_key(m->index, m, c);
  else if (pbvr_mesh_cell(m, c, v, S))
    *key = pbvr_cell_key_from_points((const double(*)[3])v);
  else
    return 0;
  return 1;
}

int pbvr_cell_level(const run_context* ctx, const pbvr_tet* tet)
{
  const pbvr_sizing* z = ctx->params->sizing;
  if (!z)
    return 0;
  double centroid[3];
  for (int c = 0; c < 3; ++c)
    centroid[c] = tet->v0[c] + 0.25 * (tet->p[1][c] + tet->p[2][c] + tet->p[3][c]);
  return pbvr_sizing_level(z, ctx->table->particle_side, centroid) - z->level_min;
}

/* ---- writing particles --------------------------------------------------- */

writer pbvr_writer_make(const run_context* ctx, block_stage* stage, pbvr_particles* out, size_t* next)
{
  const pbvr_params* p = ctx->params;
  const pbvr_density_table* t = ctx->table;
  writer w = { stage, out, next, p->order == PBVR_ORDER_PASS, 0, p->first_pass, NULL, t->range_min,
    t->range_max - t->range_min, { 0.0f, 0.0f, 0.0f }, NULL, 0, { { 0.0 } }, 0, { 0.0 } };
  return w;
}

static void emit(writer* w, const double x[3], double s, uint16_t pass)
{
  const uint16_t r = (uint16_t)(pass - w->first);
  const size_t bucket = w->by_pass ? w->base + r : 0;
  pbvr_particles* out = w->stage ? &w->stage->p : w->out;
  const size_t i = w->stage ? out->count++ : w->next[bucket]++;
  if (w->stage)
    w->stage->bucket[i] = (uint32_t)bucket;
  for (int c = 0; c < 3; ++c)
    out->xyz[3 * i + (size_t)c] = (float)(w->tet->v0[c] + x[c]);
  const int smooth = out->normal && w->smooth, carried = w->carried;
  double lam[4] = { 0.0, 0.0, 0.0, 0.0 }; /* the barycentric coordinates, where needed */
  if (smooth || carried)
  {
    double b[3];
    pbvr_tet_barycentric(w->tet, x, b);
    lam[0] = 1.0 - b[0] - b[1] - b[2];
    lam[1] = b[0];
    lam[2] = b[1];
    lam[3] = b[2];
  }
  /* Data values beyond float32's range are written as its largest. */
  double value = carried
    ? lam[0] * w->C[0] + lam[1] * w->C[1] + lam[2] * w->C[2] + lam[3] * w->C[3]
    : w->range_min + s * w->width;
  out->scalar[i] = (float)(value > FLT_MAX ? FLT_MAX : (value < -FLT_MAX ? -FLT_MAX : value));
  out->pass[i] = r;
  if (out->normal)
  {
    float* n = out->normal + 3 * i;
    for (int c = 0; c < 3; ++c)
      n[c] = w->normal[c];
    if (smooth)
      pbvr_gradient_normal(w->G, lam, n); /* keeps the cell's where the sum is zero */
  }
}

/* A point of the cell's local frame, with its value interpolated. */
static void emit_point(writer* w, const double x[3], uint16_t pass)
{
  emit(w, x, pbvr_tet_scalar(w->tet, x), pass);
}

/* The run of the cell's particles of one pass, from particle j: its length;
 * with independent passes f->rng becomes that pass's placement stream. */
static size_t pass_run(cell_fill* f, size_t j)
{
  size_t k = 1;
  while (j + k < f->count && f->passes[j + k] == f->passes[j])
    ++k;
  if (f->ctx->independent)
    *f->rng = pbvr_rng_make(
      f->ctx->params->seed, f->key, PBVR_STREAM_PASS_PLACE + 4 * (uint64_t)f->passes[j]);
  return k;
}

/* One particle by rejection, or exactly when rejection gives up (the exact
 * pieces made once per cell, in *npieces). */
static void emit_by_rejection(cell_fill* f, double rho_max, size_t* npieces, uint16_t pass)
{
  double x[3], v;
  if (!pbvr_rejection_draw(f->ctx->table, f->tet, rho_max, f->rng, x, &v))
  {
    if (*npieces == 0)
      *npieces = pbvr_exact_pieces(f->ctx->table, f->tet, f->s->pieces);
    pbvr_exact_draw(f->tet, f->s->pieces, *npieces, NULL, f->rng, x, &v);
    ++f->tally->fallbacks;
  }
  emit(f->w, x, v, pass);
}

/* ---- EXACT, PREVIOUS, METROPOLIS, MONTECARLO ------------------------------ */

static cell_count count_exact(const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s)
{
  (void)rng;
  double n;
  if (pbvr_exact_count_on_one_piece(ctx->table, tet, &n))
    return (cell_count){ n, 0, 0 };
  s->npieces = pbvr_exact_pieces(ctx->table, tet, s->pieces); /* kept for its fill */
  return (cell_count){ s->npieces ? tet->volume * s->pieces[s->npieces - 1].cum : 0.0, 0, 0 };
}

static cell_count count_previous(
  const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s)
{
  (void)rng;
  (void)s;
  return (cell_count){ pbvr_previous_count(ctx->table, tet), 0, 0 };
}

static cell_count count_montecarlo(
  const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s)
{
  (void)s;
  return (cell_count){ pbvr_montecarlo_count(ctx->table, tet, ctx->params->samples, rng), 0, 0 };
}

static void fill_exact(cell_fill* f)
{
  scratch* s = f->s;
  const size_t npieces = s->npieces ? s->npieces : pbvr_exact_pieces(f->ctx->table, f->tet, s->pieces);
  int built = 0;
  double x[3], v;
  for (size_t j = 0; j < f->count;)
  {
    const size_t k = pass_run(f, j);
    /* The alias table for a pass of 4 or more (it costs about one search
     * over the pieces), built once: the choice is the pass's own. */
    const int use_alias = npieces > 1 && k >= 4;
    if (use_alias && !built)
      pbvr_exact_alias_build(s->pieces, npieces, s->alias, s->alias_work);
    built |= use_alias;
    for (const size_t end = j + k; j < end; ++j)
    {
      pbvr_exact_draw(f->tet, s->pieces, npieces, use_alias ? s->alias : NULL, f->rng, x, &v);
      emit(f->w, x, v, f->passes[j]);
    }
  }
}

static void fill_previous(cell_fill* f)
{
  double x[3];
  for (size_t j = 0; j < f->count;)
    for (const size_t end = j + pass_run(f, j); j < end; ++j)
    {
      pbvr_tet_uniform_point(f->tet, f->rng, x);
      emit_point(f->w, x, f->passes[j]);
    }
}

static void fill_metropolis(cell_fill* f)
{
  pbvr_metropolis chain;
  for (size_t j = 0; j < f->count;) /* a chain per pass */
  {
    const size_t end = j + pass_run(f, j);
    pbvr_metropolis_start(&chain, f->ctx->table, f->tet, f->rng);
    for (; j < end; ++j)
    {
      pbvr_metropolis_step(&chain, f->tet, f->rng);
      emit_point(f->w, chain.x, f->passes[j]);
    }
  }
}

/* Every particle by rejection against ρ's largest value over the cell. */
static void fill_by_rejection(cell_fill* f, double rho_max)
{
  size_t npieces = 0;
  for (size_t j = 0; j < f->count;)
    for (const size_t end = j + pass_run(f, j); j < end; ++j)
      emit_by_rejection(f, rho_max, &npieces, f->passes[j]);
}

static void fill_montecarlo(cell_fill* f)
{
  fill_by_rejection(f, pbvr_density_max(f->ctx->table, f->tet->t0, f->tet->t0 + f->tet->d[3]));
}

/* ---- LAYERED and LAYERED_PAPER ------------------------------------------- */

static int single_point(const pbvr_tet* tet, const pbvr_params* p)
{
  return tet->status == PBVR_TET_FLAT || !(tet->d[3] >= p->delta);
}

/* Estimation (3.2): L, A, N_in by the index, and eq. 6; T2's count in a
 * single-point cell. The same in both modes. */
static cell_count count_layered(
  const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s)
{
  (void)rng;
  (void)s;
  const pbvr_params* p = ctx->params;
  if (single_point(tet, p))
    return (cell_count){ pbvr_previous_count(ctx->table, tet), 1, 0 };
  pbvr_layered_cell cell;
  pbvr_layered_fit(p->pregen, tet, &cell);
  const size_t N_in = pbvr_layered_count_inside(p->pregen, &cell);
  return (cell_count){ pbvr_layered_count(p->pregen, &cell, N_in), 0, N_in };
}

/* One pass's selection: up to k of the pre-generated particles inside the
 * fitted cell, written with this pass; returns how many (the rest is the
 * shortage). */
typedef struct layered_pass
{
  cell_fill* f;
  const pbvr_layered_cell* cell;
  int list_built; /* the paper's mode: s->inside holds the inside list */
} layered_pass;

/* The paper's mode: `take` = min(k, N_in) of the N_in particles inside,
 * without replacement, mapped back by L^-1 A^-1. Few of many are picked by
 * rejection from the slab (uniform in the slab, kept if inside and not yet
 * chosen: a uniform subset, at an expected take (hi - lo) / N_in tests);
 * otherwise the inside list is built once per cell and a partial
 * Fisher-Yates shuffle picks from it. The shuffle draws a uniform subset
 * from the list in any order, so the passes can share the list as the
 * previous pass left it. */
#define PBVR_PICK_BY_REJECTION 64
static size_t select_paper(layered_pass* lp, size_t k, uint16_t pass)
{
  cell_fill* f = lp->f;
  const pbvr_pregen* pre = f->ctx->params->pregen;
  const pbvr_layered_cell* cell = lp->cell;
  const size_t N_in = f->N_in, take = k < N_in ? k : N_in;
  double x[3];
  if (take <= PBVR_PICK_BY_REJECTION && 4 * take <= N_in)
  {
    uint32_t chosen[PBVR_PICK_BY_REJECTION];
    uint32_t span = (uint32_t)(cell->hi - cell->lo);
    for (size_t j = 0; j < take; ++j)
    {
      uint32_t i;
      int fresh;
      do
      {
        i = (uint32_t)cell->lo + pbvr_rng_below(f->rng, span);
        fresh = pbvr_layered_contains(pre, cell, i);
        for (size_t q = 0; q < j && fresh; ++q)
          fresh = chosen[q] != i;
      } while (!fresh);
      chosen[j] = i;
      pbvr_layered_to_local(pre, cell, i, x);
      emit_point(f->w, x, pass);
    }
    return take;
  }
  if (!lp->list_built)
  {
    pbvr_layered_insert(pre, cell, f->s->inside);
    lp->list_built = 1;
  }
  pbvr_rng_choose(f->rng, f->s->inside, N_in, take);
  for (size_t j = 0; j < take; ++j)
  {
    pbvr_layered_to_local(pre, cell, f->s->inside[j], x);
    emit_point(f->w, x, pass);
  }
  return take;
}

/* The independent mode: this pass's own Cranley-Patterson rotation of the
 * box, and up to k of the shifted particles inside Tet''. */
static size_t select_shifted(layered_pass* lp, size_t k, uint16_t pass)
{
  cell_fill* f = lp->f;
  const pbvr_params* p = f->ctx->params;
  pbvr_layered_shift r = pbvr_layered_pass_shift(p->seed, f->key, pass);
  size_t got = pbvr_layered_choose_shifted(
    p->pregen, lp->cell, &r, k, f->N_in, f->rng, f->s->inside, f->s->chosen_set);
  for (size_t j = 0; j < got; ++j)
  {
    double q[3], x[3];
    pbvr_layered_shifted(p->pregen, &r, f->s->inside[j], q);
    pbvr_layered_box_to_local(lp->cell, q, x);
    emit_point(f->w, x, pass);
  }
  return got;
}

/* Generation (3.3): pass by pass (the passes are sorted), the selection,
 * then its shortage by rejection; a single-point cell by rejection alone,
 * as MONTECARLO's are. */
static void fill_layered(cell_fill* f, size_t (*select)(layered_pass*, size_t, uint16_t))
{
  const pbvr_params* p = f->ctx->params;
  const double rho_max = pbvr_density_max(f->ctx->table, f->tet->t0, f->tet->t0 + f->tet->d[3]);
  if (single_point(f->tet, p))
  {
    fill_by_rejection(f, rho_max);
    return;
  }
  pbvr_layered_cell cell;
  pbvr_layered_fit(p->pregen, f->tet, &cell);
  layered_pass lp = { f, &cell, 0 };
  size_t npieces = 0;
  int shortage = 0;
  for (size_t run = 0; run < f->count;)
  {
    const uint16_t pass = f->passes[run];
    const size_t k = pass_run(f, run); /* particles in this pass */
    run += k;
    const size_t got = select(&lp, k, pass);
    shortage |= got < k;
    for (size_t j = got; j < k; ++j) /* the shortage: rejection sampling */
      emit_by_rejection(f, rho_max, &npieces, pass);
  }
  f->tally->shortage += (size_t)shortage;
}

static void fill_layered_paper(cell_fill* f)
{
  fill_layered(f, select_paper);
}

static void fill_layered_shifted(cell_fill* f)
{
  fill_layered(f, select_shifted);
}

/* ---- the table ----------------------------------------------------------- */

static const cell_method methods[PBVR_METHOD_COUNT] = {
  [PBVR_LAYERED] = { count_layered, fill_layered_shifted, 1, 1, 0, 0 },
  [PBVR_EXACT] = { count_exact, fill_exact, 0, 0, 0, 1 },
  [PBVR_PREVIOUS] = { count_previous, fill_previous, 0, 0, 0, 1 },
  [PBVR_METROPOLIS] = { count_previous, fill_metropolis, 0, 0, 0, 1 },
  [PBVR_LAYERED_PAPER] = { count_layered, fill_layered_paper, 1, 0, 1, 0 },
  [PBVR_MONTECARLO] = { count_montecarlo, fill_montecarlo, 0, 0, 0, 1 },
};

const cell_method* pbvr_cell_method(pbvr_method method)
{
  return &methods[method];
}

cell_count pbvr_cell_expected(const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng, scratch* s)
{
  if (tet->status == PBVR_TET_INVALID || tet->status == PBVR_TET_ZERO_VOLUME ||
    ctx->table->n == 0)
    return (cell_count){ 0.0, 0, 0 };
  return pbvr_cell_method(ctx->params->method)->count(ctx, tet, rng, s);
}

/* Sorts the passes a[0, n) ascending: insertion sort for a few, counting
 * sort (count: R counters) for many. */
static void sort_passes(uint16_t* a, size_t n, size_t* count, int R)
{
  if (n <= 64)
  {
    for (size_t i = 1; i < n; ++i)
    {
      uint16_t v = a[i];
      size_t j = i;
      for (; j > 0 && a[j - 1] > v; --j)
        a[j] = a[j - 1];
      a[j] = v;
    }
    return;
  }
  memset(count, 0, sizeof(size_t) * (size_t)R);
  for (size_t i = 0; i < n; ++i)
    ++count[a[i]];
  size_t k = 0;
  for (int r = 0; r < R; ++r)
    for (size_t j = 0; j < count[r]; ++j)
      a[k++] = (uint16_t)r;
}

int pbvr_cell_fill(const run_context* ctx, const pbvr_tet* tet, uint64_t key, size_t count,
  double n, size_t N_in, writer* w, scratch* s, cell_tallies* tally)
{
  const pbvr_params* p = ctx->params;
  const cell_method* method = pbvr_cell_method(p->method);
  const int R = p->repeat_level;
  pbvr_rng rng = pbvr_rng_make(p->seed, key, PBVR_STREAM_PLACE);
  if (count > s->passes_cap)
  {
    size_t cap = count > 2 * s->passes_cap ? count : 2 * s->passes_cap;
    uint16_t* grown = realloc(s->passes, sizeof(uint16_t) * cap);
    if (!grown)
      return PBVR_ERR_MEMORY;
    s->passes = grown;
    s->passes_cap = cap;
  }
  if (ctx->independent) /* each pass's count, ascending (pass_run sets each pass's stream) */
  {
    const pbvr_rng round = pbvr_rng_make(p->seed, key, PBVR_STREAM_ROUND);
    size_t j = 0;
    for (int r = p->first_pass; r < p->first_pass + R && j < count; ++r)
      for (uint32_t k = pbvr_pass_count(&round, n, r); k > 0 && j < count; --k)
        s->passes[j++] = (uint16_t)r;
  }
  else
  {
    for (size_t j = 0; j < count; ++j)
      s->passes[j] = pbvr_draw_pass(&rng, R);
    sort_passes(s->passes, count, s->pass_count, R); /* selection is per pass: group them */
  }
  w->tet = tet;
  for (int c = 0; c < 3; ++c)
    w->normal[c] = tet->gnorm > 0.0 ? (float)(-tet->g[c] / tet->gnorm) : 0.0f;
  w->smooth = p->point_gradients != NULL && p->compute_normals;
  for (int i = 0; i < 4 && w->smooth; ++i)
    for (int c = 0; c < 3; ++c)
      w->G[i][c] = p->point_gradients[3 * (size_t)w->ids[i] + (size_t)c];
  const pbvr_mesh* m = ctx->mesh;
  w->carried = m->carried != NULL;
  for (int i = 0; i < 4 && w->carried; ++i)
    w->C[i] = pbvr_read_value(m->carried, m->carried_type, (size_t)w->ids[i]);
  cell_fill f = { ctx, tet, key, count, N_in, s->passes, &rng, w, s, tally };
  method->fill(&f);
  return PBVR_OK;
}
