/* The hierarchy's estimate and thinning (pbvr_hierarchy.h, pbvr_sampler.h's
 * params.thinning), on a synthetic Marschner-Lobb mesh of 55,566 tets
 * (n = 21: 13 nodes, the last one partial), a tent opacity function:
 *
 * - thinning leaves the particles as they are, byte for byte (positions,
 *   values, passes, pass offsets, count) for EXACT, PREVIOUS and
 *   MONTECARLO, and leaves some cells out (cells_thinned > 0): R = 4;
 *   passes 7 .. 9; a side small enough that cells pass one particle a pass
 *   (bound >= 1); with view planes and camera sizing of a perspective
 *   camera inside the mesh's box; R = 40 (only cells of small bound are
 *   tested); R = 100 and LAYERED are not thinned (0 cells);
 * - a run with thinning writing cell_n, then a run of further passes
 *   reading it (cell_n_known, thinned cells NaN), gives the particles of
 *   those passes sampled without either;
 * - the estimate with thinning is within 1 % of the exact Σ R n;
 * - the hierarchy's Σ R Ê: within 2 % of the exact Σ R n without a view;
 *   the same (==) for 1, 2 and 3 threads; for the mesh cut in two pieces
 *   at a cell that is not a node's edge and for the mesh's cells in
 *   reverse order, the same to 1e-12 of it, also with view planes and
 *   camera sizing (nodes then summed from their bins and cell by cell);
 *   0 for an empty table; PBVR_ERR_ARGUMENT before binning.
 */
#include "pbvr_density.h"
#include "pbvr_error.h"
#include "pbvr_hierarchy.h"
#include "pbvr_layered.h"
#include "pbvr_sampler.h"
#include "pbvr_synthetic.h"
#include "pbvr_test.h"
#include "pbvr_view.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct setup
{
  double planes[16];
  pbvr_sizing sizing;
  pbvr_pregen pre;
} setup;

static void make_table(pbvr_density_table* t, double side, int empty)
{
  const double s[] = { 0.0, 0.25, 0.5, 0.75, 1.0 };
  const double a[] = { 0.0, 0.0, empty ? 0.0 : 0.6, 0.0, 0.0 };
  CHECK_INT(pbvr_density_build(t, s, a, 5, 0.0, 1.0, 0.05, side, 256), PBVR_OK);
}

/* A perspective camera inside the box, looking along x: its planes and sizing. */
static void make_view(setup* v, const pbvr_density_table* t)
{
  pbvr_camera cam = { { -0.6, 0.1, 0.2 }, { 1.0, 0.0, 0.0 }, { 0.0, 0.0, 1.0 }, 0, 40.0, 1.0, 0.05,
    24, 24 };
  CHECK(pbvr_camera_planes(&cam, 0.1, v->planes));
  CHECK(pbvr_camera_sizing(&cam, &v->sizing));
  const double box[6] = { -1, -1, -1, 1, 1, 1 };
  pbvr_sizing_fit(&v->sizing, t->particle_side, box);
  CHECK(v->sizing.level_max > v->sizing.level_min);
}

static pbvr_params params(pbvr_method method, int R, int first, const setup* v, int viewed)
{
  pbvr_params p;
  pbvr_params_default(&p);
  p.method = method;
  p.repeat_level = R;
  p.first_pass = first;
  p.seed = 5;
  p.threads = 2;
  p.samples = 8;
  p.pregen = &v->pre;
  if (viewed)
  {
    p.view_planes = v->planes;
    p.view_plane_count = 4;
    p.sizing = &v->sizing;
  }
  return p;
}

static int same_particles(const pbvr_particles* a, const pbvr_particles* b, size_t buckets)
{
  return a->count == b->count && memcmp(a->xyz, b->xyz, sizeof(float) * 3 * a->count) == 0 &&
    memcmp(a->scalar, b->scalar, sizeof(float) * a->count) == 0 &&
    memcmp(a->pass, b->pass, sizeof(uint16_t) * a->count) == 0 &&
    memcmp(a->pass_offsets, b->pass_offsets, sizeof(size_t) * (buckets + 1)) == 0;
}

static size_t buckets_of(const pbvr_params* p)
{
  const size_t K = p->sizing ? (size_t)(p->sizing->level_max - p->sizing->level_min + 1) : 1;
  return K * (size_t)p->repeat_level;
}

