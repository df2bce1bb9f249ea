/* Which cells make nothing, before their geometry is read (pbvr_cells.h).
 *
 * A cell whose four values all lie outside the TF's support has ρ = 0 over
 * it (ρ is linear in s between the table's knots, and zero outside the
 * support): culled. A cell whose four points all lie outside one view plane
 * is not seen: outside. With the mesh's index (pbvr_mesh.h), a chunk whose
 * float value range lies surely outside the support is culled whole, and a
 * chunk whose box lies outside a view plane has every cell outside unless
 * the TF culls it first, and a chunk whose box lies inside every plane has
 * no cell outside; the surely-culled and surely-kept tests on a cell's
 * float range spare the exact test of its four values but near the
 * support's ends. The classes, and so the statistics, are those of a run
 * without the index, bit for bit.
 */
#include "pbvr_cells.h"
#include "pbvr_view.h"

#include <math.h>

/* 1 when the index says the range [lo, hi] lies surely outside the support. */
static int surely_culled(const run_context* ctx, const float* range)
{
  return range[1] < ctx->surely_lo || range[0] > ctx->surely_hi;
}

/* 1 when the index says cell values in `range` surely reach into the
 * support: the largest value is above the float below range[1] (floats
 * rounded outward are the nearest ones), the least below the float above
 * range[0]. */
static int surely_kept(const run_context* ctx, const float* range)
{
  return (double)nextafterf(range[1], -INFINITY) > ctx->kept_lo &&
    (double)nextafterf(range[0], INFINITY) < ctx->kept_hi;
}

/* The culling thresholds of the index in data units: the support's ends
 * moved outward (culled) or inward (kept) by far more than the rounding of
 * the normalisation, so a cell the index culls or keeps is one the exact
 * test culls or keeps too. */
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
  ctx->kept_lo = isinf(lo) ? -INFINITY : lo + margin_lo;
  ctx->kept_hi = isinf(hi) ? INFINITY : hi - margin_hi;
  if (!ctx->cull)
  {
    ctx->surely_lo = -INFINITY;
    ctx->surely_hi = INFINITY;
  }
}

void pbvr_classify_init(run_context* ctx)
{
  ctx->cull = 0;
  ctx->support_lo = -INFINITY;
  ctx->support_hi = INFINITY;
  if (ctx->inv_width > 0.0)
    ctx->cull = pbvr_density_support(ctx->table, &ctx->support_lo, &ctx->support_hi);
  set_surely(ctx);
}

/* 1 when cell c's values all lie outside the TF's support (so it makes no
 * particle whatever its shape); 0 otherwise, or when a point id is out of
 * range (pbvr_cell_load reports that). */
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

/* 1 when cell c's four points all lie outside one view plane; 0 otherwise,
 * or when a point id is out of range (pbvr_cell_load reports that). */
static int outside_view(const run_context* ctx, size_t c)
{
  double v[4][3], S[4];
  if (!pbvr_mesh_cell(ctx->mesh, c, v, S))
    return 0;
  const pbvr_params* p = ctx->params;
  return pbvr_planes_points_outside(p->view_planes, p->view_plane_count, (const double(*)[3])v);
}

cell_class pbvr_classify_chunk(const run_context* ctx, size_t c, chunk_view* view)
{
  const pbvr_mesh_index* ix = ctx->mesh->index;
  const double* box = ix->chunk_box + 6 * (c / PBVR_CHUNK);
  const pbvr_params* p = ctx->params;
  *view = CHUNK_CROSSES;
  if (surely_culled(ctx, ix->chunk_range + 2 * (c / PBVR_CHUNK)))
    return CELL_CULLED;
  if (ctx->region && pbvr_region_box_elsewhere(ctx->region, box))
    return CELL_ELSEWHERE;
  if (ctx->viewed && pbvr_planes_box_outside(p->view_planes, p->view_plane_count, box))
  {
    *view = CHUNK_OUTSIDE;
    return CELL_OUTSIDE;
  }
  if (ctx->viewed && pbvr_planes_box_inside(p->view_planes, p->view_plane_count, box))
    *view = CHUNK_INSIDE;
  return CELL_KEPT;
}

int pbvr_cell_elsewhere(const run_context* ctx, size_t c)
{
  double v[4][3], S[4];
  return pbvr_mesh_cell(ctx->mesh, c, v, S) &&
    pbvr_region_points_elsewhere(ctx->region, (const double(*)[3])v, 4);
}

/* Whether the TF culls cell c: from the index's float range where it is
 * sure either way, else by the exact test of its values. */
static int cell_culled(const run_context* ctx, size_t c)
{
  const pbvr_mesh_index* ix = ctx->mesh->index;
  if (!ix)
    return culled(ctx, c);
  const float* range = ix->cell_range + 2 * c;
  if (surely_culled(ctx, range))
    return 1;
  return !surely_kept(ctx, range) && culled(ctx, c);
}

cell_class pbvr_classify_cell(const run_context* ctx, size_t c, chunk_view view)
{
  /* The TF first: a cell both culled and outside the view is culled. */
  if (ctx->cull && cell_culled(ctx, c))
    return CELL_CULLED;
  if (view == CHUNK_OUTSIDE || (ctx->viewed && view != CHUNK_INSIDE && outside_view(ctx, c)))
    return CELL_OUTSIDE;
  return CELL_KEPT;
}
