#include "pbvr_tet.h"

#include <float.h>
#include <math.h>

static void cross(const double a[3], const double b[3], double c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double norm(const double a[3])
{
  return sqrt(dot(a, a));
}

void pbvr_tet_setup(
  pbvr_tet* tet, const double v[4][3], const double S[4], double range_min, double inv_width)
{
  int finite = 1;
  for (int i = 0; i < 4; ++i)
  {
    finite &= isfinite(S[i]) != 0;
    for (int c = 0; c < 3; ++c) /* particles are float32: a position beyond its range is lost */
      finite &= fabs(v[i][c]) <= FLT_MAX;
  }
  for (int c = 0; c < 3; ++c)
    tet->v0[c] = v[0][c];
  for (int i = 0; i < 4; ++i)
  {
    for (int c = 0; c < 3; ++c)
      tet->p[i][c] = v[i][c] - v[0][c];
    tet->t[i] = (S[i] - range_min) * inv_width;
  }

  /* Sort the vertex indices by scalar (a five-comparison network). */
  int* o = tet->order;
  for (int i = 0; i < 4; ++i)
    o[i] = i;
#define PBVR_SWAP_IF(a, b)                                                                          \
  if (S[o[b]] < S[o[a]])                                                                            \
  {                                                                                                 \
    int tmp_ = o[a];                                                                                \
    o[a] = o[b];                                                                                    \
    o[b] = tmp_;                                                                                    \
  }
  PBVR_SWAP_IF(0, 1)
  PBVR_SWAP_IF(2, 3)
  PBVR_SWAP_IF(0, 2)
  PBVR_SWAP_IF(1, 3)
  PBVR_SWAP_IF(1, 2)
#undef PBVR_SWAP_IF
  tet->t0 = tet->t[o[0]];
  for (int k = 0; k < 4; ++k)
    tet->d[k] = (S[o[k]] - S[o[0]]) * inv_width;
  /* Values so far outside the TF's range that normalising them overflows. */
  for (int i = 0; i < 4; ++i)
    finite &= isfinite(tet->t[i]) != 0;
  finite &= isfinite(tet->d[3]) != 0;

  const double* e1 = tet->p[1];
  const double* e2 = tet->p[2];
  const double* e3 = tet->p[3];
  double c23[3], c31[3], c12[3];
  cross(e2, e3, c23);
  cross(e3, e1, c31);
  cross(e1, e2, c12);
  tet->det = dot(e1, c23);
  tet->volume = fabs(tet->det) / 6.0;

  if (!finite || !isfinite(tet->det))
  {
    tet->status = PBVR_TET_INVALID;
    tet->volume = 0.0;
    tet->gnorm = 0.0;
    tet->g[0] = tet->g[1] = tet->g[2] = 0.0;
    return;
  }
  if (!(fabs(tet->det) > 16.0 * DBL_EPSILON * norm(e1) * norm(e2) * norm(e3)))
  {
    tet->status = PBVR_TET_ZERO_VOLUME;
    tet->volume = 0.0;
    tet->gnorm = 0.0;
    tet->g[0] = tet->g[1] = tet->g[2] = 0.0;
    return;
  }
  double inv_det = 1.0 / tet->det;
  /* Rows of E^-1 are not needed; its columns are the scaled cross products:
   * b_i = (cross_i · x) / det gives the barycentric coordinate of vertex i. */
  for (int c = 0; c < 3; ++c)
  {
    tet->inv_e[0][c] = c23[c] * inv_det;
    tet->inv_e[1][c] = c31[c] * inv_det;
    tet->inv_e[2][c] = c12[c] * inv_det;
  }
  double ds1 = (S[1] - S[0]) * inv_width;
  double ds2 = (S[2] - S[0]) * inv_width;
  double ds3 = (S[3] - S[0]) * inv_width;
  for (int c = 0; c < 3; ++c)
    tet->g[c] = ds1 * tet->inv_e[0][c] + ds2 * tet->inv_e[1][c] + ds3 * tet->inv_e[2][c];
  tet->gnorm = norm(tet->g);
  tet->status = (tet->d[3] == 0.0) ? PBVR_TET_FLAT : PBVR_TET_OK;
  if (!isfinite(tet->gnorm)) /* a gradient beyond double's range: nothing finite to place */
  {
    tet->status = PBVR_TET_INVALID;
    tet->volume = 0.0;
    tet->gnorm = 0.0;
    tet->g[0] = tet->g[1] = tet->g[2] = 0.0;
  }
}

void pbvr_tet_barycentric(const pbvr_tet* tet, const double x[3], double b[3])
{
  for (int i = 0; i < 3; ++i)
    b[i] = dot(tet->inv_e[i], x);
}

void pbvr_tet_uniform_point(const pbvr_tet* tet, pbvr_rng* rng, double x[3])
{
  double s = pbvr_rng_uniform(rng);
  double t = pbvr_rng_uniform(rng);
  double u = pbvr_rng_uniform(rng);
  if (s + t > 1.0)
  {
    s = 1.0 - s;
    t = 1.0 - t;
  }
  if (t + u > 1.0)
  {
    double tmp = u;
    u = 1.0 - s - t;
    t = 1.0 - tmp;
  }
  else if (s + t + u > 1.0)
  {
    double tmp = u;
    u = s + t + u - 1.0;
    s = 1.0 - t - tmp;
  }
  for (int c = 0; c < 3; ++c)
    x[c] = s * tet->p[1][c] + t * tet->p[2][c] + u * tet->p[3][c];
}

void pbvr_uniform_in_triangle(
  const double a[3], const double b[3], const double c[3], pbvr_rng* rng, double x[3])
{
  double r1 = pbvr_rng_uniform(rng);
  double r2 = pbvr_rng_uniform(rng);
  /* Fold the far half of the unit square back onto the triangle, without a
   * branch (it would mispredict half the time). */
  double fold = (double)(r1 + r2 > 1.0);
  r1 += fold * (1.0 - 2.0 * r1);
  r2 += fold * (1.0 - 2.0 * r2);
  for (int k = 0; k < 3; ++k)
    x[k] = a[k] + r1 * (b[k] - a[k]) + r2 * (c[k] - a[k]);
}
