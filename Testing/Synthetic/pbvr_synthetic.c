#include "pbvr_synthetic.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

double pbvr_synthetic_field(pbvr_field field, double x, double y, double z)
{
  if (field == PBVR_FIELD_DISTANCE)
    return sqrt(x * x + y * y + z * z);
  const double pi = 3.14159265358979323846, fM = 6.0, a = 0.25;
  double r = sqrt(x * x + y * y);
  double rho_r = cos(2.0 * pi * fM * cos(pi * r / 2.0));
  return (1.0 - sin(pi * z / 2.0) + a * (1.0 + rho_r)) / (2.0 * (1.0 + a));
}

int pbvr_synthetic_make(pbvr_synthetic* m, int n, pbvr_field field)
{
  return pbvr_synthetic_make_slab(m, n, 0, n, field);
}

int pbvr_synthetic_make_slab(pbvr_synthetic* m, int n, int k0, int k1, pbvr_field field)
{
  memset(m, 0, sizeof(*m));
  if (n < 1 || k0 < 0 || k1 > n || k1 <= k0)
    return -1;
  size_t np1 = (size_t)n + 1, nk = (size_t)(k1 - k0);
  m->npoints = (nk + 1) * np1 * np1;
  m->ncells = 6 * nk * (size_t)n * (size_t)n;
  m->points = malloc(sizeof(float) * 3 * m->npoints);
  m->scalars = malloc(sizeof(float) * m->npoints);
  m->tets = malloc(sizeof(int64_t) * 4 * m->ncells);
  if (!m->points || !m->scalars || !m->tets)
  {
    pbvr_synthetic_free(m);
    return -1;
  }
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k <= nk; ++k)
    for (size_t j = 0; j < np1; ++j)
      for (size_t i = 0; i < np1; ++i)
      {
        size_t id = (k * np1 + j) * np1 + i;
        double x = -1.0 + 2.0 * (double)i / n, y = -1.0 + 2.0 * (double)j / n,
               z = -1.0 + 2.0 * (double)(k + (size_t)k0) / n;
        m->points[3 * id + 0] = (float)x;
        m->points[3 * id + 1] = (float)y;
        m->points[3 * id + 2] = (float)z;
        m->scalars[id] = (float)pbvr_synthetic_field(field, x, y, z);
      }
  /* Corners by bits (x = 1, y = 2, z = 4); six tets share the diagonal 0-7. */
  static const int split[6][4] = { { 0, 1, 3, 7 }, { 0, 1, 5, 7 }, { 0, 2, 3, 7 },
    { 0, 2, 6, 7 }, { 0, 4, 5, 7 }, { 0, 4, 6, 7 } };
  size_t nn = (size_t)n;
#pragma omp parallel for schedule(static)
  for (size_t k = 0; k < nk; ++k)
    for (size_t j = 0; j < nn; ++j)
      for (size_t i = 0; i < nn; ++i)
      {
        int64_t corner[8];
        for (int b = 0; b < 8; ++b)
          corner[b] = (int64_t)(((k + (size_t)((b >> 2) & 1)) * np1 + j + (size_t)((b >> 1) & 1)) *
              np1 + i + (size_t)(b & 1));
        size_t cube = (k * nn + j) * nn + i;
        for (int t = 0; t < 6; ++t)
          for (int v = 0; v < 4; ++v)
            m->tets[4 * (6 * cube + (size_t)t) + (size_t)v] = corner[split[t][v]];
      }
  return 0;
}

void pbvr_synthetic_free(pbvr_synthetic* m)
{
  free(m->points);
  free(m->scalars);
  free(m->tets);
  memset(m, 0, sizeof(*m));
}
