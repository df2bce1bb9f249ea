#include "pbvr_layered_index.h"

#include "pbvr_alloc.h"
#include "pbvr_error.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void swap3(double* q, size_t i, size_t j)
{
  for (int c = 0; c < 3; ++c)
  {
    double t = q[3 * i + c];
    q[3 * i + c] = q[3 * j + c];
    q[3 * j + c] = t;
  }
}

/* Reorders q[b, e) so that the k-th along `axis` is in place, none before it
 * greater and none after it smaller: quickselect with the median of three
 * and a partition without branches (random keys would mispredict half of
 * them). */
static void select_kth(double* q, size_t b, size_t e, size_t k, int axis)
{
  while (e - b > 1)
  {
    size_t m = b + (e - b) / 2, last = e - 1;
    double x = q[3 * b + axis], y = q[3 * m + axis], z = q[3 * last + axis];
    size_t p = x < y ? (y < z ? m : (x < z ? last : b)) : (x < z ? b : (y < z ? last : m));
    swap3(q, p, last);
    const double pivot = q[3 * last + axis];
    size_t i = b;
    for (size_t j = b; j < last; ++j)
    {
      double t[3] = { q[3 * j], q[3 * j + 1], q[3 * j + 2] };
      int less = t[axis] < pivot;
      q[3 * j] = q[3 * i];
      q[3 * j + 1] = q[3 * i + 1];
      q[3 * j + 2] = q[3 * i + 2];
      q[3 * i] = t[0];
      q[3 * i + 1] = t[1];
      q[3 * i + 2] = t[2];
      i += (size_t)less;
    }
    swap3(q, i, last); /* [b, i) < pivot <= [i, e) */
    if (k == i)
      return;
    if (k < i)
      e = i;
    else
      b = i + 1;
  }
}

static void build(pbvr_layered_index* ix, size_t node, size_t b, size_t e, double s_unit)
{
  double* box = ix->box + 6 * node;
  for (int c = 0; c < 3; ++c)
  {
    box[c] = INFINITY;
    box[3 + c] = -INFINITY;
  }
  for (size_t i = b; i < e; ++i)
    for (int c = 0; c < 3; ++c)
    {
      double v = ix->q[3 * i + c];
      box[c] = v < box[c] ? v : box[c];
      box[3 + c] = v > box[3 + c] ? v : box[3 + c];
    }
  if (e - b <= PBVR_INDEX_LEAF)
    return;
  double w[3] = { box[3] - box[0], box[4] - box[1], (box[5] - box[2]) / s_unit };
  int axis = w[0] >= w[1] ? (w[0] >= w[2] ? 0 : 2) : (w[1] >= w[2] ? 1 : 2);
  size_t m = b + (e - b) / 2;
  if (w[axis] > 0.0) /* else the particles coincide: any split will do */
    select_kth(ix->q, b, e, m, axis);
  build(ix, 2 * node + 1, b, m, s_unit);
  build(ix, 2 * node + 2, m, e, s_unit);
}

int pbvr_layered_index_build(pbvr_layered_index* ix, const double* t1, const double* t2,
  const double* s, size_t n, double s_unit)
{
  memset(ix, 0, sizeof(*ix));
  if (n == 0)
    return PBVR_OK;
  size_t slots = 1;
  for (size_t leaves = 1; n > PBVR_INDEX_LEAF * leaves; leaves *= 2)
    slots = 2 * slots + 1;
  /* Ranges at depth d hold at most ceil(n / 2^d) <= LEAF particles. */
  ix->box = pbvr_alloc_large(sizeof(double) * 6 * slots);
  ix->q = pbvr_alloc_large(sizeof(double) * 3 * n);
  if (!ix->box || !ix->q)
  {
    pbvr_layered_index_free(ix);
    return PBVR_ERR_MEMORY;
  }
  ix->n = n;
  for (size_t i = 0; i < n; ++i)
  {
    ix->q[3 * i] = t1[i];
    ix->q[3 * i + 1] = t2[i];
    ix->q[3 * i + 2] = s[i];
  }
  build(ix, 0, 0, n, s_unit > 0.0 ? s_unit : 1.0);
  /* Built on (t1, t2, s) triples; counted on separate arrays, which the
   * leaves' loops read two at a time. */
  double* soa = pbvr_alloc_large(sizeof(double) * 3 * n);
  if (!soa)
  {
    pbvr_layered_index_free(ix);
    return PBVR_ERR_MEMORY;
  }
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      soa[(size_t)c * n + i] = ix->q[3 * i + (size_t)c];
  free(ix->q);
  ix->q = soa;
  return PBVR_OK;
}

void pbvr_layered_index_free(pbvr_layered_index* ix)
{
  free(ix->box);
  free(ix->q);
  memset(ix, 0, sizeof(*ix));
}

/* Built with -DPBVR_INDEX_STATS, the counts of one thread's queries are
 * printed at exit: nodes visited, particles tested, N_in, nodes taken whole
 * (docs/layered.md quotes them). Not thread-safe: for one thread only. */
