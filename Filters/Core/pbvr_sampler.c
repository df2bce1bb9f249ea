#include "pbvr_sampler.h"

#include "pbvr_alloc.h"

#include "pbvr_error.h"
#include "pbvr_exact.h"
#include "pbvr_montecarlo.h"
#include "pbvr_previous.h"
#include "pbvr_rejection.h"
#include "pbvr_rng.h"
#include "pbvr_tet.h"

#include <float.h>
#include <math.h>
#include <stdatomic.h>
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

/* The two layered methods: the paper's and independent passes (pbvr_layered.h). */
static int layered_method(pbvr_method m)
{
  return m == PBVR_LAYERED || m == PBVR_LAYERED_PAPER;
}

void pbvr_params_default(pbvr_params* p)
{
  memset(p, 0, sizeof(*p));
  p->method = PBVR_EXACT;
  p->repeat_level = 1;
  p->seed = 1;
  p->delta = 1.0 / 1024.0;
  p->samples = 64;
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

/* A pixel's size at depth d along the view. */
static double pixel_at_depth(const pbvr_sizing* z, double d)
{
  const double p = z->per_depth * d;
  return p > z->pixel ? p : z->pixel;
}

double pbvr_sizing_pixel(const pbvr_sizing* z, const double x[3])
{
  return pixel_at_depth(z, (x[0] - z->eye[0]) * z->dir[0] + (x[1] - z->eye[1]) * z->dir[1] +
      (x[2] - z->eye[2]) * z->dir[2]);
}

/* The level of side nearest p, clamped to the sizing's range. */
static int level_of_pixel(const pbvr_sizing* z, double l, double p)
{
  double j = nearbyint(2.0 * log2(l / p));
  if (!(j > z->level_min)) /* NaN too */
    return z->level_min;
  return j < z->level_max ? (int)j : z->level_max;
}

int pbvr_sizing_level(const pbvr_sizing* z, double l, const double centroid[3])
{
  return level_of_pixel(z, l, pbvr_sizing_pixel(z, centroid));
}

void pbvr_sizing_fit(pbvr_sizing* z, double l, const double box[6])
{
  double lo = INFINITY, hi = -INFINITY; /* the depths of the corners */
  for (int k = 0; k < 8; ++k)
  {
    double d = 0.0;
    for (int c = 0; c < 3; ++c)
      d += (box[(k >> c & 1) ? 3 + c : c] - z->eye[c]) * z->dir[c];
    lo = d < lo ? d : lo;
    hi = d > hi ? d : hi;
  }
  pbvr_sizing wide = *z;
  wide.level_min = -100000;
  wide.level_max = 100000;
  z->level_min = level_of_pixel(&wide, l, pixel_at_depth(z, hi)); /* far: the coarsest */
  z->level_max = level_of_pixel(&wide, l, pixel_at_depth(z, lo));
  if (z->level_max - z->level_min > 63)
    z->level_max = z->level_min + 63;
}

void pbvr_sizing_coarsen(pbvr_sizing* z, int levels)
{
  const double f = pow(2.0, 0.5 * levels);
  z->per_depth *= f;
  z->pixel *= f;
  z->level_min -= levels;
  z->level_max -= levels;
}

/* ---- one cell ------------------------------------------------------------ */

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
  size_t block;   /* cells per block (block_cells) */
  size_t buckets; /* output buckets: K R in pass order (K levels), 1 in cell order */
  atomic_int error; /* first error seen by any thread */
  atomic_int abort;
} run_context;

/* Per-thread scratch. */
typedef struct scratch
{
  pbvr_exact_piece* pieces;
  pbvr_exact_alias* alias;
  uint32_t* alias_work;
  uint32_t* inside; /* LAYERED: indices of the pre-generated particles in the cell */
  uint32_t* chosen_set; /* LAYERED, independent: N slots, the particles a pass chose */
  uint16_t* passes;
  size_t passes_cap;
  size_t* pass_count; /* R counters, for cells with many particles */
} scratch;

