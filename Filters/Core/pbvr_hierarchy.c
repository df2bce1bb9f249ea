/* The hierarchy's nodes, their bins, and the estimate (pbvr_hierarchy.h). */
#include "pbvr_hierarchy.h"

#include "pbvr_alloc.h"
#include "pbvr_error.h"
#include "pbvr_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

void pbvr_hierarchy_free(pbvr_mesh_index* ix)
{
  free(ix->node_range);
  free(ix->node_box);
  free(ix->node_bins);
  ix->node_range = NULL;
  ix->node_box = NULL;
  ix->node_bins = NULL;
  ix->nnodes = 0;
}

static size_t chunks_of(const pbvr_mesh_index* ix)
{
  return (ix->ncells + PBVR_CHUNK - 1) / PBVR_CHUNK;
}

/* Node i's chunks: [first, end). */
static void node_chunks(const pbvr_mesh_index* ix, size_t i, size_t* first, size_t* end)
{
  const size_t nchunks = chunks_of(ix);
  *first = i * PBVR_NODE_CHUNKS;
  *end = *first + PBVR_NODE_CHUNKS < nchunks ? *first + PBVR_NODE_CHUNKS : nchunks;
}

static void unbin(pbvr_mesh_index* ix)
{
  ix->bins_lo = 1.0;
  ix->bins_hi = 0.0;
}

void pbvr_hierarchy_update_ranges(pbvr_mesh_index* ix)
{
  for (size_t i = 0; i < ix->nnodes; ++i)
  {
    size_t b0, b1;
    node_chunks(ix, i, &b0, &b1);
    float lo = INFINITY, hi = -INFINITY;
    for (size_t b = b0; b < b1; ++b)
    {
      lo = ix->chunk_range[2 * b] < lo ? ix->chunk_range[2 * b] : lo;
      hi = ix->chunk_range[2 * b + 1] > hi ? ix->chunk_range[2 * b + 1] : hi;
    }
    ix->node_range[2 * i] = lo;
    ix->node_range[2 * i + 1] = hi;
  }
  unbin(ix);
}

int pbvr_hierarchy_build(pbvr_mesh_index* ix)
{
  ix->nnodes = (chunks_of(ix) + PBVR_NODE_CHUNKS - 1) / PBVR_NODE_CHUNKS;
  const size_t n = ix->nnodes ? ix->nnodes : 1;
  ix->node_range = malloc(sizeof(float) * 2 * n);
  ix->node_box = malloc(sizeof(double) * 6 * n);
  if (!ix->node_range || !ix->node_box)
  {
    pbvr_hierarchy_free(ix);
    return PBVR_ERR_MEMORY;
  }
  for (size_t i = 0; i < ix->nnodes; ++i)
  {
    size_t b0, b1;
    node_chunks(ix, i, &b0, &b1);
    double* box = ix->node_box + 6 * i;
    for (int k = 0; k < 3; ++k)
    {
      box[k] = INFINITY;
      box[3 + k] = -INFINITY;
    }
    for (size_t b = b0; b < b1; ++b)
      for (int k = 0; k < 3; ++k)
      {
        const double* cb = ix->chunk_box + 6 * b;
        box[k] = cb[k] < box[k] ? cb[k] : box[k];
        box[3 + k] = cb[3 + k] > box[3 + k] ? cb[3 + k] : box[3 + k];
      }
  }
  pbvr_hierarchy_update_ranges(ix);
  return PBVR_OK;
}

/* ---- a cell's spread over the bins ---------------------------------------- */

/* The bins a value range covers: [k0, k1], and the range in bin units. */
typedef struct span
{
  int k0, k1;
  double x0, x1;
} span;

/* The span of [a, b] (clamped to the bins); 0 for a range or volume that
 * is not finite (a NaN value, a bad point): no volume binned. */
static int cell_span(const pbvr_mesh_index* ix, float a, float b, uint16_t volume, span* s)
{
  if (!isfinite(a) || !isfinite(b) || volume >= PBVR_VOLUME_INFINITE)
    return 0;
  const double w = (ix->bins_hi - ix->bins_lo) / PBVR_NODE_BINS;
  double x0 = ((double)a - ix->bins_lo) / w, x1 = ((double)b - ix->bins_lo) / w;
  x0 = x0 < 0.0 ? 0.0 : (x0 > PBVR_NODE_BINS ? PBVR_NODE_BINS : x0);
  x1 = x1 < 0.0 ? 0.0 : (x1 > PBVR_NODE_BINS ? PBVR_NODE_BINS : x1);
  s->x0 = x0;
  s->x1 = x1;
  s->k0 = x0 < PBVR_NODE_BINS ? (int)x0 : PBVR_NODE_BINS - 1;
  s->k1 = x1 < PBVR_NODE_BINS ? (int)x1 : PBVR_NODE_BINS - 1;
  return 1;
}