#ifdef PBVR_INDEX_STATS
#include <stdio.h>
static size_t stat_queries, stat_nodes, stat_tested, stat_inside, stat_whole;
__attribute__((destructor)) static void stat_print(void)
{
  if (stat_queries)
    fprintf(stderr, "index: %zu queries, per query %.1f nodes, %.1f particles tested, N_in %.1f, "
      "%.1f nodes whole\n", stat_queries, (double)stat_nodes / stat_queries,
      (double)stat_tested / stat_queries, (double)stat_inside / stat_queries,
      (double)stat_whole / stat_queries);
}
#define STAT(x) x
#else
#define STAT(x)
#endif
size_t pbvr_layered_index_count(const pbvr_layered_index* ix, const double K[3][3],
  const double k0[3], double S_min, double S_max)
{
  if (ix->n == 0)
    return 0;
  /* The four coordinates as affine functions w q + c: rows of K, and
   * 1 - (b0 + b1 + b2) for the fourth. */
  double w[4][3], c[4];
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
      w[k][j] = K[k][j];
    c[k] = k0[k];
  }
  for (int j = 0; j < 3; ++j)
    w[3][j] = -(K[0][j] + K[1][j] + K[2][j]);
  c[3] = 1.0 - (k0[0] + k0[1] + k0[2]);
  double aw[4][3];
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 3; ++j)
      aw[k][j] = fabs(w[k][j]);
  /* The margin: 1e-12 of the largest magnitude any term reaches in the
   * root's box. */
  const double* root = ix->box;
  double Q[3];
  for (int j = 0; j < 3; ++j)
    Q[j] = fmax(fabs(root[j]), fabs(root[3 + j]));
  double T = 1.0;
  for (int k = 0; k < 3; ++k)
    T += fabs(K[k][0]) * Q[0] + fabs(K[k][1]) * Q[1] + fabs(K[k][2]) * Q[2] + fabs(k0[k]);
  const double margin = 1e-12 * T;

  /* Each item carries the constraints its box may still break: bits 0-3 the
   * coordinates, 4 and 5 the slab's ends. A box that meets one by more
   * than the margin passes it on to none of its descendants. */
  struct item
  {
    size_t node, b, e;
    unsigned live;
  } stack[160];
  int top = 0;
  stack[top++] = (struct item){ 0, 0, ix->n, 63u };
  size_t N_in = 0;
  while (top > 0)
  {
    struct item it = stack[--top];
    STAT(++stat_nodes);
    const double* box = ix->box + 6 * it.node;
    unsigned live = it.live;
    if (live & 48u)
    {
      if (box[5] < S_min || box[2] >= S_max)
        continue; /* outside the slab */
      if (box[2] >= S_min)
        live &= ~16u;
      if (box[5] < S_max)
        live &= ~32u;
    }
    double centre[3], half[3];
    for (int j = 0; j < 3; ++j)
    {
      centre[j] = 0.5 * (box[j] + box[3 + j]);
      half[j] = 0.5 * (box[3 + j] - box[j]);
    }
    int outside = 0;
    for (int k = 0; k < 4; ++k)
    {
      if (!(live & (1u << k)))
        continue;
      double v = w[k][0] * centre[0] + w[k][1] * centre[1] + w[k][2] * centre[2] + c[k];
      double r = aw[k][0] * half[0] + aw[k][1] * half[1] + aw[k][2] * half[2];
      outside |= v + r < -margin;
      if (v - r > margin)
        live &= ~(1u << k);
    }
    if (outside)
      continue;
    if (!live)
    {
      N_in += it.e - it.b;
      STAT(++stat_whole);
      continue;
    }
    if (it.e - it.b <= PBVR_INDEX_LEAF)
    {
      STAT(stat_tested += it.e - it.b);
      const double* x = ix->q + it.b;
      const double* y = x + ix->n;
      const double* z = y + ix->n;
      const size_t n = it.e - it.b;
      /* The constraints the box meets hold for each of its particles too:
       * where one coordinate alone is live, it alone is tested (computed as
       * the full test computes it, so the count is the same). */
      if (live == 1u || live == 2u || live == 4u)
      {
        const int k = live == 1u ? 0 : (live == 2u ? 1 : 2);
        const double a0 = K[k][0], a1 = K[k][1], a2 = K[k][2], c0 = k0[k];
        double inside = 0.0; /* a sum of ones in double: exact, and it vectorises */
        for (size_t i = 0; i < n; ++i)
          inside += a0 * x[i] + a1 * y[i] + a2 * z[i] + c0 >= 0.0 ? 1.0 : 0.0;
        N_in += (size_t)inside;
        continue;
      }
      double inside = 0.0;
      for (size_t i = 0; i < n; ++i)
        inside += (z[i] >= S_min) & (z[i] < S_max) & pbvr_barycentric_inside(K, k0, x[i], y[i], z[i])
          ? 1.0 : 0.0;
      N_in += (size_t)inside;
      continue;
    }
    size_t m = it.b + (it.e - it.b) / 2;
    stack[top++] = (struct item){ 2 * it.node + 2, m, it.e, live };
    stack[top++] = (struct item){ 2 * it.node + 1, it.b, m, live };
  }
  STAT(++stat_queries; stat_inside += N_in);
  return N_in;
}
