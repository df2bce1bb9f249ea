#include "pbvr_colors.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <omp.h>

static int nthreads(int threads)
{
  return threads > 0 ? threads : omp_get_max_threads();
}

void pbvr_map_colors(const float* scalar, size_t n, const unsigned char* table, int size,
  double lo, double hi, unsigned char* rgb, int threads, double range[6], double norm[2])
{
  const double scale = hi > lo ? (size - 1) / (hi - lo) : 0.0;
  /* Which entries were used: the ranges are those of the used entries. */
  unsigned char* used = calloc((size_t)size, 1);
#pragma omp parallel num_threads(nthreads(threads))
  {
    unsigned char* mine = calloc((size_t)size, 1);
#pragma omp for schedule(static)
    for (size_t i = 0; i < n; ++i)
    {
      double f = (scalar[i] - lo) * scale + 0.5;
      int k = f <= 0.0 ? 0 : (f >= size - 1 ? size - 1 : (int)f); /* NaN: the last entry */
      memcpy(rgb + 3 * i, table + 3 * k, 3);
      if (mine)
        mine[k] = 1;
    }
#pragma omp critical
    for (int k = 0; k < size && mine && used; ++k)
      used[k] |= mine[k];
    free(mine);
  }
  for (int c = 0; c < 3; ++c)
  {
    range[2 * c] = INFINITY;
    range[2 * c + 1] = -INFINITY;
  }
  norm[0] = INFINITY;
  norm[1] = -INFINITY;
  for (int k = 0; k < size; ++k)
  {
    if (used && !used[k])
      continue;
    double len2 = 0.0;
    for (int c = 0; c < 3; ++c)
    {
      double v = table[3 * k + c];
      range[2 * c] = fmin(range[2 * c], v);
      range[2 * c + 1] = fmax(range[2 * c + 1], v);
      len2 += v * v;
    }
    norm[0] = fmin(norm[0], sqrt(len2));
    norm[1] = fmax(norm[1], sqrt(len2));
  }
  free(used);
  if (n == 0)
    memset(range, 0, sizeof(double) * 6), norm[0] = norm[1] = 0.0;
}

void pbvr_vec3_ranges(const float* v, size_t n, int threads, double range[6], double norm[2])
{
  float lo0 = INFINITY, lo1 = INFINITY, lo2 = INFINITY, hi0 = -INFINITY, hi1 = -INFINITY,
        hi2 = -INFINITY;
  double len2_lo = INFINITY, len2_hi = -INFINITY;
#pragma omp parallel for schedule(static) num_threads(nthreads(threads)) \
  reduction(min : lo0, lo1, lo2, len2_lo) reduction(max : hi0, hi1, hi2, len2_hi)
  for (size_t i = 0; i < n; ++i)
  {
    float x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2];
    /* Comparisons, not fminf: the particles are finite, and fminf is a
     * libm call here (half the time of this pass). */
    lo0 = x < lo0 ? x : lo0;
    hi0 = x > hi0 ? x : hi0;
    lo1 = y < lo1 ? y : lo1;
    hi1 = y > hi1 ? y : hi1;
    lo2 = z < lo2 ? z : lo2;
    hi2 = z > hi2 ? z : hi2;
    double len2 = (double)x * x + (double)y * y + (double)z * z;
    len2_lo = len2 < len2_lo ? len2 : len2_lo;
    len2_hi = len2 > len2_hi ? len2 : len2_hi;
  }
  const double r[6] = { lo0, hi0, lo1, hi1, lo2, hi2 };
  memcpy(range, r, sizeof(r));
  norm[0] = sqrt(len2_lo);
  norm[1] = sqrt(len2_hi);
  if (n == 0)
    memset(range, 0, sizeof(double) * 6), norm[0] = norm[1] = 0.0;
}

void pbvr_scalar_range(const float* v, size_t n, int threads, double range[2])
{
  float lo = INFINITY, hi = -INFINITY;
#pragma omp parallel for schedule(static) num_threads(nthreads(threads)) reduction(min : lo) \
  reduction(max : hi)
  for (size_t i = 0; i < n; ++i)
  {
    lo = v[i] < lo ? v[i] : lo;
    hi = v[i] > hi ? v[i] : hi;
  }
  range[0] = n ? lo : 0.0;
  range[1] = n ? hi : 0.0;
}