static int scratch_init(scratch* s, const run_context* ctx)
{
  memset(s, 0, sizeof(*s));
  size_t max_pieces = pbvr_exact_max_pieces(ctx->table);
  s->pieces = malloc(sizeof(pbvr_exact_piece) * max_pieces);
  s->alias = malloc(sizeof(pbvr_exact_alias) * max_pieces);
  s->alias_work = malloc(sizeof(uint32_t) * 2 * max_pieces);
  s->pass_count = malloc(sizeof(size_t) * (size_t)ctx->params->repeat_level);
  const int layered = layered_method(ctx->params->method) && ctx->params->pregen->N > 0;
  const int independent = layered && ctx->params->method == PBVR_LAYERED;
  if (layered)
    s->inside = malloc(sizeof(uint32_t) * ctx->params->pregen->N);
  if (independent)
    s->chosen_set = malloc(sizeof(uint32_t) * ctx->params->pregen->N);
  int ok = s->pieces && s->alias && s->alias_work && s->pass_count && (s->inside || !layered) &&
    (s->chosen_set || !independent);
  return ok ? PBVR_OK : PBVR_ERR_MEMORY;
}

static void scratch_free(scratch* s)
{
  free(s->pieces);
  free(s->alias);
  free(s->alias_work);
  free(s->inside);
  free(s->chosen_set);
  free(s->passes);
  free(s->pass_count);
}

/* 1 when cell c's values all lie outside the TF's support (so it makes no
 * particle whatever its shape); 0 otherwise, or when a point id is out of
 * range (load_cell reports that). */
static int culled(const run_context* ctx, size_t c)
{
  const pbvr_mesh* m = ctx->mesh;
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < 4; ++i)
  {
    int64_t id = m->tets[4 * c + (size_t)i];
    if (id < 0 || (uint64_t)id >= m->npoints)
      return 0;
    double S = (pbvr_read_value(m->scalars, m->scalars_type, (size_t)id) - ctx->table->range_min) *
      ctx->inv_width;
    if (isnan(S))
      return 0; /* an invalid cell, counted as such */
    lo = S < lo ? S : lo;
    hi = S > hi ? S : hi;
  }
  return hi <= ctx->support_lo || lo >= ctx->support_hi;
}

/* 1 when the point (x, y, z) lies outside the plane pl (a x + b y + c z + d < 0). */
static inline int below(const double* pl, double x, double y, double z)
{
  return pl[0] * x + pl[1] * y + pl[2] * z + pl[3] < 0.0;
}

/* 1 when cell c's four points all lie outside one view plane; 0 otherwise,
 * or when a point id is out of range (load_cell reports that). */
static int outside_view(const run_context* ctx, size_t c)
{
  double v[4][3], S[4];
  if (!pbvr_mesh_cell(ctx->mesh, c, v, S))
    return 0;
  const pbvr_params* p = ctx->params;
  for (int j = 0; j < p->view_plane_count; ++j)
  {
    const double* pl = p->view_planes + 4 * j;
    if (below(pl, v[0][0], v[0][1], v[0][2]) && below(pl, v[1][0], v[1][1], v[1][2]) &&
      below(pl, v[2][0], v[2][1], v[2][2]) && below(pl, v[3][0], v[3][1], v[3][2]))
      return 1;
  }
  return 0;
}

/* 1 when the box (min x y z, max x y z) lies outside one view plane: its
 * corner farthest along the plane's normal does (rounding is monotonic, so
 * every point of the box's cells then does too, by outside_view's test). */
static int box_outside_view(const run_context* ctx, const double* box)
{
  const pbvr_params* p = ctx->params;
  for (int j = 0; j < p->view_plane_count; ++j)
  {
    const double* pl = p->view_planes + 4 * j;
    if (below(pl, pl[0] >= 0.0 ? box[3] : box[0], pl[1] >= 0.0 ? box[4] : box[1],
          pl[2] >= 0.0 ? box[5] : box[2]))
      return 1;
  }
  return 0;
}

/* 1 when the index says the range [lo, hi] lies surely outside the support. */
static int surely_culled(const run_context* ctx, const float* range)
{
  return range[1] < ctx->surely_lo || range[0] > ctx->surely_hi;
}

/* The culling thresholds of the index in data units: the support's ends
 * moved outward by far more than the rounding of the normalisation, so a
 * cell the index culls is one the exact test culls too. */
static void set_surely(run_context* ctx)
{
  const pbvr_density_table* t = ctx->table;
  double width = t->range_max - t->range_min;
  double lo = t->range_min + ctx->support_lo * width;
  double hi = t->range_min + ctx->support_hi * width;
  double margin_lo = 1e-6 * width + 1e-9 * (fabs(t->range_min) + fabs(lo));
  double margin_hi = 1e-6 * width + 1e-9 * (fabs(t->range_min) + fabs(hi));
  /* A float at or beyond the double threshold, then one float step more. */
  float flo = (float)(lo - margin_lo), fhi = (float)(hi + margin_hi);
  ctx->surely_lo = isinf(lo) ? -INFINITY : nextafterf(flo, -INFINITY);
  ctx->surely_hi = isinf(hi) ? INFINITY : nextafterf(fhi, INFINITY);
  if (!ctx->cull)
  {
    ctx->surely_lo = -INFINITY;
    ctx->surely_hi = INFINITY;
  }
}

