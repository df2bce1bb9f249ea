/* The noise left in a frame of exact sums (pbvr_splat.h): each covered
 * pixel's standard error of the ensemble mean, estimated from the passes
 * themselves, and a high percentile of it over the covered pixels. */
#include "pbvr_splat.h"

#include <math.h>
#include <stdlib.h>

static int compare_doubles(const void* a, const void* b)
{
  const double x = *(const double*)a, y = *(const double*)b;
  return x < y ? -1 : x > y;
}

double pbvr_splat_pixel_error(const uint64_t* e, float scene_grey, int R)
{
  if (R < 2 || e[3] == 0)
    return 0.0;
  /* A pass's value v_r: its particle's grey where it hit, the scene's
   * elsewhere; grey = r + g + b in 16-bit units. */
  const double b = (double)scene_grey * 3.0 * 65535.0;
  const double misses = (double)R - (double)e[3];
  const double sum = (double)e[0] + (double)e[1] + (double)e[2] + misses * b;
  const double sum2 = (double)e[5] + misses * b * b;
  double var = (sum2 - sum * sum / R) / (R - 1);
  var = var > 0.0 ? var : 0.0;
  return sqrt(var / R) * 255.0 / (3.0 * 65535.0);
}

size_t pbvr_splat_pixel_errors(const uint64_t* exact, const float* scene_grey,
  const int32_t* passes_at, const unsigned char* shown, size_t pixels, int R, double* errors)
{
  size_t n = 0;
  for (size_t q = 0; q < pixels; q++)
  {
    const uint64_t* e = exact + PBVR_SPLAT_EXACT * q;
    if (e[3] > 0 && (!shown || shown[q]))
      errors[n++] =
        pbvr_splat_pixel_error(e, scene_grey ? scene_grey[q] : 0.0f, passes_at ? passes_at[q] : R);
  }
  return n;
}

double pbvr_splat_percentile(double* values, size_t n, double percentile)
{
  if (n == 0)
    return 0.0;
  qsort(values, n, sizeof *values, compare_doubles);
  const size_t k = (size_t)ceil(percentile * (double)n);
  return values[k > 0 ? (k <= n ? k - 1 : n - 1) : 0];
}

double pbvr_splat_noise(const uint64_t* exact, const float* scene_grey, const int32_t* passes_at,
  size_t pixels, int R, double percentile, size_t* covered)
{
  *covered = 0;
  if (R < 2 || pixels == 0)
    return -1.0;
  double* errors = malloc(pixels * sizeof *errors);
  if (!errors)
    return -1.0;
  *covered = pbvr_splat_pixel_errors(exact, scene_grey, passes_at, NULL, pixels, R, errors);
  const double result = pbvr_splat_percentile(errors, *covered, percentile);
  free(errors);
  return result;
}
