#include "pbvr_mesh.h"

#include "pbvr_alloc.h"
#include "pbvr_error.h"
#include "pbvr_hierarchy.h"
#include "pbvr_rng.h"

#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

uint64_t pbvr_point_key(const double x[3])
{
  uint64_t k = UINT64_C(0x243F6A8885A308D3);
  for (int c = 0; c < 3; ++c)
  {
    double v = x[c] == 0.0 ? 0.0 : x[c]; /* -0 and +0 hash alike */
    uint64_t bits;
    memcpy(&bits, &v, sizeof(bits));
    k = pbvr_mix64(k ^ bits);
  }
  return k;
}

uint64_t pbvr_cell_key(const uint64_t point_keys[4])
{
  /* Order-independent: the four point hashes sorted (a network of minima
   * and maxima, which compile to conditional moves), then chained. */
#define PBVR_SORT2(x, y)                                                                      \
  do                                                                                         \
  {                                                                                          \
    const uint64_t lo_ = x < y ? x : y, hi_ = x < y ? y : x;                                 \
    x = lo_;                                                                                 \
    y = hi_;                                                                                 \
  } while (0)
  uint64_t a = point_keys[0], b = point_keys[1], c = point_keys[2], d = point_keys[3];
  PBVR_SORT2(a, b);
  PBVR_SORT2(c, d);
  PBVR_SORT2(a, c);
  PBVR_SORT2(b, d);
  PBVR_SORT2(b, c);
#undef PBVR_SORT2
  uint64_t key = pbvr_mix64(a);
  key = pbvr_mix64(key ^ b);
  key = pbvr_mix64(key ^ c);
  return pbvr_mix64(key ^ d);
}

uint64_t pbvr_cell_key_from_points(const double v[4][3])
{
  uint64_t h[4];
  for (int i = 0; i < 4; ++i)
    h[i] = pbvr_point_key(v[i]);
  return pbvr_cell_key(h);
}

int pbvr_mesh_cell(const pbvr_mesh* m, size_t c, double v[4][3], double S[4])
{
  for (int i = 0; i < 4; ++i)
  {
    int64_t id = m->tets[4 * c + (size_t)i];
    if (id < 0 || (uint64_t)id >= m->npoints)
      return 0;
    for (int k = 0; k < 3; ++k)
      v[i][k] = pbvr_read_value(m->points, m->points_type, 3 * (size_t)id + (size_t)k);
    S[i] = pbvr_read_value(m->scalars, m->scalars_type, (size_t)id);
  }
  return 1;
}

void pbvr_mesh_index_free(pbvr_mesh_index* index)
{
  free(index->point_keys);
  free(index->cell_range);
  free(index->cell_volume);
  free(index->chunk_range);
  free(index->chunk_box);
  pbvr_hierarchy_free(index);
  memset(index, 0, sizeof(*index));
}

static float float_below(double v)
{
  float f = (float)v;
  return (double)f > v ? nextafterf(f, -INFINITY) : f;
}

static float float_above(double v)
{
  float f = (float)v;
  return (double)f < v ? nextafterf(f, INFINITY) : f;
}

uint16_t pbvr_volume_code(double V)
{
  if (!(V >= 0.0) || !isfinite(V))
    return PBVR_VOLUME_INFINITE;
  const float f = float_above(V);
  uint32_t bits;
  memcpy(&bits, &f, sizeof(bits));
  const uint32_t code = (bits + 0x7FFFu) >> 15; /* up to the next code */
  return (uint16_t)(code < PBVR_VOLUME_INFINITE ? code : PBVR_VOLUME_INFINITE);
}

/* The volume code of the tet of these points (pbvr_volume_code). */
static uint16_t tet_volume_code(const double v[4][3])
{
  double e[3][3];
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k)
      e[i][k] = v[i + 1][k] - v[0][k];
  const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
    e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  const double V = fabs(det) / 6.0;
  return pbvr_volume_code(V);
}

/* Cell c's range of values as floats rounded outward (a NaN among them:
 * -inf, inf), its volume rounded up, its points added to `box` (min x, y,
 * z, max x, y, z) unless box is NULL (then the volume is not written); 0
 * when a point id is out of range (the range then -inf, inf). */
static inline int cell_range(const pbvr_mesh* m, size_t c, float r[2], uint16_t* volume, double* box)
{
  double v[4][3];
  double lo = INFINITY, hi = -INFINITY;
  int nan = 0, ok = 1;
  for (int i = 0; i < 4; ++i)
  {
    int64_t id = m->tets[4 * c + (size_t)i];
    if (id < 0 || (uint64_t)id >= m->npoints)
    {
      ok = 0;
      nan = 1;
      break;
    }
    double S = pbvr_read_value(m->scalars, m->scalars_type, (size_t)id);
    nan |= isnan(S);
    for (int k = 0; box && k < 3; ++k)
    {
      const double x = pbvr_read_value(m->points, m->points_type, 3 * (size_t)id + (size_t)k);
      v[i][k] = x;
      box[k] = x < box[k] ? x : box[k];
      box[3 + k] = x > box[3 + k] ? x : box[3 + k];
    }
    lo = S < lo ? S : lo;
    hi = S > hi ? S : hi;
  }
  r[0] = nan ? -INFINITY : float_below(lo);
  r[1] = nan ? INFINITY : float_above(hi);
  if (box)
    *volume = ok ? tet_volume_code((const double(*)[3])v) : PBVR_VOLUME_INFINITE;
  return ok;
}

