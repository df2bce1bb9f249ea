/* Thinning (pbvr_sampler.h, params.thinning): a kept cell whose bound says
 * it makes no particle in any pass of the run is left out before its tet
 * is set up.
 *
 * The bound. n <= V max ρ over the cell's values for the bounded methods
 * (an integral, a mean or a point value of ρ over the cell, times V), and
 * with sizing n is that times 2^j, j <= the finest level of the chunk's box
 * (levels fall with depth, and the box's nearest corner is at least as
 * near as the cell's centroid). The index holds V rounded up (16 bits) and the
 * values' range rounded outward; max ρ is taken over that range widened by
 * 1e-9, bounded above by the maxima of ρ on PBVR_THIN_BUCKETS buckets of s
 * (max ρ is reached at a knot or an end of a piece, both inside the
 * buckets the range meets), and the bound b is raised by 1e-6 more, far
 * above the rounding of n, of its float and of the normalisation.
 *
 * The draw. With independent passes a cell's count in pass r is
 * floor(n) + [u_r < n - floor(n)], u_r the r-th draw of its rounding
 * stream. For b < 1 (so n < 1) the count is [u_r < n], and u_r >= b
 * implies it is 0: a cell whose u_r are all at least b makes nothing in
 * the run. The same u_r decide the count of a cell that is counted, so the
 * particles are those of a run without thinning. The expected number of
 * cells counted is Σ (1 - (1 - b)^R) over the cells below 1, against the
 * Σ (1 - (1 - n)^R) that make particles.
 *
 * The cost. A cell left out took R draws; counting a cell in full (its tet
 * set up, n integrated) costs about as much as PBVR_THIN_DRAWS = 100 draws.
 * The test pays where the chance of leaving the cell out, (1 - b)^R, about
 * e^(-R b), times 100 is above R: for b below ln(100 / R) / R (below 1),
 * none for R >= 100 (pbvr_thin_limit).
 */
#include "pbvr_cells.h"

#include <math.h>
#include <stdlib.h>

chunk_scale pbvr_thin_chunk(const run_context* ctx, size_t c0)
{
  chunk_scale s = { 1.0, 1.0 };
  if (!ctx->params->sizing)
    return s;
  const double* box = ctx->mesh->index->chunk_box + 6 * (c0 / PBVR_CHUNK);
  int coarsest, finest;
  pbvr_sizing_box_levels(ctx->params->sizing, ctx->table->particle_side, box, &coarsest, &finest);
  const double centre[3] = { 0.5 * (box[0] + box[3]), 0.5 * (box[1] + box[4]),
    0.5 * (box[2] + box[5]) };
  s.bound = ldexp(1.0, finest);
  s.centre = ldexp(1.0, pbvr_sizing_level(ctx->params->sizing, ctx->table->particle_side, centre));
  return s;
}

thin_table* pbvr_thin_table(const pbvr_density_table* t)
{
  thin_table* b = malloc(sizeof(thin_table));
  if (!b)
    return NULL;
  const double w = 1.0 / PBVR_THIN_BUCKETS;
  const int n = PBVR_THIN_BUCKETS + 2;
  b->max[0][0] = pbvr_density_eval(t, -1.0);
  b->max[0][n - 1] = pbvr_density_eval(t, 2.0);
  for (int j = 0; j < PBVR_THIN_BUCKETS; ++j)
    b->max[0][1 + j] = pbvr_density_max(t, j * w, (j + 1) * w);
  for (int L = 1; L < PBVR_THIN_LEVELS; ++L)
    for (int i = 0; i + (1 << L) <= n; ++i)
    {
      const double x = b->max[L - 1][i], y = b->max[L - 1][i + (1 << (L - 1))];
      b->max[L][i] = x > y ? x : y;
    }
  for (int j = 0; j <= PBVR_THIN_BUCKETS; ++j)
    b->cum[j] = pbvr_density_integral(t, j * w);
  return b;
}

/* The bucket of s: 0 below 0, 1 + j in bucket j, the last from 1 on. */
static int bucket_of(double s)
{
  if (!(s >= 0.0)) /* NaN too: a bound over everything below */
    return 0;
  return s >= 1.0 ? PBVR_THIN_BUCKETS + 1 : 1 + (int)(s * PBVR_THIN_BUCKETS);
}

/* max ρ over [a, b], bounded above by the buckets' maxima (two lookups
 * of the sparse table). */
static double max_density(const thin_table* b, double a, double c)
{
  const int j0 = bucket_of(a), j1 = isnan(c) ? PBVR_THIN_BUCKETS + 1 : bucket_of(c);
  const int L = 31 - __builtin_clz((unsigned)(j1 - j0 + 1)); /* floor(log2(length)) */
  const double x = b->max[L][j0], y = b->max[L][j1 - (1 << L) + 1];
  return x > y ? x : y;
}

/* ∫_0^s ρ, linear in each bucket (an estimate's, not a bound's). */
static double integral_at(const thin_table* b, const pbvr_density_table* t, double s)
{
  if (s <= 0.0)
    return b->max[0][0] * s;
  if (s >= 1.0)
    return t->M + b->max[0][PBVR_THIN_BUCKETS + 1] * (s - 1.0);
  const double x = s * PBVR_THIN_BUCKETS;
  const int j = (int)x;
  return b->cum[j] + (x - j) * (b->cum[j + 1] - b->cum[j]);
}

/* The mean of ρ over [a, b] (normalised), about; ρ(a) for a point. */
static double mean_density(const thin_table* b, const pbvr_density_table* t, double a, double c)
{
  if (!(c > a))
    return pbvr_density_eval(t, a);
  return (integral_at(b, t, c) - integral_at(b, t, a)) / (c - a);
}

#define PBVR_THIN_DRAWS 100.0

double pbvr_thin_limit(int R)
{
  if (R >= PBVR_THIN_DRAWS)
    return 0.0;
  const double b = log(PBVR_THIN_DRAWS / R) / R;
  return b < 1.0 ? b : 1.0;
}

int pbvr_thin_cell(
  const run_context* ctx, size_t c, const chunk_scale* scale, double* estimate, uint64_t* key)
{
  *key = 0;
  const pbvr_mesh_index* ix = ctx->mesh->index;
  const pbvr_density_table* t = ctx->table;
  const pbvr_params* p = ctx->params;
  const double a = ((double)ix->cell_range[2 * c] - t->range_min) * ctx->inv_width;
  const double b = ((double)ix->cell_range[2 * c + 1] - t->range_min) * ctx->inv_width;
  const double V = pbvr_volume_above(ix->cell_volume[c]);
  const double margin = 1e-9 * (1.0 + fabs(a) + fabs(b));
  const double bound =
    V * max_density(ctx->thin_table, a - margin, b + margin) * scale->bound * (1.0 + 1e-6);
  if (!(bound < ctx->thin_below)) /* NaN too */
    return 0;
  if (!pbvr_cell_key_of(ctx, c, key))
    return 0; /* counted in full, which reports it */
  const pbvr_rng round = pbvr_rng_make(p->seed, *key, PBVR_STREAM_ROUND);
  for (int r = 0; r < p->repeat_level; ++r)
    if (pbvr_rng_uniform_at(&round, (uint64_t)(p->first_pass + r)) < bound)
      return 0;
  *estimate = pbvr_volume_middle(ix->cell_volume[c]) * mean_density(ctx->thin_table, t, a, b) *
    scale->centre * p->repeat_level;
  return 1;
}