/* Loads cell c; returns 0 when a point id is out of range. */
static int load_cell(const run_context* ctx, size_t c, pbvr_tet* tet, uint64_t* key)
{
  double v[4][3], S[4];
  *key = 0;
  if (!pbvr_mesh_cell(ctx->mesh, c, v, S))
    return 0;
  pbvr_tet_setup(tet, v, S, ctx->table->range_min, ctx->inv_width);
  const pbvr_mesh* m = ctx->mesh;
  if (m->cell_keys)
    *key = m->cell_keys[c];
  else if (m->index)
  {
    const int64_t* ids = m->tets + 4 * c;
    const uint64_t h[4] = { m->index->point_keys[ids[0]], m->index->point_keys[ids[1]],
      m->index->point_keys[ids[2]], m->index->point_keys[ids[3]] };
    *key = pbvr_cell_key(h);
  }
  else
    *key = pbvr_cell_key_from_points(v);
  return 1;
}

/* With sizing: the cell's level, from level_min (0 without sizing). */
static int cell_level(const run_context* ctx, const pbvr_tet* tet)
{
  const pbvr_sizing* z = ctx->params->sizing;
  if (!z)
    return 0;
  double centroid[3];
  for (int c = 0; c < 3; ++c)
    centroid[c] = tet->v0[c] + 0.25 * (tet->p[1][c] + tet->p[2][c] + tet->p[3][c]);
  return pbvr_sizing_level(z, ctx->table->particle_side, centroid) - z->level_min;
}

static int layered_single_point(const pbvr_tet* tet, const pbvr_params* p)
{
  return tet->status == PBVR_TET_FLAT || !(tet->d[3] >= p->delta);
}

/* The expected count per pass of one cell (the count stream may be used). */
static double cell_expected(const run_context* ctx, const pbvr_tet* tet, pbvr_rng* rng,
  scratch* s, int* delta_cell, size_t* N_in_out)
{
  const pbvr_params* p = ctx->params;
  *delta_cell = 0;
  *N_in_out = 0;
  if (tet->status == PBVR_TET_INVALID || tet->status == PBVR_TET_ZERO_VOLUME ||
    ctx->table->n == 0)
    return 0.0;
  switch (p->method)
  {
    case PBVR_EXACT:
      return pbvr_exact_count(ctx->table, tet, s->pieces);
    case PBVR_LAYERED:
    case PBVR_LAYERED_PAPER:
    {
      if (layered_single_point(tet, p))
      {
        *delta_cell = 1;
        return pbvr_previous_count(ctx->table, tet);
      }
      pbvr_layered_cell cell;
      pbvr_layered_fit(p->pregen, tet, &cell);
      *N_in_out = pbvr_layered_count_inside(p->pregen, &cell);
      return pbvr_layered_count(p->pregen, &cell, *N_in_out);
    }
    case PBVR_MONTECARLO:
      return pbvr_montecarlo_count(ctx->table, tet, p->samples, rng);
    default:
      return pbvr_previous_count(ctx->table, tet);
  }
}

/* floor(R n) plus a Bernoulli draw of the fraction. */
static uint64_t round_count(double total, pbvr_rng* rng)
{
  double f = floor(total);
  return (uint64_t)f + (pbvr_rng_uniform(rng) < total - f ? 1u : 0u);
}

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

typedef struct cell_tallies
{
  size_t shortage, fallbacks;
} cell_tallies;

typedef struct writer
{
  pbvr_particles* out;
  size_t* next; /* per bucket (a level's pass, or one for cell order): where the next goes */
  int by_pass;
  size_t base; /* the cell's level's first bucket */
  const pbvr_tet* tet;
  double range_min, width;
  float normal[3];
} writer;