/* Chunk b's cells' ranges and its own, and its box unless with_box is 0;
 * 0 when a cell of it refers to a point that does not exist. The build and
 * the update of the ranges both go through here: their ranges are the
 * same, bit for bit. */
static int chunk_ranges(pbvr_mesh_index* ix, const pbvr_mesh* m, size_t b, int with_box)
{
  float blo = INFINITY, bhi = -INFINITY;
  double* box = with_box ? ix->chunk_box + 6 * b : NULL;
  for (int k = 0; box && k < 3; ++k)
  {
    box[k] = INFINITY;
    box[3 + k] = -INFINITY;
  }
  int ok = 1;
  size_t end = (b + 1) * PBVR_CHUNK < m->ncells ? (b + 1) * PBVR_CHUNK : m->ncells;
  for (size_t c = b * PBVR_CHUNK; c < end; ++c)
  {
    float* r = ix->cell_range + 2 * c;
    ok &= cell_range(m, c, r, ix->cell_volume + c, box);
    blo = r[0] < blo ? r[0] : blo;
    bhi = r[1] > bhi ? r[1] : bhi;
  }
  ix->chunk_range[2 * b] = blo;
  ix->chunk_range[2 * b + 1] = bhi;
  return ok;
}

/* Cell c's key from its points' hashes (0 for a point id out of range). */
uint64_t pbvr_mesh_index_cell_key(const pbvr_mesh_index* ix, const pbvr_mesh* m, size_t c)
{
  uint64_t h[4];
  for (int i = 0; i < 4; ++i)
  {
    const int64_t id = m->tets[4 * c + (size_t)i];
    if (id < 0 || (uint64_t)id >= m->npoints)
      return 0;
    h[i] = ix->point_keys[id];
  }
  return pbvr_cell_key(h);
}

int pbvr_mesh_index_build(pbvr_mesh_index* ix, const pbvr_mesh* m, int threads)
{
  memset(ix, 0, sizeof(*ix));
  size_t nchunks = (m->ncells + PBVR_CHUNK - 1) / PBVR_CHUNK;
  ix->npoints = m->npoints;
  ix->ncells = m->ncells;
  ix->point_keys = pbvr_alloc_large(sizeof(uint64_t) * (m->npoints ? m->npoints : 1));
  ix->cell_range = pbvr_alloc_large(sizeof(float) * 2 * (m->ncells ? m->ncells : 1));
  ix->cell_volume = pbvr_alloc_large(sizeof(uint16_t) * (m->ncells ? m->ncells : 1));
  ix->chunk_range = pbvr_alloc_large(sizeof(float) * 2 * (nchunks ? nchunks : 1));
  ix->chunk_box = pbvr_alloc_large(sizeof(double) * 6 * (nchunks ? nchunks : 1));
  if (!ix->point_keys || !ix->cell_range || !ix->cell_volume || !ix->chunk_range ||
    !ix->chunk_box)
  {
    pbvr_mesh_index_free(ix);
    return PBVR_ERR_MEMORY;
  }
  atomic_int bad;
  atomic_init(&bad, 0);
  int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel num_threads(nthreads)
  {
#pragma omp for schedule(static)
    for (size_t i = 0; i < m->npoints; ++i)
    {
      double x[3];
      for (int k = 0; k < 3; ++k)
        x[k] = pbvr_read_value(m->points, m->points_type, 3 * i + (size_t)k);
      ix->point_keys[i] = pbvr_point_key(x);
    }
#pragma omp for schedule(static)
    for (size_t b = 0; b < nchunks; ++b)
      if (!chunk_ranges(ix, m, b, 1))
        atomic_store(&bad, 1);
  }
  if (atomic_load(&bad))
  {
    pbvr_mesh_index_free(ix);
    return PBVR_ERR_MESH;
  }
  if (pbvr_hierarchy_build(ix) != PBVR_OK)
  {
    pbvr_mesh_index_free(ix);
    return PBVR_ERR_MEMORY;
  }
  return PBVR_OK;
}

int pbvr_mesh_index_update_ranges(pbvr_mesh_index* ix, const pbvr_mesh* m, int threads)
{
  if (!ix->cell_range || !ix->chunk_range || ix->npoints != m->npoints || ix->ncells != m->ncells)
    return PBVR_ERR_ARGUMENT;
  const size_t nchunks = (m->ncells + PBVR_CHUNK - 1) / PBVR_CHUNK;
  atomic_int bad;
  atomic_init(&bad, 0);
  int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (size_t b = 0; b < nchunks; ++b)
    if (!chunk_ranges(ix, m, b, 0))
      atomic_store(&bad, 1);
  if (atomic_load(&bad))
  {
    pbvr_mesh_index_free(ix);
    return PBVR_ERR_MESH;
  }
  pbvr_hierarchy_update_ranges(ix);
  return PBVR_OK;
}