/* One case: the particles with and without thinning. */
static void check_thinning(const pbvr_mesh* m, const pbvr_density_table* t, pbvr_params p,
  const char* what, int thinned)
{
  pbvr_particles plain, thin;
  pbvr_stats sp, st;
  CHECK_INT(pbvr_sample(m, t, &p, &plain, &sp), PBVR_OK);
  p.thinning = 1;
  CHECK_INT(pbvr_sample(m, t, &p, &thin, &st), PBVR_OK);
  CHECK_MSG(plain.count > 200, "%s: %zu particles", what, plain.count);
  CHECK_MSG(same_particles(&plain, &thin, buckets_of(&p)), "%s: thinning changed the particles", what);
  CHECK_MSG(thinned ? st.cells_thinned > 0 : st.cells_thinned == 0, "%s: %zu cells thinned", what,
    st.cells_thinned);
  CHECK_MSG(fabs(st.estimate - sp.estimate) <= 0.01 * sp.estimate, "%s: estimate %.1f against %.1f",
    what, st.estimate, sp.estimate);
  printf("%s: %zu particles alike, %zu of %zu cells thinned, estimate %.1f (exact %.1f)\n", what,
    plain.count, st.cells_thinned, m->ncells, st.estimate, sp.estimate);
  pbvr_particles_free(&plain);
  pbvr_particles_free(&thin);
}

/* Passes 2 .. 4 after a thinned run of 0 .. 1 wrote cell_n, against them alone. */
static void check_known(const pbvr_mesh* m, const pbvr_density_table* t, const setup* v)
{
  float* n = malloc(sizeof(float) * m->ncells);
  pbvr_params p = params(PBVR_EXACT, 2, 0, v, 0);
  p.thinning = 1;
  p.cell_n = n;
  pbvr_particles first, later, alone;
  pbvr_stats s;
  CHECK_INT(pbvr_sample(m, t, &p, &first, &s), PBVR_OK);
  size_t unknown = 0;
  for (size_t c = 0; c < m->ncells; ++c)
    unknown += isnan(n[c]);
  CHECK(unknown == s.cells_thinned && unknown > 0);
  p.repeat_level = 3;
  p.first_pass = 2;
  p.cell_n_known = 1;
  CHECK_INT(pbvr_sample(m, t, &p, &later, &s), PBVR_OK);
  pbvr_params q = params(PBVR_EXACT, 3, 2, v, 0);
  CHECK_INT(pbvr_sample(m, t, &q, &alone, &s), PBVR_OK);
  CHECK_MSG(same_particles(&later, &alone, 3), "further passes after a thinned run differ");
  printf("passes 2..4 after a thinned run (%zu cells NaN): %zu particles alike\n", unknown, alone.count);
  pbvr_particles_free(&first);
  pbvr_particles_free(&later);
  pbvr_particles_free(&alone);
  free(n);
}

/* A mesh over cells [c0, c1) of m (or all reversed), with its own index. */
static pbvr_mesh piece(const pbvr_mesh* m, size_t c0, size_t c1, int reverse, int64_t** tets,
  pbvr_mesh_index* ix, double lo, double hi)
{
  pbvr_mesh out = *m;
  out.ncells = c1 - c0;
  *tets = malloc(sizeof(int64_t) * 4 * out.ncells);
  for (size_t c = 0; c < out.ncells; ++c)
    memcpy(*tets + 4 * c, m->tets + 4 * (reverse ? c1 - 1 - c : c0 + c), sizeof(int64_t) * 4);
  out.tets = *tets;
  out.index = NULL;
  CHECK_INT(pbvr_mesh_index_build(ix, &out, 2), PBVR_OK);
  CHECK_INT(pbvr_hierarchy_bin(ix, lo, hi, 2), PBVR_OK);
  out.index = ix;
  return out;
}

static double estimate(const pbvr_mesh* m, const pbvr_density_table* t, const pbvr_params* p)
{
  double e = -1.0;
  CHECK_INT(pbvr_hierarchy_estimate(m, t, p, &e), PBVR_OK);
  return e;
}

static void check_partitions(const pbvr_mesh* m, const pbvr_density_table* t, const setup* v,
  double lo, double hi)
{
  const size_t cut = 3 * PBVR_CHUNK * PBVR_NODE_CHUNKS + 1000;
  int64_t *ta, *tb, *tr;
  pbvr_mesh_index ia, ib, ir;
  const pbvr_mesh a = piece(m, 0, cut, 0, &ta, &ia, lo, hi);
  const pbvr_mesh b = piece(m, cut, m->ncells, 0, &tb, &ib, lo, hi);
  const pbvr_mesh r = piece(m, 0, m->ncells, 1, &tr, &ir, lo, hi);
  for (int viewed = 0; viewed < 2; ++viewed)
  {
    const pbvr_params p = params(PBVR_EXACT, 3, 0, v, viewed);
    const double whole = estimate(m, t, &p), parts = estimate(&a, t, &p) + estimate(&b, t, &p);
    const double reversed = estimate(&r, t, &p);
    CHECK_MSG(whole > 100.0, "estimate %.1f", whole);
    CHECK_MSG(fabs(parts - whole) <= 1e-12 * whole && fabs(reversed - whole) <= 1e-12 * whole,
      "%s: whole %.15g, in two pieces %.15g, reversed %.15g", viewed ? "viewed" : "no view", whole,
      parts, reversed);
    printf("%s: estimate %.6f, in two pieces %+.3g, reversed %+.3g\n",
      viewed ? "view planes and sizing" : "no view", whole, parts - whole, reversed - whole);
  }
  pbvr_mesh_index_free(&ia);
  pbvr_mesh_index_free(&ib);
  pbvr_mesh_index_free(&ir);
  free(ta);
  free(tb);
  free(tr);
}

