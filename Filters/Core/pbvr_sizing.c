/* Particles sized for a camera (pbvr_sizing.h): a pixel's size at a point,
 * a cell's level from it, the levels a box needs, and the budget's
 * coarsening. */
#include "pbvr_sizing.h"

#include <math.h>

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

void pbvr_sizing_box_levels(
  const pbvr_sizing* z, double l, const double box[6], int* coarsest, int* finest)
{
  *coarsest = z->level_max;
  *finest = z->level_min;
  for (int k = 0; k < 8; ++k)
  {
    const double x[3] = { box[(k & 1) ? 3 : 0], box[(k & 2) ? 4 : 1], box[(k & 4) ? 5 : 2] };
    const int j = pbvr_sizing_level(z, l, x);
    *coarsest = j < *coarsest ? j : *coarsest;
    *finest = j > *finest ? j : *finest;
  }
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
