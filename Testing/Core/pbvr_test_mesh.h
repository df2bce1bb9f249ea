/* Mesh helpers of the core's tests: a pbvr_mesh over a synthetic mesh, one
 * cell's data, a one-cell view of a mesh, and per-cell counts and particle
 * slices obtained by sampling each cell on its own (a cell's particles
 * depend only on its key and data, pbvr_sampler.h, so the slices of a whole
 * run are the concatenation of these). */
#ifndef PBVR_TEST_MESH_H
#define PBVR_TEST_MESH_H

#include "pbvr_error.h"
#include "pbvr_sampler.h"
#include "pbvr_tet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The four vertices and values of cell c, as the core reads them. */
static void test_cell_data(const pbvr_mesh* m, size_t c, double v[4][3], double S[4])
{
  pbvr_mesh_cell(m, c, v, S);
}

static void test_cell_tet(
  const pbvr_mesh* m, size_t c, const pbvr_density_table* t, pbvr_tet* tet)
{
  double v[4][3], S[4];
  test_cell_data(m, c, v, S);
  pbvr_tet_setup(tet, v, S, t->range_min, 1.0 / (t->range_max - t->range_min));
}

/* Cell c of m alone, with its own key. */
static pbvr_mesh test_one_cell(const pbvr_mesh* m, size_t c)
{
  pbvr_mesh one = *m;
  one.ncells = 1;
  one.tets = m->tets + 4 * c;
  one.cell_keys = m->cell_keys ? m->cell_keys + c : NULL;
  return one;
}

/* Per-cell particle counts and estimates (R n), each cell counted alone.
 * Returns the first error. */
static int test_cell_counts(const pbvr_mesh* m, const pbvr_density_table* t,
  const pbvr_params* p, size_t* counts, double* estimates)
{
  pbvr_params q = *p;
  q.threads = 1;
  q.progress = NULL;
  q.max_particles = 0;
  for (size_t c = 0; c < m->ncells; ++c)
  {
    pbvr_mesh one = test_one_cell(m, c);
    pbvr_stats st;
    int err = pbvr_count(&one, t, &q, &st);
    if (err != PBVR_OK)
      return err;
    if (counts)
      counts[c] = st.particles;
    if (estimates)
      estimates[c] = st.estimate;
  }
  return PBVR_OK;
}

/* Exclusive prefix sum of counts: offsets[c] .. offsets[c+1] is cell c's
 * slice (offsets has ncells + 1 entries). */
static void test_offsets(const size_t* counts, size_t n, size_t* offsets)
{
  offsets[0] = 0;
  for (size_t c = 0; c < n; ++c)
    offsets[c + 1] = offsets[c] + counts[c];
}

/* Barycentric coordinates, computed here in long double (Gauss-Jordan
 * inverse of the edge matrix, independent of pbvr_tet): init once per cell,
 * then eval per point. */
typedef struct test_bary
{
  long double v0[3];
  long double inv[3][3]; /* rows: the coordinates of vertices 1, 2, 3 */
} test_bary;

static void test_bary_init(test_bary* b, const double v[4][3])
{
  long double a[3][6];
  for (int r = 0; r < 3; ++r)
  {
    b->v0[r] = v[0][r];
    for (int i = 0; i < 3; ++i)
    {
      a[r][i] = (long double)v[i + 1][r] - (long double)v[0][r]; /* columns: the edges */
      a[r][3 + i] = r == i ? 1.0L : 0.0L;
    }
  }
  for (int col = 0; col < 3; ++col)
  {
    int piv = col;
    for (int r = col + 1; r < 3; ++r)
      if (fabsl(a[r][col]) > fabsl(a[piv][col]))
        piv = r;
    for (int k = 0; k < 6; ++k)
    {
      long double tmp = a[col][k];
      a[col][k] = a[piv][k];
      a[piv][k] = tmp;
    }
    long double d = a[col][col];
    for (int k = 0; k < 6; ++k)
      a[col][k] /= d;
    for (int r = 0; r < 3; ++r)
      if (r != col)
      {
        long double f = a[r][col];
        for (int k = 0; k < 6; ++k)
          a[r][k] -= f * a[col][k];
      }
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      b->inv[r][k] = a[r][3 + k];
}

static void test_bary_eval(const test_bary* b, const double x[3], double lam[4])
{
  long double d[3] = { (long double)x[0] - b->v0[0], (long double)x[1] - b->v0[1],
    (long double)x[2] - b->v0[2] };
  long double l[3];
  for (int r = 0; r < 3; ++r)
    l[r] = b->inv[r][0] * d[0] + b->inv[r][1] * d[1] + b->inv[r][2] * d[2];
  lam[1] = (double)l[0];
  lam[2] = (double)l[1];
  lam[3] = (double)l[2];
  lam[0] = (double)(1.0L - l[0] - l[1] - l[2]);
}

static void test_barycentric(const double v[4][3], const double x[3], double lam[4])
{
  test_bary b;
  test_bary_init(&b, v);
  test_bary_eval(&b, x, lam);
}

#endif