static void check_estimate(const pbvr_mesh* m, pbvr_mesh_index* ix, const pbvr_density_table* t,
  const setup* v, double lo, double hi)
{
  pbvr_params p = params(PBVR_EXACT, 3, 0, v, 0);
  double e = 0.0;
  CHECK_INT(pbvr_hierarchy_estimate(m, t, &p, &e), PBVR_ERR_ARGUMENT); /* not binned */
  CHECK_INT(pbvr_hierarchy_bin(ix, lo, hi, 1), PBVR_OK);
  pbvr_stats s;
  CHECK_INT(pbvr_count(m, t, &p, &s), PBVR_OK);
  const double one = estimate(m, t, &p);
  CHECK_MSG(fabs(one - s.estimate) <= 0.02 * s.estimate, "hierarchy %.1f against exact %.1f", one,
    s.estimate);
  printf("hierarchy's estimate %.1f, exact %.1f: %+.3f %%\n", one, s.estimate,
    100.0 * (one - s.estimate) / s.estimate);
  for (int threads = 1; threads <= 3; ++threads)
  {
    p.threads = threads;
    CHECK_MSG(estimate(m, t, &p) == one, "%d threads: another estimate", threads);
  }
  pbvr_density_table none;
  make_table(&none, t->particle_side, 1);
  CHECK_DBL(estimate(m, &none, &p), 0.0);
  pbvr_density_free(&none);
}

int main(void)
{
  pbvr_synthetic syn;
  CHECK_INT(pbvr_synthetic_make(&syn, 21, PBVR_FIELD_MARSCHNER_LOBB), 0);
  pbvr_mesh m = { syn.npoints, syn.ncells, syn.points, PBVR_FLOAT32, syn.scalars, PBVR_FLOAT32,
    syn.tets, NULL, NULL, NULL, PBVR_FLOAT32 };
  pbvr_mesh_index ix;
  CHECK_INT(pbvr_mesh_index_build(&ix, &m, 2), PBVR_OK);
  CHECK(ix.nnodes == (syn.ncells + PBVR_CHUNK * PBVR_NODE_CHUNKS - 1) / (PBVR_CHUNK * PBVR_NODE_CHUNKS));
  m.index = &ix;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < syn.npoints; ++i)
  {
    lo = syn.scalars[i] < lo ? syn.scalars[i] : lo;
    hi = syn.scalars[i] > hi ? syn.scalars[i] : hi;
  }
  setup v;
  pbvr_density_table t, fine;
  make_table(&t, 0.02, 0);
  make_table(&fine, 0.004, 0);
  make_view(&v, &t);
  CHECK_INT(pbvr_pregen_make_covering(&v.pre, &t, lo, hi, 20000, 5), PBVR_OK);

  check_thinning(&m, &t, params(PBVR_EXACT, 4, 0, &v, 0), "exact, R = 4", 1);
  check_thinning(&m, &t, params(PBVR_EXACT, 3, 7, &v, 0), "exact, passes 7..9", 1);
  check_thinning(&m, &fine, params(PBVR_EXACT, 1, 0, &v, 0), "exact, small side (bound >= 1)", 1);
  check_thinning(&m, &t, params(PBVR_EXACT, 2, 0, &v, 1), "exact, view planes and sizing", 1);
  check_thinning(&m, &t, params(PBVR_EXACT, 40, 0, &v, 0), "exact, R = 40", 1);
  check_thinning(&m, &t, params(PBVR_EXACT, 100, 0, &v, 0), "exact, R = 100 (not thinned)", 0);
  check_thinning(&m, &t, params(PBVR_PREVIOUS, 4, 0, &v, 0), "previous, R = 4", 1);
  check_thinning(&m, &t, params(PBVR_MONTECARLO, 4, 0, &v, 0), "montecarlo, R = 4", 1);
  check_thinning(&m, &t, params(PBVR_LAYERED, 4, 0, &v, 0), "layered (not thinned)", 0);
  check_known(&m, &t, &v);
  check_estimate(&m, &ix, &t, &v, lo, hi);
  check_partitions(&m, &t, &v, lo, hi);

  pbvr_pregen_free(&v.pre);
  pbvr_density_free(&t);
  pbvr_density_free(&fine);
  pbvr_mesh_index_free(&ix);
  pbvr_synthetic_free(&syn);
  PBVR_TEST_END();
}