/* The fraction of the span in bin k (k0 <= k <= k1). */
static double span_fraction(const span* s, int k)
{
  if (s->k0 == s->k1)
    return 1.0;
  const double lo = s->x0 > k ? s->x0 : k, hi = s->x1 < k + 1 ? s->x1 : k + 1;
  return (hi - lo) / (s->x1 - s->x0);
}

static void bin_node(pbvr_mesh_index* ix, size_t i)
{
  double* bins = ix->node_bins + (size_t)PBVR_NODE_BINS * i;
  memset(bins, 0, sizeof(double) * PBVR_NODE_BINS);
  size_t b0, b1;
  node_chunks(ix, i, &b0, &b1);
  const size_t end = b1 * PBVR_CHUNK < ix->ncells ? b1 * PBVR_CHUNK : ix->ncells;
  for (size_t c = b0 * PBVR_CHUNK; c < end; ++c)
  {
    span s;
    if (!cell_span(ix, ix->cell_range[2 * c], ix->cell_range[2 * c + 1], ix->cell_volume[c], &s))
      continue;
    const double V = pbvr_volume_middle(ix->cell_volume[c]);
    for (int k = s.k0; k <= s.k1; ++k)
      bins[k] += V * span_fraction(&s, k);
  }
}

int pbvr_hierarchy_bin(pbvr_mesh_index* ix, double lo, double hi, int threads)
{
  if (!(lo < hi) || !isfinite(lo) || !isfinite(hi) || !ix->node_range || !ix->cell_volume)
    return PBVR_ERR_ARGUMENT;
  if (ix->node_bins && ix->bins_lo == lo && ix->bins_hi == hi)
    return PBVR_OK;
  if (!ix->node_bins)
    ix->node_bins = pbvr_alloc_large(sizeof(double) * PBVR_NODE_BINS * (ix->nnodes ? ix->nnodes : 1));
  if (!ix->node_bins)
    return PBVR_ERR_MEMORY;
  ix->bins_lo = lo;
  ix->bins_hi = hi;
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (size_t i = 0; i < ix->nnodes; ++i)
    bin_node(ix, i);
  return PBVR_OK;
}

/* ---- the estimate ---------------------------------------------------------- */

typedef struct estimate_context
{
  const pbvr_mesh* mesh;
  const pbvr_params* params;
  double side;                  /* the table's particle side l */
  double rho_bar[PBVR_NODE_BINS]; /* the mean of ρ over each bin */
} estimate_context;

static void mean_density_per_bin(estimate_context* e, const pbvr_density_table* t)
{
  const pbvr_mesh_index* ix = e->mesh->index;
  const double w = (ix->bins_hi - ix->bins_lo) / PBVR_NODE_BINS;
  const double inv = 1.0 / (t->range_max - t->range_min);
  for (int k = 0; k < PBVR_NODE_BINS; ++k)
  {
    const double s0 = (ix->bins_lo + k * w - t->range_min) * inv;
    const double s1 = (ix->bins_lo + (k + 1) * w - t->range_min) * inv;
    e->rho_bar[k] = t->n == 0 ? 0.0
                              : (pbvr_density_integral(t, s1) - pbvr_density_integral(t, s0)) / (s1 - s0);
  }
}

/* The single level of every point of the box, or INT32_MIN when it has more. */
static int box_level(const estimate_context* e, const double* box)
{
  const pbvr_sizing* z = e->params->sizing;
  if (!z)
    return 0;
  int coarsest, finest;
  pbvr_sizing_box_levels(z, e->side, box, &coarsest, &finest);
  return coarsest == finest ? coarsest : INT32_MIN;
}

/* Σ_k w_ck ρ̄_k of cell c (0 for a cell not binned). */
static double cell_mean_density(const estimate_context* e, size_t c)
{
  const pbvr_mesh_index* ix = e->mesh->index;
  span s;
  if (!cell_span(ix, ix->cell_range[2 * c], ix->cell_range[2 * c + 1], ix->cell_volume[c], &s))
    return 0.0;
  double sum = 0.0;
  for (int k = s.k0; k <= s.k1; ++k)
    sum += span_fraction(&s, k) * e->rho_bar[k];
  return sum;
}

/* Cell c's Ê_c, its points read for the view and its level; -1 for a
 * point id out of range. */