static void emit(writer* w, const double x[3], double s, uint16_t pass)
{
  size_t i = w->next[w->by_pass ? w->base + pass : 0]++;
  for (int c = 0; c < 3; ++c)
    w->out->xyz[3 * i + (size_t)c] = (float)(w->tet->v0[c] + x[c]);
  /* Data values beyond float32's range are written as its largest. */
  double value = w->range_min + s * w->width;
  w->out->scalar[i] = (float)(value > FLT_MAX ? FLT_MAX : (value < -FLT_MAX ? -FLT_MAX : value));
  w->out->pass[i] = pass;
  if (w->out->normal)
    for (int c = 0; c < 3; ++c)
      w->out->normal[3 * i + (size_t)c] = w->normal[c];
}

/* One particle by rejection, or exactly when rejection gives up. */
static void draw_by_rejection(const run_context* ctx, const pbvr_tet* tet, double rho_max,
  pbvr_rng* rng, scratch* s, size_t* npieces, cell_tallies* tally, double x[3], double* v)
{
  if (pbvr_rejection_draw(ctx->table, tet, rho_max, rng, x, v))
    return;
  if (*npieces == 0)
    *npieces = pbvr_exact_pieces(ctx->table, tet, s->pieces);
  pbvr_exact_draw(tet, s->pieces, *npieces, NULL, rng, x, v);
  ++tally->fallbacks;
}

/* Selection of `take` of the N_in pre-generated particles inside the cell,
 * without replacement, mapped back to the cell. Few of many are picked by
 * rejection from the slab (uniform in the slab, kept if inside and not yet
 * chosen: a uniform subset, at an expected take (hi - lo) / N_in tests);
 * otherwise the inside list is built once per cell and a partial
 * Fisher-Yates shuffle picks from it. The shuffle draws a uniform subset
 * from the list in any order, so the passes can share the list as the
 * previous pass left it. */
#define PBVR_PICK_BY_REJECTION 64
static void layered_select(const pbvr_params* p, const pbvr_layered_cell* cell, size_t N_in,
  size_t take, scratch* s, int* list_built, pbvr_rng* rng, const pbvr_tet* tet, writer* w,
  uint16_t pass)
{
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
        i = (uint32_t)cell->lo + pbvr_rng_below(rng, span);
        fresh = pbvr_layered_contains(p->pregen, cell, i);
        for (size_t q = 0; q < j && fresh; ++q)
          fresh = chosen[q] != i;
      } while (!fresh);
      chosen[j] = i;
      pbvr_layered_to_local(p->pregen, cell, i, x);
      emit(w, x, pbvr_tet_scalar(tet, x), pass);
    }
    return;
  }
  if (!*list_built)
  {
    pbvr_layered_insert(p->pregen, cell, s->inside);
    *list_built = 1;
  }
  pbvr_rng_choose(rng, s->inside, N_in, take);
  for (size_t j = 0; j < take; ++j)
  {
    pbvr_layered_to_local(p->pregen, cell, s->inside[j], x);
    emit(w, x, pbvr_tet_scalar(tet, x), pass);
  }
}

/* A particle's pass: the first draws of the cell's placement stream, one per
 * particle, made again by the counting pass to place the output by pass. */
static uint16_t draw_pass(pbvr_rng* place, int R)
{
  return (uint16_t)pbvr_rng_below(place, (uint32_t)R);
}

