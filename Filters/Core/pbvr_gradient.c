/* Point gradients as the volume-weighted mean of their tets' gradients
 * (pbvr_gradient.h). */
#include "pbvr_gradient.h"

#include "pbvr_error.h"
#include "pbvr_tet.h"

#include <omp.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

/* Tet c's V g (data units) and V into w[0..3]; zeros for a cell left out.
 * Returns 0 when a point id is out of range. */
static int weighted_gradient(const pbvr_mesh* m, size_t c, double w[4])
{
  double v[4][3], S[4];
  memset(w, 0, sizeof(double) * 4);
  if (!pbvr_mesh_cell(m, c, v, S))
    return 0;
  pbvr_tet tet;
  pbvr_tet_setup(&tet, v, S, 0.0, 1.0); /* the data values themselves */
  if (tet.status == PBVR_TET_INVALID || tet.status == PBVR_TET_ZERO_VOLUME)
    return 1;
  for (int k = 0; k < 3; ++k)
    w[k] = tet.volume * tet.g[k];
  w[3] = tet.volume;
  return 1;
}

int pbvr_point_gradients(const pbvr_mesh* m, int threads, float* gradients)
{
  double* per_tet = malloc(sizeof(double) * 4 * (m->ncells ? m->ncells : 1));
  double* sum = calloc(4 * (m->npoints ? m->npoints : 1), sizeof(double));
  if (!per_tet || !sum)
  {
    free(per_tet);
    free(sum);
    return PBVR_ERR_MEMORY;
  }
  atomic_int bad;
  atomic_init(&bad, 0);
  const int nthreads = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (size_t c = 0; c < m->ncells; ++c)
    if (!weighted_gradient(m, c, per_tet + 4 * c))
      atomic_store(&bad, 1);
  /* The sums in tet order, on one thread: the same bits for any thread count. */
  for (size_t c = 0; c < m->ncells; ++c)
  {
    const double* w = per_tet + 4 * c;
    if (!(w[3] > 0.0))
      continue; /* left out, or an id out of range */
    for (int i = 0; i < 4; ++i)
    {
      double* p = sum + 4 * (size_t)m->tets[4 * c + (size_t)i];
      for (int k = 0; k < 4; ++k)
        p[k] += w[k];
    }
  }
  for (size_t p = 0; p < m->npoints; ++p)
  {
    const double* s = sum + 4 * p;
    for (int k = 0; k < 3; ++k)
      gradients[3 * p + (size_t)k] = s[3] > 0.0 ? (float)(s[k] / s[3]) : 0.0f;
  }
  free(per_tet);
  free(sum);
  return atomic_load(&bad) ? PBVR_ERR_MESH : PBVR_OK;
}