static double cell_estimate(const estimate_context* e, size_t c)
{
  const double rho = cell_mean_density(e, c);
  if (rho == 0.0)
    return 0.0;
  double v[4][3], S[4];
  if (!pbvr_mesh_cell(e->mesh, c, v, S))
    return -1.0;
  const pbvr_params* p = e->params;
  if (pbvr_planes_points_outside(p->view_planes, p->view_plane_count, (const double(*)[3])v))
    return 0.0;
  int level = 0;
  if (p->sizing)
  {
    double centroid[3];
    for (int k = 0; k < 3; ++k)
      centroid[k] = v[0][k] + 0.25 * ((v[1][k] - v[0][k]) + (v[2][k] - v[0][k]) + (v[3][k] - v[0][k]));
    level = pbvr_sizing_level(p->sizing, e->side, centroid);
  }
  return ldexp(pbvr_volume_middle(e->mesh->index->cell_volume[c]) * rho, level);
}

/* The bins of node i that its range covers, [*k0, *k1]; 0 when none. */
static int node_bin_range(const pbvr_mesh_index* ix, size_t i, int* k0, int* k1)
{
  span s;
  if (!cell_span(ix, ix->node_range[2 * i], ix->node_range[2 * i + 1], 0.0f, &s))
  {
    *k0 = 0; /* a NaN among its cells: every bin */
    *k1 = PBVR_NODE_BINS - 1;
    return 1;
  }
  *k0 = s.k0;
  *k1 = s.k1;
  return 1;
}

/* Node i's Σ Ê_c: whole from its bins, else chunk by chunk and cell by cell. */
static double node_estimate(const estimate_context* e, size_t i, int* bad)
{
  const pbvr_mesh_index* ix = e->mesh->index;
  const pbvr_params* p = e->params;
  const double* bins = ix->node_bins + (size_t)PBVR_NODE_BINS * i;
  int k0, k1;
  node_bin_range(ix, i, &k0, &k1);
  double binned = 0.0, rho_any = 0.0;
  for (int k = k0; k <= k1; ++k)
  {
    binned += bins[k] * e->rho_bar[k];
    rho_any += e->rho_bar[k];
  }
  if (rho_any == 0.0) /* every cell's Ê_c is 0 */
    return 0.0;
  const int viewed = p->view_planes && p->view_plane_count > 0;
  const double* box = ix->node_box + 6 * i;
  if (viewed && pbvr_planes_box_outside(p->view_planes, p->view_plane_count, box))
    return 0.0;
  const int level = box_level(e, box);
  if ((!viewed || pbvr_planes_box_inside(p->view_planes, p->view_plane_count, box)) &&
    level != INT32_MIN)
    return ldexp(binned, level);
  size_t b0, b1;
  node_chunks(ix, i, &b0, &b1);
  double sum = 0.0;
  for (size_t b = b0; b < b1; ++b)
  {
    if (viewed && pbvr_planes_box_outside(p->view_planes, p->view_plane_count, ix->chunk_box + 6 * b))
      continue;
    const size_t end = (b + 1) * PBVR_CHUNK < ix->ncells ? (b + 1) * PBVR_CHUNK : ix->ncells;
    for (size_t c = b * PBVR_CHUNK; c < end; ++c)
    {
      const double E = cell_estimate(e, c);
      if (E < 0.0)
        *bad = 1;
      else
        sum += E;
    }
  }
  return sum;
}

int pbvr_hierarchy_estimate(const pbvr_mesh* mesh, const pbvr_density_table* table,
  const pbvr_params* params, double* estimate)
{
  *estimate = 0.0;
  const pbvr_mesh_index* ix = mesh->index;
  if (!ix || !ix->node_bins || !(ix->bins_lo < ix->bins_hi) || ix->ncells != mesh->ncells ||
    (table->n > 0 && !(table->range_max > table->range_min)))
    return PBVR_ERR_ARGUMENT;
  if (table->n == 0 || ix->nnodes == 0)
    return PBVR_OK;
  estimate_context e;
  e.mesh = mesh;
  e.params = params;
  e.side = table->particle_side;
  mean_density_per_bin(&e, table);
  double* sums = malloc(sizeof(double) * ix->nnodes);
  if (!sums)
    return PBVR_ERR_MEMORY;
  int bad = 0;
  const int nthreads = params->threads > 0 ? params->threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 16) num_threads(nthreads) reduction(| : bad)
  for (size_t i = 0; i < ix->nnodes; ++i)
    sums[i] = node_estimate(&e, i, &bad);
  double total = 0.0; /* node by node, in order: the same for any thread count */
  for (size_t i = 0; i < ix->nnodes; ++i)
    total += sums[i];
  free(sums);
  *estimate = total * params->repeat_level;
  return bad ? PBVR_ERR_MESH : PBVR_OK;
}