static int fill_cell(const run_context* ctx, const pbvr_tet* tet, uint64_t key, size_t count,
  size_t N_in, writer* w, scratch* s, cell_tallies* tally)
{
  const pbvr_params* p = ctx->params;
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
  for (size_t j = 0; j < count; ++j)
    s->passes[j] = draw_pass(&rng, R);
  const int layered = layered_method(p->method);
  if (layered) /* selection is per pass: group the passes */
    sort_passes(s->passes, count, s->pass_count, R);

  w->tet = tet;
  for (int c = 0; c < 3; ++c)
    w->normal[c] = tet->gnorm > 0.0 ? (float)(-tet->g[c] / tet->gnorm) : 0.0f;

  size_t npieces = 0;
  double rho_max = 0.0;
  int single_point = layered && layered_single_point(tet, p);
  if (p->method == PBVR_MONTECARLO || single_point || (layered && tet->status == PBVR_TET_OK))
    rho_max = pbvr_density_max(ctx->table, tet->t0, tet->t0 + tet->d[3]);
  const pbvr_exact_alias* alias = NULL;
  if (p->method == PBVR_EXACT)
  {
    npieces = pbvr_exact_pieces(ctx->table, tet, s->pieces);
    if (npieces > 1 && count >= 4) /* the table costs about one search over the pieces */
    {
      pbvr_exact_alias_build(s->pieces, npieces, s->alias, s->alias_work);
      alias = s->alias;
    }
  }
  pbvr_metropolis chain;
  if (p->method == PBVR_METROPOLIS)
    pbvr_metropolis_start(&chain, ctx->table, tet, &rng);
  pbvr_layered_cell cell;
  int shortage = 0, list_built = 0;
  if (layered && !single_point)
    pbvr_layered_fit(p->pregen, tet, &cell);

  double x[3], v;
  for (size_t run = 0; run < count;)
  {
    uint16_t pass = s->passes[run];
    size_t k = 0; /* particles in this pass */
    while (run + k < count && s->passes[run + k] == pass)
      ++k;
    run += k;
    switch (p->method)
    {
      case PBVR_EXACT:
        for (size_t j = 0; j < k; ++j)
        {
          pbvr_exact_draw(tet, s->pieces, npieces, alias, &rng, x, &v);
          emit(w, x, v, pass);
        }
        break;
      case PBVR_PREVIOUS:
        for (size_t j = 0; j < k; ++j)
        {
          pbvr_tet_uniform_point(tet, &rng, x);
          emit(w, x, pbvr_tet_scalar(tet, x), pass);
        }
        break;
      case PBVR_METROPOLIS:
        for (size_t j = 0; j < k; ++j)
        {
          pbvr_metropolis_step(&chain, tet, &rng);
          emit(w, chain.x, pbvr_tet_scalar(tet, chain.x), pass);
        }
        break;
      case PBVR_LAYERED:
      case PBVR_LAYERED_PAPER:
        if (!single_point && p->method == PBVR_LAYERED)
        {
          /* this pass's own Cranley-Patterson rotation of the box */
          pbvr_layered_shift r = pbvr_layered_pass_shift(p->seed, key, pass);
          size_t got = pbvr_layered_choose_shifted(
            p->pregen, &cell, &r, k, N_in, &rng, s->inside, s->chosen_set);
          for (size_t j = 0; j < got; ++j)
          {
            double q[3];
            pbvr_layered_shifted(p->pregen, &r, s->inside[j], q);
            pbvr_layered_box_to_local(&cell, q, x);
            emit(w, x, pbvr_tet_scalar(tet, x), pass);
          }
          shortage |= got < k;
          for (size_t j = got; j < k; ++j) /* the shortage: rejection sampling */
          {
            draw_by_rejection(ctx, tet, rho_max, &rng, s, &npieces, tally, x, &v);
            emit(w, x, v, pass);
          }
          break;
        }
        if (!single_point)
        {
          size_t take = k < N_in ? k : N_in;
          layered_select(p, &cell, N_in, take, s, &list_built, &rng, tet, w, pass);
          shortage |= k > N_in;
          for (size_t j = take; j < k; ++j) /* the shortage: rejection sampling */
          {
            draw_by_rejection(ctx, tet, rho_max, &rng, s, &npieces, tally, x, &v);
            emit(w, x, v, pass);
          }
          break;
        }
        /* a thin cell is placed by rejection, as MONTECARLO's are */
        /* fall through */
      default: /* MONTECARLO */
        for (size_t j = 0; j < k; ++j)
        {
          draw_by_rejection(ctx, tet, rho_max, &rng, s, &npieces, tally, x, &v);
          emit(w, x, v, pass);
        }
        break;
    }
  }
  tally->shortage += (size_t)shortage;
  return PBVR_OK;
}

/* ---- the two passes ---------------------------------------------------- */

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
  size_t particles, flat, zero_volume, invalid, delta, shortage, fallbacks, culled, outside;
} block_sums;

static int validate(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p)
{
  if (!mesh || !table || !p || p->repeat_level < 1 || p->repeat_level > 65535 ||
    !(p->delta >= 0.0) || (int)p->method < 0 || (int)p->method >= PBVR_METHOD_COUNT ||
    (p->method == PBVR_MONTECARLO && p->samples < 1) || p->threads < 0 ||
    (p->order != PBVR_ORDER_PASS && p->order != PBVR_ORDER_CELL) || p->view_plane_count < 0 ||
    (p->view_plane_count > 0 && !p->view_planes))
    return PBVR_ERR_ARGUMENT;
  const pbvr_sizing* z = p->sizing;
  if (z && (z->level_max < z->level_min || z->level_max - z->level_min >= 64 ||
             !(z->pixel > 0.0) || !(z->per_depth >= 0.0) || !isfinite(z->pixel) ||
             !isfinite(z->per_depth) || !(table->particle_side > 0.0)))
    return PBVR_ERR_ARGUMENT;
  if (mesh->ncells > 0 && (!mesh->tets || !mesh->points || !mesh->scalars))
    return PBVR_ERR_ARGUMENT;
  if (table->n > 0 && !(table->range_max > table->range_min))
    return PBVR_ERR_ARGUMENT;
  if (layered_method(p->method) &&
    (!p->pregen || (table->n > 0 && table->M > 0.0 && p->pregen->N == 0)))
    return PBVR_ERR_NO_PREGEN;
  return PBVR_OK;
}

/* Cells c .. c + n - 1 make nothing: their n_in and counts (where not NULL) are 0. */
static void no_particles(uint32_t* n_in, uint32_t* counts, size_t c, size_t n)
{
  if (n_in)
    memset(n_in + c, 0, sizeof(uint32_t) * n);
  if (counts)
    memset(counts + c, 0, sizeof(uint32_t) * n);
}

/* Counting pass: counts[c] (if not NULL), per-block sums, and (if not NULL)
 * hist[b R + r], the particles of block b in pass r. */
static int counting_pass(run_context* ctx, uint32_t* counts, uint32_t* n_in, size_t* hist,
  block_sums* blocks, size_t nblocks)
{
  const size_t B = ctx->block;
  const pbvr_params* p = ctx->params;
  size_t ncells = ctx->mesh->ncells;
  size_t done = 0;
  int threads = p->threads;
  const int viewed = p->view_planes && p->view_plane_count > 0;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads())
  {
    scratch s;
    int err = scratch_init(&s, ctx);
    if (err != PBVR_OK)
      set_error(ctx, err);
#pragma omp barrier
#pragma omp for schedule(dynamic, 1)
    for (size_t b = 0; b < nblocks; ++b)
    {
      if (stopped(ctx))
        continue;
      block_sums sum;
      memset(&sum, 0, sizeof(sum));
      size_t end = (b + 1) * B < ncells ? (b + 1) * B : ncells;
      const pbvr_mesh_index* ix = ctx->mesh->index;
      size_t* h = hist ? hist + b * ctx->buckets : NULL;
      if (h)
        memset(h, 0, sizeof(size_t) * ctx->buckets);
      for (size_t c = b * B; c < end; ++c)
      {
        if (ix && c % PBVR_CHUNK == 0 && surely_culled(ctx, ix->chunk_range + 2 * (c / PBVR_CHUNK)))
        {
          /* A whole chunk (blocks are whole chunks). */
          size_t n = end - c < PBVR_CHUNK ? end - c : PBVR_CHUNK;
          sum.culled += n;
          no_particles(n_in, counts, c, n);
          c += n - 1;
          continue;
        }
        if (viewed && ix && c % PBVR_CHUNK == 0 && box_outside_view(ctx, ix->chunk_box + 6 * (c / PBVR_CHUNK)))
        {
          /* A whole chunk outside the view: its cells are counted as
           * without the index (culled by the TF first, then outside). */
          size_t n = end - c < PBVR_CHUNK ? end - c : PBVR_CHUNK;
          for (size_t i = c; i < c + n; ++i)
          {
            if (ctx->cull && (surely_culled(ctx, ix->cell_range + 2 * i) || culled(ctx, i)))
              sum.culled++;
            else
              sum.outside++;
          }
          no_particles(n_in, counts, c, n);
          c += n - 1;
          continue;
        }
        if (ctx->cull && ((ix && surely_culled(ctx, ix->cell_range + 2 * c)) || culled(ctx, c)))
        {
          sum.culled++;
          no_particles(n_in, counts, c, 1);
          continue;
        }
        if (viewed && outside_view(ctx, c))
        {
          sum.outside++;
          no_particles(n_in, counts, c, 1);
          continue;
        }
        pbvr_tet tet;
        uint64_t key;
        if (!load_cell(ctx, c, &tet, &key))
        {
          set_error(ctx, PBVR_ERR_MESH);
          break;
        }
        sum.flat += tet.status == PBVR_TET_FLAT;
        sum.zero_volume += tet.status == PBVR_TET_ZERO_VOLUME;
        sum.invalid += tet.status == PBVR_TET_INVALID;
        pbvr_rng rng = pbvr_rng_make(p->seed, key, PBVR_STREAM_COUNT);
        int delta_cell;
        size_t N_in;
        double n = cell_expected(ctx, &tet, &rng, &s, &delta_cell, &N_in);
        const int level = cell_level(ctx, &tet);
        if (p->sizing) /* ρ_j = 2^j ρ, exactly */
          n = ldexp(n, level + p->sizing->level_min);
        if (n_in)
          n_in[c] = (uint32_t)N_in;
        double total = n * p->repeat_level;
        sum.delta += (size_t)delta_cell;
        sum.estimate += total;
        if (!(total < 4294967295.0))
        {
          set_error(ctx, PBVR_ERR_TOO_MANY);
          break;
        }
        uint64_t k = round_count(total, &rng);
        sum.particles += k;
        if (h && k > 0 && ctx->buckets == 1)
          h[0] += k;
        else if (h && k > 0)
        {
          pbvr_rng place = pbvr_rng_make(p->seed, key, PBVR_STREAM_PLACE);
          size_t* hl = h + (size_t)level * (size_t)p->repeat_level;
          for (uint64_t j = 0; j < k; ++j)
            ++hl[draw_pass(&place, p->repeat_level)];
        }
        if (counts)
          counts[c] = (uint32_t)k;
      }
      blocks[b] = sum;
      size_t finished;
#pragma omp atomic capture
      finished = ++done;
      if (omp_get_thread_num() == 0 && report(ctx, 0.5 * (double)finished / (double)nblocks))
        request_abort(ctx);
    }
    /* The loop's barrier has passed: the calling thread reports the end of
     * the pass, so the callback is called (and can abort) even when other
     * threads took every block. */
    if (omp_get_thread_num() == 0 && !stopped(ctx) && report(ctx, 0.5))
      request_abort(ctx);
    scratch_free(&s);
  }
  return atomic_load(&ctx->abort) ? PBVR_ERR_ABORTED : atomic_load(&ctx->error);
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
  }
}

static int run(const pbvr_mesh* mesh, const pbvr_density_table* table, const pbvr_params* p,
  pbvr_particles* out, pbvr_stats* st)
{
  memset(st, 0, sizeof(*st));
  if (out)
    memset(out, 0, sizeof(*out));
  int err = validate(mesh, table, p);
  if (err != PBVR_OK)
    return err;
  run_context ctx;
  ctx.mesh = mesh;
  ctx.table = table;
  ctx.params = p;
  ctx.inv_width = 0.0;
  atomic_init(&ctx.error, PBVR_OK);
  atomic_init(&ctx.abort, 0);
  if (table->range_max > table->range_min) /* also for an empty table: cells are classified */
    ctx.inv_width = 1.0 / (table->range_max - table->range_min);
  ctx.cull = 0;
  ctx.support_lo = -INFINITY;
  ctx.support_hi = INFINITY;
  if (ctx.inv_width > 0.0)
    ctx.cull = pbvr_density_support(table, &ctx.support_lo, &ctx.support_hi);
  size_t ncells = mesh->ncells;
  set_surely(&ctx);
  if (mesh->index && (mesh->index->ncells != mesh->ncells || mesh->index->npoints != mesh->npoints))
    return PBVR_ERR_ARGUMENT;
  const int R = p->repeat_level;
  const int by_pass = p->order == PBVR_ORDER_PASS;
  const size_t K = p->sizing ? (size_t)(p->sizing->level_max - p->sizing->level_min + 1) : 1;
  ctx.buckets = by_pass ? K * (size_t)R : 1;
  ctx.block = block_cells(ncells, (int)ctx.buckets);
  const size_t B = ctx.block;
  size_t nblocks = (ncells + B - 1) / B;
  block_sums* blocks = calloc(nblocks ? nblocks : 1, sizeof(block_sums));
  uint32_t* counts = out ? pbvr_alloc_large(sizeof(uint32_t) * (ncells ? ncells : 1)) : NULL;
  uint32_t* n_in = out && layered_method(p->method)
    ? pbvr_alloc_large(sizeof(uint32_t) * (ncells ? ncells : 1)) : NULL;
  /* hist[b buckets + r]: block b's particles in bucket r; then where they start. */
  size_t* hist = out ? malloc(sizeof(size_t) * (nblocks ? nblocks : 1) * ctx.buckets) : NULL;
  if (!blocks || (out && (!counts || !hist || (layered_method(p->method) && !n_in))))
  {
    err = PBVR_ERR_MEMORY;
    goto done;
  }

  double t0 = omp_get_wtime();
  err = counting_pass(&ctx, counts, n_in, hist, blocks, nblocks);
  add_sums(st, blocks, nblocks);
  st->count_seconds = omp_get_wtime() - t0;
  if (err == PBVR_OK && out && p->max_particles > 0 && st->particles > p->max_particles)
    err = PBVR_ERR_TOO_MANY;
  if (err != PBVR_OK || !out)
    goto done;

  /* The output is in pass order (level by level with sizing), and within a
   * pass in block order: each block's particles of bucket r start after all
   * earlier buckets' and after the earlier blocks' of bucket r (an
   * exclusive scan, bucket by bucket). */
  size_t n = st->particles;
  size_t alloc = n ? n : 1;
  out->xyz = pbvr_alloc_large(sizeof(float) * 3 * alloc);
  out->scalar = pbvr_alloc_large(sizeof(float) * alloc);
  out->pass = pbvr_alloc_large(sizeof(uint16_t) * alloc);
  out->normal = p->compute_normals ? pbvr_alloc_large(sizeof(float) * 3 * alloc) : NULL;
  out->pass_offsets = by_pass ? malloc(sizeof(size_t) * (ctx.buckets + 1)) : NULL;
  if (!out->xyz || !out->scalar || !out->pass || (by_pass && !out->pass_offsets) ||
    (p->compute_normals && !out->normal))
  {
    pbvr_particles_free(out);
    err = PBVR_ERR_MEMORY;
    goto done;
  }
  out->count = n;
  size_t start = 0;
  for (size_t r = 0; r < ctx.buckets; ++r)
  {
    if (by_pass)
      out->pass_offsets[r] = start;
    for (size_t b = 0; b < nblocks; ++b)
    {
      size_t k = hist[b * ctx.buckets + r];
      hist[b * ctx.buckets + r] = start;
      start += k;
    }
  }
  if (by_pass)
    out->pass_offsets[ctx.buckets] = start;

  double t1 = omp_get_wtime();
  size_t finished_blocks = 0;
  size_t shortage = 0, fallbacks = 0;
  int threads = p->threads;
#pragma omp parallel num_threads(threads > 0 ? threads : omp_get_max_threads()) \
  reduction(+ : shortage, fallbacks)
  {
    scratch s;
    int serr = scratch_init(&s, &ctx);
    if (serr != PBVR_OK)
      set_error(&ctx, serr);
#pragma omp barrier
#pragma omp for schedule(dynamic, 1)
    for (size_t b = 0; b < nblocks; ++b)
    {
      if (stopped(&ctx))
        continue;
      writer w = { out, hist + b * ctx.buckets, by_pass, 0, NULL, table->range_min,
        table->range_max - table->range_min, { 0.0f, 0.0f, 0.0f } };
      cell_tallies tally = { 0, 0 };
      size_t end = (b + 1) * B < ncells ? (b + 1) * B : ncells;
      if (blocks[b].particles == 0) /* nothing to write: skip its cells */
        end = b * B;
      for (size_t c = b * B; c < end; ++c)
      {
        if (counts[c] == 0)
          continue;
        pbvr_tet tet;
        uint64_t key;
        load_cell(&ctx, c, &tet, &key); /* ids were checked by the counting pass */
        w.base = (size_t)cell_level(&ctx, &tet) * (size_t)R;
        int cerr = fill_cell(&ctx, &tet, key, counts[c], n_in ? n_in[c] : 0, &w, &s, &tally);
        if (cerr != PBVR_OK)
        {
          set_error(&ctx, cerr);
          break;
        }
      }
      shortage += tally.shortage;
      fallbacks += tally.fallbacks;
      size_t finished;
#pragma omp atomic capture
      finished = ++finished_blocks;
      if (omp_get_thread_num() == 0 &&
        report(&ctx, 0.5 + 0.5 * (double)finished / (double)nblocks))
        request_abort(&ctx);
    }
    if (omp_get_thread_num() == 0 && !stopped(&ctx) && report(&ctx, 1.0))
      request_abort(&ctx);
    scratch_free(&s);
  }
  st->cells_shortage = shortage;
  st->rejection_fallbacks = fallbacks;
  st->fill_seconds = omp_get_wtime() - t1;
  err = atomic_load(&ctx.abort) ? PBVR_ERR_ABORTED : atomic_load(&ctx.error);
  if (err != PBVR_OK)
    pbvr_particles_free(out);
done:
  free(blocks);
  free(counts);
  free(n_in);
  free(hist);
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
